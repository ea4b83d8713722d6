// tests/sbb/policy_test.cpp: a hand-built two-level policy descends to the
// expected atomic action; ties and non-finite bids.
#include "sbb/policy.h"

#include <gtest/gtest.h>

namespace sbb {
namespace {

constexpr ProgramShape kShape{8, 3};

// A symbiont whose bid is +state[k] (sign > 0) or -state[k].
Symbiont bidder(int64_t id, int32_t action, int k, int sign) {
  Symbiont s;
  s.id = id;
  s.action = action;
  Instruction in{static_cast<uint8_t>(sign > 0 ? Op::add : Op::sub), 1, 0, static_cast<uint8_t>(k)};
  s.program.code = {in};
  compile(s.program, kShape);
  return s;
}

Host team(int64_t id, std::vector<int64_t> members) {
  Host h;
  h.id = id;
  h.members = std::move(members);
  return h;
}

// Level 0: host A = {+x0 -> action 0, -x0 -> action 1},
//          host B = {+x1 -> action 2, -x1 -> action 3}.
// Level 1: host T = {+x2 -> A, -x2 -> B}.
struct TwoLevels {
  std::vector<Level> frozen;
  Level top;
  TwoLevels() {
    Level l0;
    l0.symbionts = {bidder(0, 0, 0, +1), bidder(1, 1, 0, -1), bidder(2, 2, 1, +1),
                    bidder(3, 3, 1, -1)};
    l0.hosts = {team(10, {0, 1}), team(11, {2, 3})};
    frozen.push_back(l0);
    top.symbionts = {bidder(20, 0, 2, +1), bidder(21, 1, 2, -1)};
    top.hosts = {team(30, {20, 21})};
  }
};

TEST(Policy, TwoLevelDescent) {
  TwoLevels p;
  PolicyGraph g(p.frozen, p.top, kShape);
  ASSERT_EQ(g.levels(), 2);
  struct Case { double x0, x1, x2; int action; };
  for (Case c : {Case{1, 5, 1, 0}, Case{-1, 5, 1, 1}, Case{1, 5, -1, 2}, Case{1, -5, -1, 3}}) {
    double s[3] = {c.x0, c.x1, c.x2};
    Decision d = g.decide(1, 0, s);
    EXPECT_EQ(d.action, c.action) << c.x0 << " " << c.x1 << " " << c.x2;
    EXPECT_EQ(d.levels, 2);
    EXPECT_EQ(d.choices[0].host, 0);
    EXPECT_EQ(d.choices[0].symbiont_id, c.x2 > 0 ? 20 : 21);
    EXPECT_EQ(d.choices[0].bid, std::abs(c.x2));
    EXPECT_EQ(d.choices[1].host, c.x2 > 0 ? 0 : 1);
  }
}

TEST(Policy, TiesGoToTheLowestSymbiontId) {
  TwoLevels p;
  PolicyGraph g(p.frozen, p.top, kShape);
  double s[3] = {0, 0, 0};  // every bid is 0
  Decision d = g.decide(1, 0, s);
  EXPECT_EQ(d.choices[0].symbiont_id, 20);
  EXPECT_EQ(d.action, 0);
}

TEST(Policy, LevelZeroHostsDecideDirectly) {
  TwoLevels p;
  PolicyGraph g(p.frozen, Level{}, kShape);
  ASSERT_EQ(g.levels(), 1);
  double s[3] = {0, -2, 0};
  EXPECT_EQ(g.decide(0, 1, s).action, 3);
}

TEST(Policy, MissingMemberIsAnError) {
  TwoLevels p;
  p.top.hosts[0].members.push_back(99);
  EXPECT_THROW(PolicyGraph(p.frozen, p.top, kShape), std::logic_error);
}

}  // namespace
}  // namespace sbb
