// tests/baselines/treegp/tree_test.cpp: the tree GP operators: protected
// division, ATG and IFLTZ, evaluation of hand-built trees with ADFs, creation
// depths, and crossover keeping trees valid and within the depth limit.
#include "baselines/treegp/tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace baselines::treegp {
namespace {

Node n(Op op, double v = 0.0) { return {op, v}; }

TEST(TreeFunctions, ProtectedDivisionAtgIfltz) {
  EXPECT_EQ(protected_div(3.0, 0.0), 1.0);
  EXPECT_EQ(protected_div(-3.0, -0.0), 1.0);
  EXPECT_EQ(protected_div(3.0, 2.0), 1.5);
  EXPECT_EQ(atg(0.0, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(atg(1.0, 0.0), std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(atg(-1.0, -1.0), -3.0 * std::numbers::pi / 4);
  EXPECT_EQ(ifltz(-0.5, 2.0, 3.0), 2.0);
  EXPECT_EQ(ifltz(0.0, 2.0, 3.0), 3.0);  // zero is not less than zero
  EXPECT_EQ(ifltz(0.5, 2.0, 3.0), 3.0);
}

// (+ x (% y 0)) = x + 1; (IFLTZ theta_c (ATG y x) (- theta_s 0.5)).
TEST(TreeEvaluate, HandBuiltTrees) {
  const double obs[4] = {2.0, -3.0, 0.25, 1.5};
  Program p;
  p.rpb = {n(Op::add), n(Op::x), n(Op::div), n(Op::y), n(Op::constant, 0.0)};
  EXPECT_DOUBLE_EQ(evaluate(p, obs), 3.0);
  p.rpb = {n(Op::ifltz), n(Op::theta_c), n(Op::atg), n(Op::y), n(Op::x), n(Op::sub),
           n(Op::theta_s), n(Op::constant, 0.5)};
  EXPECT_DOUBLE_EQ(evaluate(p, obs), 1.0);
  const double neg[4] = {2.0, -3.0, -0.25, 1.5};
  EXPECT_DOUBLE_EQ(evaluate(p, neg), std::atan2(-3.0, 2.0));
}

// ADF0(a, b) = a * b - b; ADF1(a, b) = a. RPB (ADF0 x (ADF1 y theta_s)) =
// x * y - y.
TEST(TreeEvaluate, AdfsTakeTheirArguments) {
  const double obs[4] = {2.0, -3.0, 0.25, 1.5};
  Program p;
  p.adfs = {{n(Op::sub), n(Op::mul), n(Op::arg0), n(Op::arg1), n(Op::arg1)}, {n(Op::arg0)}};
  p.rpb = {n(Op::adf0), n(Op::x), n(Op::adf1), n(Op::y), n(Op::theta_s)};
  ASSERT_TRUE(valid(p));
  EXPECT_DOUBLE_EQ(evaluate(p, obs), 2.0 * -3.0 - -3.0);
}

TEST(TreeValid, RejectsMalformedTrees) {
  Program p;
  p.rpb = {n(Op::add), n(Op::x)};  // missing argument
  EXPECT_FALSE(valid(p));
  p.rpb = {n(Op::x), n(Op::y)};  // trailing node
  EXPECT_FALSE(valid(p));
  p.rpb = {n(Op::adf0), n(Op::x), n(Op::y)};  // no ADF0
  EXPECT_FALSE(valid(p));
  p.rpb = {n(Op::arg0)};  // ARG outside an ADF
  EXPECT_FALSE(valid(p));
  p.rpb = {n(Op::x)};
  p.adfs = {{n(Op::adf0), n(Op::arg0), n(Op::arg1)}};  // an ADF calling an ADF
  EXPECT_FALSE(valid(p));
}

TEST(TreeCreate, TheConstantOnlyWhereAsked) {
  // Thesis A.0.1's terminal set T = (x, y, theta_c, theta_s) has no R; Koza's
  // truck has it (BranchSet::constant, treegp.ephemeral_constant).
  auto constants = [](bool constant) {
    sbb::Rng rng(9, 1);
    int count = 0, terminals = 0;
    for (int i = 0; i < 200; ++i) {
      const Program p = make_ramped(i, 2, 2, 6, constant, rng);
      std::vector<const Branch*> branches{&p.rpb};
      for (const Branch& a : p.adfs) branches.push_back(&a);
      for (const Branch* b : branches)
        for (const Node& nd : *b) {
          terminals += !is_function(nd.op);
          if (nd.op == Op::constant) {
            ++count;
            EXPECT_GE(nd.value, -1.0);
            EXPECT_LE(nd.value, 1.0);
          }
        }
    }
    EXPECT_GT(terminals, 1000);
    return count;
  };
  EXPECT_EQ(constants(false), 0);
  EXPECT_GT(constants(true), 100);  // about 1 terminal in 5 to 7
}

TEST(TreeCreate, FullAndGrowDepths) {
  sbb::Rng rng(5, 5);
  for (int d = 1; d <= 6; ++d) {
    for (int k = 0; k < 20; ++k) {
      Branch f = make_full({false, 2}, d, rng);
      EXPECT_EQ(depth(f), d);
      Branch g = make_grow({true, 0}, d, rng);
      EXPECT_LE(depth(g), d);
      EXPECT_GE(depth(g), 1);  // the root is a function
    }
  }
  // Ramped half-and-half: depths cycle 2..6, full then grow.
  for (int i = 0; i < 20; ++i) {
    Program p = make_ramped(i, 3, 2, 6, true, rng);
    ASSERT_TRUE(valid(p));
    ASSERT_EQ(p.adfs.size(), 3u);
    if ((i / 5) % 2 == 0) EXPECT_EQ(depth(p.rpb), 2 + i % 5);
    else EXPECT_LE(depth(p.rpb), 2 + i % 5);
  }
}

// Crossover: 2000 offspring of ramped parents with 2 ADFs stay valid and
// within the depth limit, change at most one branch, and with a tight limit
// many fall back to the first parent.
TEST(TreeCrossover, KeepsTreesValidAndWithinLimits) {
  sbb::Rng rng(9, 9);
  std::vector<Program> pop;
  for (int i = 0; i < 100; ++i) pop.push_back(make_ramped(i, 2, 2, 6, true, rng));
  int changed = 0;
  for (int k = 0; k < 2000; ++k) {
    const Program& a = pop[rng.below(100)];
    const Program& b = pop[rng.below(100)];
    Program c = crossover(a, b, 0.9, 8, rng);
    ASSERT_TRUE(valid(c));
    ASSERT_LE(depth(c.rpb), std::max(8, depth(a.rpb)));
    int branches_changed = c.rpb != a.rpb ? 1 : 0;
    for (size_t f = 0; f < 2; ++f) {
      branches_changed += c.adfs[f] != a.adfs[f] ? 1 : 0;
      ASSERT_LE(depth(c.adfs[f]), std::max(8, depth(a.adfs[f])));
    }
    ASSERT_LE(branches_changed, 1);
    changed += branches_changed;
    pop[k % 100] = std::move(c);
  }
  EXPECT_GT(changed, 1000);
  // A limit below every parent's depth: every child is its first parent.
  Program deep = make_ramped(4, 0, 2, 6, true, rng);  // full, depth 6
  for (int k = 0; k < 50; ++k) {
    Program c = crossover(deep, deep, 0.0, 0, rng);  // terminals swapped for terminals
    EXPECT_EQ(c.rpb.size(), deep.rpb.size());
  }
}

TEST(TreePrint, PrefixForm) {
  Program p;
  p.adfs = {{n(Op::mul), n(Op::arg0), n(Op::arg1)}};
  p.rpb = {n(Op::adf0), n(Op::x), n(Op::constant, 0.5)};
  EXPECT_EQ(to_string(p), "ADF0(ARG0, ARG1): (* ARG0 ARG1)\nRPB: (ADF0 x 0.5)");
  EXPECT_EQ(parse_program(to_string(p)), p);
}

// Printing and parsing give random programs back exactly (constants too).
TEST(TreePrint, ParseInvertsPrint) {
  sbb::Rng rng(21, 21);
  for (int i = 0; i < 200; ++i) {
    Program p = make_ramped(i, i % 5, 2, 6, true, rng);
    ASSERT_EQ(parse_program(to_string(p)), p) << to_string(p);
  }
  EXPECT_THROW(parse_program("RPB: (+ x)"), std::invalid_argument);
  EXPECT_THROW(parse_program("RPB: (+ x y) z"), std::invalid_argument);
  EXPECT_THROW(parse_program("RPB: (foo x y)"), std::invalid_argument);
  EXPECT_THROW(parse_program("ADF0(ARG0, ARG1): ARG0"), std::invalid_argument);  // no RPB
}

}  // namespace
}  // namespace baselines::treegp
