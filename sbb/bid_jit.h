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

// Executable code for many hosts, in one block of memory: each distinct
// program once, as a subroutine, then each host as a function calling its
// members' subroutines in order. Add the programs, then the hosts, finish(),
// then call host(k) from any number of threads. Immutable once finished;
// freed with the object.
class CodeBlock {
 public:
  // `registers`: 1..kMaxRegisters. `max_bytes`: the block's size, at least
  // the sum of program_bytes() and host_bytes() of what will be added.
  CodeBlock(int registers, size_t max_bytes);
  ~CodeBlock();
  CodeBlock(const CodeBlock&) = delete;
  CodeBlock& operator=(const CodeBlock&) = delete;

  // Upper bounds on the code of a program of `instructions` instructions,
  // `calls` of them cos, log or exp, and of a host of `members` members.
  static size_t program_bytes(size_t instructions, size_t calls);
  static size_t host_bytes(size_t members);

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
  HostFn host(int k) const;  // after finish()
  size_t bytes() const;      // machine code size

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sbb::jit
