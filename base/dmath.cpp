// base/dmath.cpp: the scalar functions, through SLEEF's deterministic SSE2
// forms on one lane (SSE2 is part of x86-64: no dispatch), and the AVX
// entry points for the JIT.
#include "base/dmath.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <emmintrin.h>
#include <sleef.h>

// SLEEF's AVX forms, declared only to take their addresses: sleef.h
// declares them only when this file is compiled with -mavx, which it must
// not be (its scalar code has to run on every x86-64 CPU).
extern "C" {
void Sleef_cinz_cosd4_u35avx();
void Sleef_cinz_logd4_u35avx();
void Sleef_cinz_expd4_u10avx();
}

namespace dmath {

namespace {
inline double lane0(__m128d v) { return _mm_cvtsd_f64(v); }
inline __m128d one(double x) { return _mm_set_sd(x); }
}  // namespace

#define SBB_STR2(x) #x
#define SBB_STR(x) SBB_STR2(x)
#define SBB_SLEEF_VERSION                                      \
  SBB_STR(SLEEF_VERSION_MAJOR) "." SBB_STR(SLEEF_VERSION_MINOR) "." \
  SBB_STR(SLEEF_VERSION_PATCHLEVEL)

std::string_view name() { return "sleef-cinz-" SBB_SLEEF_VERSION; }
std::string_view sleef_version() { return SBB_SLEEF_VERSION; }

double sin(double x) { return lane0(Sleef_cinz_sind2_u10sse2(one(x))); }
double cos(double x) { return lane0(Sleef_cinz_cosd2_u10sse2(one(x))); }
double atan(double x) { return lane0(Sleef_cinz_atand2_u10sse2(one(x))); }
double atan2(double y, double x) { return lane0(Sleef_cinz_atan2d2_u10sse2(one(y), one(x))); }
double exp(double x) { return lane0(Sleef_cinz_expd2_u10sse2(one(x))); }
double log(double x) { return lane0(Sleef_cinz_logd2_u10sse2(one(x))); }
double cos35(double x) { return lane0(Sleef_cinz_cosd2_u35sse2(one(x))); }
double atan2_35(double y, double x) { return lane0(Sleef_cinz_atan2d2_u35sse2(one(y), one(x))); }

SinCos2 sincos35(double a, double b) {
  const Sleef___m128d_2 r = Sleef_cinz_sincosd2_u35sse2(_mm_set_pd(b, a));  // lanes a, b
  alignas(16) double s[2], c[2];
  _mm_store_pd(s, r.x);
  _mm_store_pd(c, r.y);
  return {s[0], c[0], s[1], c[1]};
}
double log35(double x) { return lane0(Sleef_cinz_logd2_u35sse2(one(x))); }

namespace {
// f on n values in calls of `width` lanes; the last call's unused lanes
// repeat the last value (finite like it) and are dropped.
template <int width, class F>
void in_calls(int n, F f) {
  for (int i = 0; i < n; i += width) f(i, std::min(width, n - i));
}
}  // namespace

void sincos35_n(const double* x, int n, double* sines, double* cosines) {
  auto run = [&](auto width, auto call) {
    constexpr int w = decltype(width)::value;
    in_calls<w>(n, [&](int i, int m) {
      if (m == w) return call(x + i, sines + i, cosines + i);  // a full call: no copies
      double in[w], s[w], c[w];
      for (int k = 0; k < w; ++k) in[k] = x[i + std::min(k, m - 1)];
      call(in, s, c);
      std::copy_n(s, m, sines + i);
      std::copy_n(c, m, cosines + i);
    });
  };
  if (has_avx512()) {
    run(std::integral_constant<int, 8>{}, sincos35_x8);
  } else if (has_avx()) {
    run(std::integral_constant<int, 4>{}, sincos35_x4);
  } else {
    for (int i = 0; i < n; ++i) {
      const SinCos2 t = sincos35(x[i], x[i]);
      sines[i] = t.sin_a;
      cosines[i] = t.cos_a;
    }
  }
}

void atan2_35_n(const double* y, const double* x, int n, double* out) {
  auto run = [&](auto width, auto call) {
    constexpr int w = decltype(width)::value;
    in_calls<w>(n, [&](int i, int m) {
      if (m == w) return call(y + i, x + i, out + i);
      double a[w], b[w], r[w];
      for (int k = 0; k < w; ++k) {
        a[k] = y[i + std::min(k, m - 1)];
        b[k] = x[i + std::min(k, m - 1)];
      }
      call(a, b, r);
      std::copy_n(r, m, out + i);
    });
  };
  if (has_avx512()) {
    run(std::integral_constant<int, 8>{}, atan2_35_x8);
  } else if (has_avx()) {
    run(std::integral_constant<int, 4>{}, atan2_35_x4);
  } else {
    for (int i = 0; i < n; ++i) out[i] = atan2_35(y[i], x[i]);
  }
}

bool has_avx() {
  // The CPU has AVX and the operating system saves ymm state (OSXSAVE).
  static const bool avx = __builtin_cpu_supports("avx");
  return avx;
}

// SLEEF's 8-lane functions, declared by sleef.h only under -mavx512f; here
// only their addresses are taken, for the JIT.
extern "C" {
void Sleef_cinz_cosd8_u35avx512fnofma();
void Sleef_cinz_logd8_u35avx512fnofma();
void Sleef_cinz_expd8_u10avx512fnofma();
}

bool has_avx512() {
  // The CPU has AVX512F, and the operating system saves the opmask and
  // zmm state (XCR0 bits 5-7, with the SSE and AVX bits 1-2).
  static const bool avx512 = [] {
    if (!__builtin_cpu_supports("avx512f")) return false;
    uint32_t lo, hi;
    __asm__("xgetbv" : "=a"(lo), "=d"(hi) : "c"(0));
    return (lo & 0xE6u) == 0xE6u;
  }();
  return avx512;
}

const void* cos35_avx512_entry() {
  return reinterpret_cast<const void*>(&Sleef_cinz_cosd8_u35avx512fnofma);
}
const void* log35_avx512_entry() {
  return reinterpret_cast<const void*>(&Sleef_cinz_logd8_u35avx512fnofma);
}
const void* exp_avx512_entry() {
  return reinterpret_cast<const void*>(&Sleef_cinz_expd8_u10avx512fnofma);
}

namespace {
// The start of a function's own code: past endbr64, and through a PLT or
// GOT jump (jmp *disp32(%rip), with or without a bnd prefix) to the target.
const uint8_t* own_code(const void* entry) {
  const uint8_t* p = static_cast<const uint8_t*>(entry);
  for (int hops = 0; hops < 2; ++hops) {
    if (p[0] == 0xF3 && p[1] == 0x0F && p[2] == 0x1E && p[3] == 0xFA) p += 4;  // endbr64
    const uint8_t* j = p[0] == 0xF2 ? p + 1 : p;                              // bnd
    if (j[0] != 0xFF || j[1] != 0x25) return p;
    int32_t disp;
    std::memcpy(&disp, j + 2, 4);
    p = *reinterpret_cast<const uint8_t* const*>(j + 6 + disp);
  }
  return p;
}
}  // namespace

const void* log35_avx512_masked_constant() {
  static const void* found = []() -> const void* {
    const uint8_t* code = own_code(log35_avx512_entry());
    // EVEX (62), map 0F38 (P0 & 3 == 2), W1 (P1 bit 7), a mask register
    // (P2 & 7), opcode 19 (vbroadcastsd) or 59 (vpbroadcastq), ModRM
    // mod 00 r/m 101: [rip + disp32]; the operand is the next instruction's
    // address plus disp32.
    for (int i = 0; i < 512; ++i) {
      const uint8_t* q = code + i;
      if (q[0] != 0x62 || (q[1] & 3) != 2 || !(q[2] & 0x80) || !(q[3] & 7)) continue;
      if ((q[4] != 0x19 && q[4] != 0x59) || (q[5] & 0xC7) != 0x05) continue;
      int32_t disp;
      std::memcpy(&disp, q + 6, 4);
      return q + 10 + disp;
    }
    return nullptr;
  }();
  return found;
}

const void* cos35_avx_entry() { return reinterpret_cast<const void*>(&Sleef_cinz_cosd4_u35avx); }
const void* log35_avx_entry() { return reinterpret_cast<const void*>(&Sleef_cinz_logd4_u35avx); }
const void* exp_avx_entry() { return reinterpret_cast<const void*>(&Sleef_cinz_expd4_u10avx); }

}  // namespace dmath
