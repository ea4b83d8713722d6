// sbb/bid_jit.h: compiled bids. A host's members' effective programs become
// one x86-64 function that runs them all on a state and returns the winner,
// with the program registers in machine registers, no dispatch and no
// branch. The interpreter (execute_in, sbb/program.h) stays the reference:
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

// Executable code for many hosts, in one block of memory. Add the hosts,
// finish(), then call host(k) from any number of threads. Immutable once
// finished; freed with the object.
class CodeBlock {
 public:
  // `registers`: 1..kMaxRegisters. `max_bytes`: the block's size, at least
  // max_code_bytes() of everything that will be added.
  CodeBlock(int registers, size_t max_bytes);
  ~CodeBlock();
  CodeBlock(const CodeBlock&) = delete;
  CodeBlock& operator=(const CodeBlock&) = delete;

  // Starts the next host (index = hosts added before).
  void begin_host();
  // Appends a member to the current host: resolved, effective code
  // (compile(), sbb/program.h) for this block's register count.
  void add_member(std::span<const Instruction> resolved);
  // Ends the current host.
  void end_host();
  // Makes the code executable (read and execute, not writable).
  void finish();

  // An upper bound on the code of a host with `members` members holding
  // `instructions` instructions in all, of which `calls` are cos, log, exp.
  static size_t max_code_bytes(size_t members, size_t instructions, size_t calls);

  int hosts() const;
  HostFn host(int k) const;  // after finish()
  size_t bytes() const;      // machine code size

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sbb::jit
