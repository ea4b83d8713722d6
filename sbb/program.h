// sbb/program.h: a symbiont's bidding program (thesis 3.1.1): linear GP over
// a small bank of double registers, its instruction set, intron removal and
// the bid. execute_in() is the interpreter, the reference for the compiled
// bids of sbb/bid_jit.h: it allocates nothing and dispatches with a switch,
// never a virtual call.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "sbb/environment.h"

namespace sbb {

// Register bank size the code supports; the run's `registers` (Table 4.2:
// numRegisters = 8) may be anything in 1..kMaxRegisters.
inline constexpr int kMaxRegisters = 16;

// The instruction set (thesis 3.1.1). Every instruction is
// R[dst] <- op(R[dst], src), src being a register or a state variable.
enum class Op : uint8_t {
  add = 0,          // R[x] <- R[x] + src
  sub = 1,          // R[x] <- R[x] - src
  mul = 2,          // R[x] <- R[x] * src
  div = 3,          // R[x] <- R[x] / src
  cos = 4,          // R[x] <- cos(src)
  log = 5,          // R[x] <- ln|src|   (SCM's protected log)
  exp = 6,          // R[x] <- exp(src)
  cond_negate = 7,  // if (R[x] < src) R[x] <- -R[x]
};
inline constexpr int kNumOps = 8;

// True for the one-argument ops, whose result does not depend on R[dst].
constexpr bool is_unary(Op op) { return op == Op::cos || op == Op::log || op == Op::exp; }

// One instruction, 4 bytes. `src` is reduced modulo the register count or
// the state dimension when the program is compiled, so any byte is valid and
// a mutation may set it freely.
struct Instruction {
  uint8_t op = 0;          // Op
  uint8_t from_state = 0;  // 0: src names a register, 1: a state variable
  uint8_t dst = 0;         // destination register, < registers
  uint8_t src = 0;         // source index before reduction, 0..255
  friend bool operator==(const Instruction&, const Instruction&) = default;
};

// A program as evolved (`code`) and its effective instructions with
// resolved source indices (`effective`, introns removed), which is what
// bid() runs. compile() derives the second from the first. In a resolved
// instruction `src` indexes one bank holding the registers followed by the
// state: src < registers is a register, src >= registers the state
// variable src - registers (so execution needs no branch on from_state).
struct Program {
  std::vector<Instruction> code;
  std::vector<Instruction> effective;
  friend bool operator==(const Program& a, const Program& b) { return a.code == b.code; }
};

// Shape parameters every program of a run shares.
struct ProgramShape {
  int registers = 8;  // 1..kMaxRegisters
  int state_dim = 4;  // 1..kMaxStateDim
};

// Marks which instructions of `code` are effective: scanning backwards from
// the live set {R0}, an instruction is effective iff its destination is
// live; an effective one-argument op then kills its destination; an
// effective instruction with a register source makes that register live.
// Returns one flag per instruction.
std::vector<bool> effective_mask(std::span<const Instruction> code, const ProgramShape& shape);

// `code` resolved for execution, every instruction kept: op reduced modulo
// kNumOps, dst modulo registers, src to its index in the register+state bank.
std::vector<Instruction> resolve(std::span<const Instruction> code, const ProgramShape& shape);

// Fills program.effective from program.code: intron removal, then resolve().
void compile(Program& program, const ProgramShape& shape);

// The one-argument ops' functions, out of line, shared by the interpreter
// (execute_in) and the compiled bids (sbb/bid_jit.h) so that both compute
// the same bits: ln|s| is bid_log(s), not a call on |s| built elsewhere.
// They are base/dmath.h's deterministic functions (the same bits on every
// x86-64 CPU; the compiled 4-lane bids call their AVX forms).
double bid_cos(double s);  // dmath::cos35(s), within 3.5 ULP
double bid_log(double s);  // dmath::log35(|s|), within 3.5 ULP
double bid_exp(double s);  // dmath::exp(s), within 1 ULP

// v if finite, else +0: every instruction's result passes through this, so a
// bid is always finite. |v| <= DBL_MAX is false for NaN and +-inf; written
// so that the compiler keeps it in vector registers, without a branch.
inline double finite_or_zero(double v) {
  return std::fabs(v) <= std::numeric_limits<double>::max() ? v : 0.0;
}

// One instruction's result, R[dst] <- op(x = R[dst], s = src): the rule the
// interpreter runs, and the one the compiled bids fold constant
// instructions with (sbb/bid_jit.cpp), so both give the same bits.
inline double apply(Op op, double x, double s) {
  double v;
  switch (op) {
    case Op::add: v = x + s; break;
    case Op::sub: v = x - s; break;
    case Op::mul: v = x * s; break;
    case Op::div: v = x / s; break;
    case Op::cos: v = bid_cos(s); break;
    case Op::log: v = bid_log(s); break;
    case Op::exp: v = bid_exp(s); break;
    case Op::cond_negate: v = (x < s) ? -x : x; break;
    default: v = x; break;
  }
  return finite_or_zero(v);
}

// The bank bid() runs on: `registers` registers, then the state.
inline constexpr int kBankSize = kMaxRegisters + kMaxStateDim;

// Runs resolved instructions on `bank` (its first `registers` entries are
// zeroed first; the state must follow them) and returns R[0], the bid. A
// non-finite result of any instruction sets its destination to 0, so the bid
// is finite. Allocates nothing, branches only on the op.
double execute_in(std::span<const Instruction> resolved, double* bank, int registers);

// The same on a copy of `state` (shape.state_dim values).
double execute(std::span<const Instruction> resolved, const double* state,
               const ProgramShape& shape);

// The bid of a compiled program on `state`.
inline double bid(const Program& p, const double* state, const ProgramShape& shape) {
  return execute(p.effective, state, shape);
}

}  // namespace sbb
