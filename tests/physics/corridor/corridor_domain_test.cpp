// tests/physics/corridor/corridor_domain_test.cpp: the corridor grid domain
// against hand-worked episodes: moves and walls of the grid, G = d / steps
// (1 exactly on a shortest path), the end rules, the point routines and the
// fixed evaluation sets, and its [domain] keys.
#include "physics/corridor/corridor_domain.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <set>

#include "base/config.h"

namespace corridor {
namespace {

sbb::Point point(int x, int y, int gx, int gy) {
  sbb::Point p;
  p.v[0] = x;
  p.v[1] = y;
  p.v[2] = gx;
  p.v[3] = gy;
  return p;
}

TEST(Corridor, ShortestPathGivesGOne) {
  auto task = make_corridor_task({});
  auto ep = task->make_episode();
  ep->reset(point(2, 4, 4, 5), task->evaluation_mode(), nullptr);  // d = 3
  auto obs = ep->observation();
  EXPECT_EQ((std::vector<double>(obs.begin(), obs.end())), (std::vector<double>{2, 4, 2, 1}));
  EXPECT_FALSE(ep->step(0).terminated);  // (3, 4)
  EXPECT_FALSE(ep->step(2).terminated);  // (3, 5)
  sbb::Step last = ep->step(0);          // (4, 5): the goal
  EXPECT_TRUE(last.terminated);
  EXPECT_FALSE(last.truncated);
  EXPECT_DOUBLE_EQ(last.reward, 1.0);
  sbb::HostContext ctx;
  sbb::Outcome o = ep->finish(&ctx);
  EXPECT_TRUE(o.solved);
  EXPECT_EQ(o.steps, 3);
  EXPECT_DOUBLE_EQ(o.G, 1.0);
  EXPECT_DOUBLE_EQ(o.raw_return, -0.01 - 0.01 + 1.0);
  EXPECT_EQ(o.reason, 0);  // "goal"
  EXPECT_EQ(ctx.episodes, 1);
}

TEST(Corridor, DetourLowersGAndWallsHold) {
  auto task = make_corridor_task({3, 3, 40});
  auto ep = task->make_episode();
  ep->reset(point(0, 0, 1, 0), task->evaluation_mode(), nullptr);  // d = 1
  ep->step(1);  // -x at the wall: stays at (0, 0)
  ep->step(3);  // -y at the wall: stays
  auto obs = ep->observation();
  EXPECT_EQ(obs[0], 0);
  EXPECT_EQ(obs[1], 0);
  ep->step(0);  // the goal after 3 steps
  sbb::Outcome o = ep->finish(nullptr);
  EXPECT_TRUE(o.solved);
  EXPECT_DOUBLE_EQ(o.G, 1.0 / 3.0);
}

TEST(Corridor, MaxStepsTruncatesWithGZero) {
  auto task = make_corridor_task({5, 5, 4});
  auto ep = task->make_episode();
  ep->reset(point(0, 0, 4, 4), task->evaluation_mode(), nullptr);
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(ep->step(1).truncated);
  sbb::Step s = ep->step(1);
  EXPECT_TRUE(s.truncated);
  EXPECT_FALSE(s.terminated);
  sbb::Outcome o = ep->finish(nullptr);
  EXPECT_FALSE(o.solved);
  EXPECT_EQ(o.G, 0.0);
  EXPECT_EQ(o.reason, 1);  // "max_steps"
  EXPECT_EQ(task->end_reasons()[1], "max_steps");
}

TEST(Corridor, PointRoutines) {
  auto task = make_corridor_task({7, 5, 40});
  sbb::Rng rng(3, 1);
  std::set<std::pair<int, int>> goals;
  for (int i = 0; i < 500; ++i) {
    sbb::Point s = task->sample_point(0, rng);  // "start": the centre goal
    EXPECT_EQ(s.v[2], 3);
    EXPECT_EQ(s.v[3], 2);
    EXPECT_FALSE(s.v[0] == s.v[2] && s.v[1] == s.v[3]) << "the start is never the goal";
    sbb::Point g = task->sample_point(1, rng);  // "start_goal": any goal
    EXPECT_GE(g.v[2], 0);
    EXPECT_LT(g.v[2], 7);
    EXPECT_LT(g.v[3], 5);
    EXPECT_FALSE(g.v[0] == g.v[2] && g.v[1] == g.v[3]);
    goals.insert({static_cast<int>(g.v[2]), static_cast<int>(g.v[3])});
  }
  EXPECT_EQ(goals.size(), 35u) << "every cell is drawn as a goal";
}

TEST(Corridor, EvaluationSetsAreFixedAndDiffer) {
  auto task = make_corridor_task({});
  auto v1 = task->evaluation_set(sbb::PointSet::validation, 50, 9);
  auto v2 = task->evaluation_set(sbb::PointSet::validation, 50, 9);
  auto t = task->evaluation_set(sbb::PointSet::test, 50, 9);
  ASSERT_EQ(v1.size(), 50u);
  int same = 0;
  for (size_t i = 0; i < v1.size(); ++i) {
    EXPECT_EQ(v1[i].id, static_cast<int64_t>(i));
    for (int k = 0; k < 4; ++k) EXPECT_EQ(v1[i].v[k], v2[i].v[k]);
    same += (v1[i].v[0] == t[i].v[0] && v1[i].v[1] == t[i].v[1]) ? 1 : 0;
  }
  EXPECT_LT(same, 25) << "validation and test use different streams";
}

TEST(Corridor, DomainKeysAndRejectedWorlds) {
  sbb::Config cfg = sbb::Config::from_string("[domain]\nwidth = 4\nheight = 1\n", "t.toml");
  sbb::ConfigTable d = cfg.root().table("domain");
  const physics::Domain dom = domain();
  try {
    dom.make_task(d, cfg);
    FAIL() << "height 1 accepted";
  } catch (const sbb::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("domain.height: expected an integer in [2, 1000], got 1"),
              std::string::npos) << e.what();
  }
  EXPECT_THROW(make_corridor_task({1, 5, 10}), std::invalid_argument);
  EXPECT_THROW(dom.step({}, std::cout, std::cerr), std::runtime_error);
  EXPECT_FALSE(dom.recognizes("anything.maze"));
}

}  // namespace
}  // namespace corridor
