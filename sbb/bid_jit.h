// sbb/bid_jit.h: compiled bids. Each effective program becomes x86-64 code
// with the program registers in machine registers and no dispatch; each
// host a function that runs its members on a state and returns the winner. The interpreter (execute_in, sbb/program.h) stays the reference:
// the compiled code performs the same IEEE operations in the same order and
// calls the same functions for cos, log and exp (bid_cos, bid_log, bid_exp),
// so every bid is bit-identical (tests/sbb/bid_jit_test.cpp).
//
// Built when CMake's SBB_JIT is ON on x86-64 with xbyak (libxbyak-dev);
// elsewhere available() is false and PolicyGraph interprets.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>

#include "sbb/program.h"

namespace sbb::jit {

// True when this build can compile bids.
bool available();
// True when it can also compile 4-lane bids: the build has the JIT and the
// CPU has AVX.
bool lanes_available();
// True when it can also compile 8-lane bids: the JIT and AVX-512F.
bool wide_available();

// Widest register bank the compiled code holds in machine registers
// (xmm0..xmm11; xmm12..15 are scratch and constants). Runs with more
// registers are interpreted.
inline constexpr int kMaxRegisters = 12;

// A compiled host: runs every member on `state` (the task's state_dim
// values) and returns the index of the winner, the first member with the
// highest bid, writing that bid to *best. Members' bids are always finite
// (execute_in), so the interpreter's skipping of non-finite bids never
// applies and the two choose alike.
using HostFn = int32_t (*)(const double* state, double* best);

// States a lanes host function bids on at once: kLanes with AVX (256-bit
// registers), kWideLanes with AVX-512F (512-bit).
inline constexpr int kLanes = 4;
inline constexpr int kWideLanes = 8;

// A compiled host on L = kLanes or kWideLanes states at once: `state` holds
// them variable by variable (state[L * j + lane]), and for each lane it
// writes the winner's bid to best[lane] and its index, as a double, to
// winner[lane]. Lane by lane the same IEEE operations as HostFn, and the
// same bits (cos, log and exp are base/dmath.h's AVX or AVX-512 forms).
using LanesFn = void (*)(const double* state, double* best, double* winner);

// Executable code for many hosts, in one block of memory: each distinct
// program once, as a subroutine, then each host as a function calling its
// members' subroutines in order. Add the programs, then the hosts, finish(),
// then call host(k) from any number of threads. Immutable once finished;
// freed with the object.
class CodeBlock {
 public:
  // `registers`: 1..kMaxRegisters. `max_bytes`: the block's size, at least
  // the sum of program_bytes() and host_bytes() of what will be added (for
  // `lanes`). `lanes`: 1 (HostFn, SSE2), kLanes (LanesFn, AVX: only where
  // lanes_available()) or kWideLanes (LanesFn, AVX-512F: only where
  // wide_available()).
  CodeBlock(int registers, size_t max_bytes, int lanes = 1);
  ~CodeBlock();
  CodeBlock(const CodeBlock&) = delete;
  CodeBlock& operator=(const CodeBlock&) = delete;

  // Upper bounds on the code of a program of `instructions` instructions,
  // `calls` of them cos, log or exp, and of a host of `members` members.
  static size_t program_bytes(size_t instructions, size_t calls, int lanes = 1);
  static size_t host_bytes(size_t members, int lanes = 1);

  // Adds a program: resolved, effective code (compile(), sbb/program.h) for
  // this block's register count. Returns its index (0, 1, ...). All
  // programs come before the first host.
  int add_program(std::span<const Instruction> resolved);
  // Adds a host whose members are these programs, in order (the winner is
  // reported as a position in `programs`). Returns its index.
  int add_host(std::span<const int32_t> programs);
  // Makes the code executable (read and execute, no longer writable).
  void finish();

  int hosts() const;
  int lanes() const;
  HostFn host(int k) const;    // after finish(), a 1-lane block
  LanesFn lanes_host(int k) const;  // after finish(), a kLanes or kWideLanes block
  size_t bytes() const;      // machine code size

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sbb::jit
