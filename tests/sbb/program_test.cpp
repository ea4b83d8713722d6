// tests/sbb/program_test.cpp: instruction semantics (non-finite cases
// included), intron removal on hand-worked programs, and the equivalence of
// a program and its effective subset.
#include "sbb/program.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>

#include "base/dmath.h"
#include "sbb/params.h"
#include "base/rng.h"
#include "sbb/variation.h"

namespace sbb {
namespace {

constexpr ProgramShape kShape{8, 4};

Instruction reg(Op op, int dst, int src) {
  return {static_cast<uint8_t>(op), 0, static_cast<uint8_t>(dst), static_cast<uint8_t>(src)};
}
Instruction st(Op op, int dst, int src) {
  return {static_cast<uint8_t>(op), 1, static_cast<uint8_t>(dst), static_cast<uint8_t>(src)};
}

double run(std::vector<Instruction> code, const double* state) {
  Program p;
  p.code = std::move(code);
  compile(p, kShape);
  return bid(p, state, kShape);
}

const double kState[4] = {2.0, -3.0, 0.0, 1000.0};

TEST(Program, TwoArgumentOps) {
  EXPECT_EQ(run({st(Op::add, 0, 0)}, kState), 2.0);
  EXPECT_EQ(run({st(Op::sub, 0, 0)}, kState), -2.0);
  EXPECT_EQ(run({st(Op::add, 0, 0), st(Op::mul, 0, 1)}, kState), -6.0);
  EXPECT_EQ(run({st(Op::add, 0, 0), st(Op::div, 0, 1)}, kState), 2.0 / -3.0);
}

// The one-argument ops are base/dmath.h's functions (the same bits on
// every CPU), within their bounds of the true values: cos and log 3.5 ULP,
// exp 1 ULP (long-double references).
TEST(Program, OneArgumentOps) {
  EXPECT_EQ(run({st(Op::cos, 0, 0)}, kState), dmath::cos35(2.0));
  EXPECT_EQ(run({st(Op::log, 0, 1)}, kState), dmath::log35(3.0));  // ln|-3|
  EXPECT_EQ(run({st(Op::exp, 0, 0)}, kState), dmath::exp(2.0));
  auto within = [](double got, long double want, double ulps) {
    const double w = static_cast<double>(want);
    return std::fabs(static_cast<long double>(got) - want) <=
           ulps * (std::nextafter(w, 1e300) - w);
  };
  EXPECT_TRUE(within(run({st(Op::cos, 0, 0)}, kState), cosl(2.0L), 3.5));
  EXPECT_TRUE(within(run({st(Op::log, 0, 1)}, kState), logl(3.0L), 3.5));
  EXPECT_TRUE(within(run({st(Op::exp, 0, 0)}, kState), expl(2.0L), 1.0));
}

TEST(Program, ConditionalNegation) {
  // R0 = 2; 2 < 1000 -> R0 = -2.
  EXPECT_EQ(run({st(Op::add, 0, 0), st(Op::cond_negate, 0, 3)}, kState), -2.0);
  // R0 = 2; 2 < -3 is false -> unchanged.
  EXPECT_EQ(run({st(Op::add, 0, 0), st(Op::cond_negate, 0, 1)}, kState), 2.0);
}

TEST(Program, NonFiniteResultsBecomeZero) {
  EXPECT_EQ(run({st(Op::add, 0, 0), st(Op::div, 0, 2)}, kState), 0.0);  // 2/0 = inf
  EXPECT_EQ(run({st(Op::div, 0, 2)}, kState), 0.0);                     // 0/0 = nan
  EXPECT_EQ(run({st(Op::log, 0, 2)}, kState), 0.0);                     // ln 0 = -inf
  EXPECT_EQ(run({st(Op::exp, 0, 3)}, kState), 0.0);                     // e^1000 = inf
  // After a zeroed register the program goes on from 0.
  EXPECT_EQ(run({st(Op::exp, 0, 3), st(Op::add, 0, 0)}, kState), 2.0);
  const double nan_state[4] = {std::nan(""), 1, 1, 1};
  EXPECT_EQ(run({st(Op::add, 0, 0)}, nan_state), 0.0);
  const double inf_state[4] = {INFINITY, 1, 1, 1};
  EXPECT_EQ(run({st(Op::cos, 0, 0)}, inf_state), 0.0);
}

TEST(Program, RegisterSourcesAndIndexReduction) {
  // R1 = 2, R0 = R0 + R1.
  EXPECT_EQ(run({st(Op::add, 1, 0), reg(Op::add, 0, 1)}, kState), 2.0);
  // State index 5 is 5 mod 4 = 1 (-3); register 9 is 9 mod 8 = 1.
  EXPECT_EQ(run({st(Op::add, 0, 5)}, kState), -3.0);
  EXPECT_EQ(run({st(Op::add, 1, 0), reg(Op::add, 0, 9)}, kState), 2.0);
  // Registers start at zero for every bid.
  Program p;
  p.code = {st(Op::add, 0, 0)};
  compile(p, kShape);
  EXPECT_EQ(bid(p, kState, kShape), bid(p, kState, kShape));
}

TEST(Program, IntronRemovalHandWorked) {
  // 0: R1 += S0      effective (R1 read by 3)
  // 1: R2 *= S1      intron    (R2 never read)
  // 2: R0 = exp(S3)  intron    (overwritten by the unary op 3)
  // 3: R0 = cos(R1)  effective
  // 4: R0 += S2      effective
  std::vector<Instruction> code = {st(Op::add, 1, 0), st(Op::mul, 2, 1), st(Op::exp, 0, 3),
                                   reg(Op::cos, 0, 1), st(Op::add, 0, 2)};
  EXPECT_EQ(effective_mask(code, kShape), (std::vector<bool>{true, false, false, true, true}));

  // A unary op reading its own destination keeps it live.
  std::vector<Instruction> self = {st(Op::add, 0, 0), reg(Op::cos, 0, 0)};
  EXPECT_EQ(effective_mask(self, kShape), (std::vector<bool>{true, true}));

  // The conditional reads its source register and keeps its destination.
  std::vector<Instruction> cond = {st(Op::add, 0, 1), st(Op::add, 3, 0), reg(Op::cond_negate, 0, 3),
                                   st(Op::add, 5, 0)};
  EXPECT_EQ(effective_mask(cond, kShape), (std::vector<bool>{true, true, true, false}));

  Program p;
  p.code = code;
  compile(p, kShape);
  ASSERT_EQ(p.effective.size(), 3u);
  EXPECT_EQ(p.effective[1].op, static_cast<uint8_t>(Op::cos));
}

TEST(Program, EffectiveSubsetBidsLikeTheWholeProgram) {
  Rng rng(11, 1);
  LearnerParams params;
  for (int trial = 0; trial < 300; ++trial) {
    Program p = random_program(rng, params, kShape);
    // The whole program, every instruction kept.
    std::vector<Instruction> all = resolve(p.code, kShape);
    for (int s = 0; s < 10; ++s) {
      double state[4];
      for (double& v : state) v = rng.uniform(-10, 10);
      double whole = execute(all, state, kShape);
      double eff = bid(p, state, kShape);
      ASSERT_EQ(std::bit_cast<uint64_t>(whole), std::bit_cast<uint64_t>(eff))
          << "trial " << trial;
    }
    ASSERT_LE(p.effective.size(), p.code.size());
  }
}

}  // namespace
}  // namespace sbb
