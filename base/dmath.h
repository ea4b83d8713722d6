// base/dmath.h: the project's one implementation of the transcendental
// functions whose results a run depends on (bids, the truck's kinematic
// plant, the reference pinball plant, Sarsa's Fourier basis, tree GP's ATG,
// the point generators). The same bits on every x86-64 CPU and under every
// C library: glibc picks its libm code by CPU feature at run time (FMA or
// not), so std::cos and friends gave other trajectories on other machines.
//
// Every function is SLEEF's deterministic, FMA-free ("cinz") variant
// (Debian's libsleef-dev): the same operations in the same order whatever
// the vector width, so the scalar functions here, the 2-lane SSE2, 4-lane
// AVX and 8-lane AVX-512 forms return identical bits (tests/base/
// dmath_test.cpp checks it, and the error bounds below against long-double
// references). Scalar calls run SLEEF's SSE2 form on one lane: SSE2 is in
// every x86-64 CPU, so there is no run-time dispatch.
//
// Error bounds (SLEEF's, checked in the tests): the *35 functions within
// 3.5 ULP, the others within 1 ULP, over the whole double range.
#pragma once

#include <string_view>

namespace dmath {

// The identifier a run file stores (`bid_math`), "sleef-cinz-3.5.1": the
// functions' family and the SLEEF version this build was compiled against.
// A file made with another arithmetic gives other bits (sbb run --resume
// refuses it, sbb evaluate warns).
std::string_view name();
// The SLEEF version alone, "3.5.1".
std::string_view sleef_version();

// 1-ULP functions: the plants, the baselines, the point generators.
double sin(double x);
double cos(double x);
double atan(double x);
double atan2(double y, double x);
double exp(double x);
double log(double x);

// The bids' cos and log (thesis 3.1.1) within 3.5 ULP, faster; their exp is
// exp() above (SLEEF has no faster deterministic exp).
double cos35(double x);
double log35(double x);

// The truck plant's step (3.5 ULP, faster): the sines and cosines of two
// angles in one 2-lane call, each lane's bits those of a call on its angle
// alone, and atan2.
struct SinCos2 {
  double sin_a, cos_a, sin_b, cos_b;
};
SinCos2 sincos35(double a, double b);
double atan2_35(double y, double x);
// The same on n values at once (the truck plant stepping many episodes):
// sines[i], cosines[i] of x[i] and out[i] = atan2_35(y[i], x[i]), each the bits
// of the one-value call, in 8-lane (AVX-512F) or 4-lane (AVX) calls where
// the CPU has them. Allocation-free.
void sincos35_n(const double* x, int n, double* sines, double* cosines);
void atan2_35_n(const double* y, const double* x, int n, double* out);

// Four lanes at once with AVX (no FMA): the same bits as the scalar
// functions lane by lane. The compiled bids call these on 4 episodes at
// once (sbb/bid_jit.h); they need a CPU with AVX (has_avx(): the CPU and
// the operating system's saving of ymm registers).
bool has_avx();
// Machine-code entry points (System V: the argument and the result in
// ymm0; every vector register may be clobbered), for the JIT.
const void* cos35_avx_entry();
const void* log35_avx_entry();
const void* exp_avx_entry();
// The same called from C++ (tests, benchmarks): out[i] = f(in[i]), i < 4.
// Only when has_avx().
void cos35_x4(const double* in, double* out);
void log35_x4(const double* in, double* out);
void exp_x4(const double* in, double* out);
void sincos35_x4(const double* in, double* sines, double* cosines);
void atan2_35_x4(const double* y, const double* x, double* out);

// Eight lanes at once with AVX-512F (SLEEF's "avx512fnofma" forms): the same
// bits again. has_avx512(): the CPU has AVX512F and the operating system
// saves the zmm and mask registers. Entry points: argument and result in
// zmm0; every vector and mask register may be clobbered.
bool has_avx512();
const void* cos35_avx512_entry();
const void* log35_avx512_entry();
const void* exp_avx512_entry();
// SLEEF 3.5.1's 8-lane log ends with a broadcast, under a mask that is all
// zeros for ordinary arguments, of a constant alone on its page: such a load
// touches no memory and never fills the TLB entry, and this project's AMD
// EPYC then paid about 100 cycles a call while the entry was cold (a loop of
// one program's bids: docs/performance.md). The constant's address, found
// in the function's code, so that a caller can load it first (the 8-lane
// compiled bids do); nullptr where the code has no such instruction.
const void* log35_avx512_masked_constant();
// out[i] = f(in[i]), i < 8. Only when has_avx512().
void cos35_x8(const double* in, double* out);
void log35_x8(const double* in, double* out);
void exp_x8(const double* in, double* out);
void sincos35_x8(const double* in, double* sines, double* cosines);
void atan2_35_x8(const double* y, const double* x, double* out);

}  // namespace dmath
