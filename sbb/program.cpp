// sbb/program.cpp: intron removal and program execution.
#include "sbb/program.h"

#include <bit>
#include <cmath>
#include <limits>

#include "base/dmath.h"

namespace sbb {

namespace {
// The register a register-source instruction reads, after reduction.
inline int reduced_src(const Instruction& in, const ProgramShape& shape) {
  return in.from_state ? in.src % shape.state_dim : in.src % shape.registers;
}
}  // namespace

std::vector<bool> effective_mask(std::span<const Instruction> code, const ProgramShape& shape) {
  std::vector<bool> mask(code.size(), false);
  uint32_t live = 1u;  // bit r: register r is live; the bid is R[0]
  for (size_t k = code.size(); k-- > 0;) {
    const Instruction& in = code[k];
    int dst = in.dst % shape.registers;
    if (!(live & (1u << dst))) continue;
    mask[k] = true;
    if (is_unary(static_cast<Op>(in.op))) live &= ~(1u << dst);
    if (!in.from_state) live |= 1u << reduced_src(in, shape);
  }
  return mask;
}

std::vector<Instruction> resolve(std::span<const Instruction> code, const ProgramShape& shape) {
  std::vector<Instruction> out;
  out.reserve(code.size());
  for (Instruction in : code) {
    const int src = reduced_src(in, shape);
    in.op = in.op % kNumOps;
    in.dst = static_cast<uint8_t>(in.dst % shape.registers);
    in.src = static_cast<uint8_t>(in.from_state ? shape.registers + src : src);
    in.from_state = in.from_state ? 1 : 0;
    out.push_back(in);
  }
  return out;
}

void compile(Program& program, const ProgramShape& shape) {
  std::vector<bool> mask = effective_mask(program.code, shape);
  std::vector<Instruction> kept;
  for (size_t k = 0; k < program.code.size(); ++k)
    if (mask[k]) kept.push_back(program.code[k]);
  program.effective = resolve(kept, shape);
}

double bid_cos(double s) { return dmath::cos35(s); }
double bid_log(double s) { return dmath::log35(std::fabs(s)); }
double bid_exp(double s) { return dmath::exp(s); }

double execute_in(std::span<const Instruction> resolved, double* r, int registers) {
  for (int i = 0; i < registers; ++i) r[i] = 0.0;
  for (const Instruction& in : resolved) r[in.dst] = apply(static_cast<Op>(in.op), r[in.dst], r[in.src]);
  return r[0];
}

double execute(std::span<const Instruction> resolved, const double* state,
               const ProgramShape& shape) {
  double bank[kBankSize];
  for (int i = 0; i < shape.state_dim; ++i) bank[shape.registers + i] = state[i];
  return execute_in(resolved, bank, shape.registers);
}

}  // namespace sbb
