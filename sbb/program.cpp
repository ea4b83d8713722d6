// sbb/program.cpp: intron removal and program execution.
#include "sbb/program.h"

#include <cmath>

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

void compile(Program& program, const ProgramShape& shape) {
  std::vector<bool> mask = effective_mask(program.code, shape);
  program.effective.clear();
  for (size_t k = 0; k < program.code.size(); ++k) {
    if (!mask[k]) continue;
    Instruction in = program.code[k];
    in.op = in.op % kNumOps;
    in.from_state = in.from_state ? 1 : 0;
    in.dst = static_cast<uint8_t>(in.dst % shape.registers);
    in.src = static_cast<uint8_t>(reduced_src(in, shape));
    program.effective.push_back(in);
  }
}

double execute(std::span<const Instruction> effective, const double* state, int registers) {
  double r[kMaxRegisters];
  for (int i = 0; i < registers; ++i) r[i] = 0.0;
  for (const Instruction& in : effective) {
    const double s = in.from_state ? state[in.src] : r[in.src];
    double& x = r[in.dst];
    double v;
    switch (static_cast<Op>(in.op)) {
      case Op::add: v = x + s; break;
      case Op::sub: v = x - s; break;
      case Op::mul: v = x * s; break;
      case Op::div: v = x / s; break;
      case Op::cos: v = std::cos(s); break;
      case Op::log: v = std::log(std::fabs(s)); break;
      case Op::exp: v = std::exp(s); break;
      case Op::cond_negate: v = (x < s) ? -x : x; break;
      default: v = x; break;
    }
    x = std::isfinite(v) ? v : 0.0;
  }
  return r[0];
}

}  // namespace sbb
