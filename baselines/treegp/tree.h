// baselines/treegp/tree.h: Koza-style program trees with automatically
// defined functions (Koza 1992, 1994), for the truck baseline of thesis
// Appendix A: the representation, its evaluation, ramped half-and-half
// creation and subtree crossover. Every choice is in docs/baselines.md.
//
//   functions  + - * % (protected division), ATG (two-argument arctangent),
//              IFLTZ (if the first argument < 0 then the second else the
//              third); in the result-producing branch also ADF0..ADF3 (two
//              arguments each; ADFs never call ADFs)
//   terminals  x y theta_c theta_s (the observation's variables 0..3: thesis
//              A.0.1's T), where asked the ephemeral random constant R
//              (Koza's truck: uniform on [-1, 1]; not in the thesis's T);
//              in an ADF also its arguments ARG0 ARG1
//
// A branch is a vector of nodes in prefix order; depth counts edges (a lone
// terminal has depth 0, as in Koza).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "base/rng.h"

namespace baselines::treegp {

enum class Op : uint8_t {
  add, sub, mul, div, atg, ifltz,           // functions
  x, y, theta_c, theta_s, constant,         // terminals of every branch
  arg0, arg1,                               // terminals of ADFs
  adf0, adf1, adf2, adf3,                   // functions of the RPB
};
inline constexpr int kMaxAdfs = 4;

struct Node {
  Op op = Op::x;
  double value = 0.0;  // the constant of Op::constant
  friend bool operator==(const Node&, const Node&) = default;
};

using Branch = std::vector<Node>;

// An individual: the result-producing branch and 0..4 ADFs of 2 arguments.
struct Program {
  Branch rpb;
  std::vector<Branch> adfs;
  friend bool operator==(const Program&, const Program&) = default;
};

int arity(Op op);
bool is_function(Op op);

// Koza's protected division: a / b, 1 when b == 0.
double protected_div(double a, double b);
// ATG: atan2(a, b) in (-pi, pi], 0 for (0, 0).
double atg(double a, double b);
// IFLTZ: a < 0 ? b : c.
double ifltz(double a, double b, double c);

// The value of the program on observation `obs` (>= 4 values).
double evaluate(const Program& p, std::span<const double> obs);

// End (one past) of the subtree rooted at `i`.
size_t subtree_end(const Branch& b, size_t i);
// Depth of the whole branch, and of the subtree at i.
int depth(const Branch& b);
// True if every node's arguments are present (prefix order closes exactly
// once at the end), ADF calls only name existing ADFs and only in the RPB,
// and ARG terminals only appear in ADFs.
bool valid(const Program& p);

// What a branch may contain.
struct BranchSet {
  bool adf = false;       // an ADF branch (ARG0/ARG1 terminals, no ADF calls)
  int adfs = 0;           // RPB: ADFs it may call
  bool constant = false;  // new branches draw R among their terminals (a
                          // branch read from text may hold R either way)
};

// Koza's creation methods: full (every path reaches `depth`) and grow (any
// shape up to `depth`; the root is a function when depth > 0).
Branch make_full(const BranchSet& set, int depth, sbb::Rng& rng);
Branch make_grow(const BranchSet& set, int depth, sbb::Rng& rng);

// Ramped half-and-half over initial depths min_depth..max_depth: individual
// number `index` gets depth min + index mod (max - min + 1), full for
// even (index / levels), grow for odd. Every branch of an individual is made
// with the same depth and method.
// `constant`: R among the terminals (BranchSet::constant).
Program make_ramped(int index, int adfs, int min_depth, int max_depth, bool constant,
                    sbb::Rng& rng);

// Subtree crossover (Koza): a point of `a` is drawn, internal (a function)
// with probability `internal` when the branch has one, else a terminal; its
// branch type fixes the branch of `b` the second point is drawn from, by the
// same rule. The child is `a` with that subtree replaced by `b`'s. If the
// child's branch is deeper than `max_depth`, the child is `a` unchanged.
Program crossover(const Program& a, const Program& b, double internal, int max_depth,
                  sbb::Rng& rng);

// A readable prefix form, one line per branch, ADFs first:
//   ADF0(ARG0, ARG1): (* ARG0 ARG1)
//   RPB: (+ x (ADF0 y 0.5))
// Constants are written with 17 significant digits, so parse_program gives
// the same program back.
std::string to_string(const Program& p);

// The inverse of to_string. Throws std::invalid_argument on malformed text.
Program parse_program(const std::string& text);

}  // namespace baselines::treegp
