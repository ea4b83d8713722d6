// tests/baselines/sarsa/sarsa_test.cpp: Sarsa(lambda) learns the corridor
// (a grid with a known optimum: the greedy policy walks shortest paths, G =
// 1) with tile coding and with the Fourier basis; training is deterministic
// for a seed; parameters out of range are refused; the truck reward of
// thesis 5.3.3.
#include "baselines/sarsa/sarsa.h"

#include <gtest/gtest.h>

#include <cmath>

#include "physics/corridor/corridor_domain.h"
#include "physics/truck/truck_task.h"
#include "worlds/truck_world.h"

namespace baselines::sarsa {
namespace {

// Tabular tile coding on the 5 x 5 corridor: one tiling whose tiles are the
// cells (observation {x, y, gx - x, gy - y}; with the goal fixed at the
// centre the first two decide the rest).
SarsaParams corridor_params() {
  SarsaParams p;
  p.basis = BasisKind::tiles;
  p.tilings = 1;
  p.tiles = {5, 5, 1, 1};
  p.lo = {-0.5, -0.5, -5.0, -5.0};
  p.hi = {4.5, 4.5, 5.0, 5.0};
  p.memory = 4096;
  p.trace = TraceKind::replacing;
  p.reward = RewardKind::step_cost;
  p.alpha = 0.5;
  p.gamma = 1.0;
  p.lambda = 0.9;
  p.epsilon = 0.1;
  p.episodes = 1000;
  p.seed = 3;
  return p;
}

std::unique_ptr<sbb::Task> corridor5() {
  corridor::CorridorSpec spec;
  spec.width = 5;
  spec.height = 5;
  spec.max_steps = 30;
  return corridor::make_corridor_task(spec);
}

TEST(Sarsa, LearnsTheCorridorShortestPathsWithTileCoding) {
  auto task = corridor5();
  SarsaResult r = train_sarsa(*task, corridor_params());
  ASSERT_EQ(r.curve.size(), 1000u);
  auto points = task->evaluation_set(sbb::PointSet::test, 100, 11);
  SetOutcomes o = evaluate(*r.policy, *task, points, task->evaluation_mode(), 1);
  // Every start solved on a shortest path (G = d / steps = 1), except the
  // goal cell itself if drawn.
  EXPECT_EQ(o.solved, 100);
  for (const sbb::Outcome& e : o.outcomes) EXPECT_DOUBLE_EQ(e.G, 1.0);
  // The untrained policy (all values 0: always action 0) does not.
  SarsaParams none = corridor_params();
  none.episodes = 0;
  SetOutcomes o0 = evaluate(*train_sarsa(*task, none).policy, *task, points,
                            task->evaluation_mode(), 1);
  EXPECT_LT(o0.solved, 50);
}

TEST(Sarsa, LearnsTheCorridorWithTheFourierBasis) {
  auto task = corridor5();
  SarsaParams p = corridor_params();
  p.basis = BasisKind::fourier;
  p.fourier_order = 4;
  p.lo = {0.0, 0.0, -4.0, -4.0};
  p.hi = {4.0, 4.0, 4.0, 4.0};
  p.trace = TraceKind::accumulating;
  // 625 functions of rate alpha / ||c||: a full update moves Q by about
  // alpha * sum phi_i^2 / ||c_i||, so alpha is far below tile coding's.
  p.alpha = 0.003;
  p.episodes = 2000;
  SarsaResult r = train_sarsa(*task, p);
  auto points = task->evaluation_set(sbb::PointSet::test, 100, 11);
  SetOutcomes o = evaluate(*r.policy, *task, points, task->evaluation_mode(), 1);
  EXPECT_EQ(o.solved, 100);
  EXPECT_GE(o.mean_G, 0.99);
}

TEST(Sarsa, SameSeedSameWeightsOtherSeedOther) {
  auto task = corridor5();
  SarsaParams p = corridor_params();
  p.episodes = 50;
  SarsaResult a = train_sarsa(*task, p);
  SarsaResult b = train_sarsa(*task, p);
  EXPECT_EQ(a.policy->q().weights, b.policy->q().weights);
  EXPECT_EQ(a.steps, b.steps);
  p.seed = 4;
  SarsaResult c = train_sarsa(*task, p);
  EXPECT_NE(a.policy->q().weights, c.policy->q().weights);
}

TEST(Sarsa, RejectsParametersOutOfRange) {
  auto task = corridor5();
  SarsaParams p = corridor_params();
  p.lo = {0.0};
  EXPECT_THROW(train_sarsa(*task, p), std::invalid_argument);
  p = corridor_params();
  p.alpha = 0.0;
  EXPECT_THROW(train_sarsa(*task, p), std::invalid_argument);
  p = corridor_params();
  p.reward = RewardKind::truck;  // the corridor has no jackknife
  EXPECT_THROW(train_sarsa(*task, p), std::invalid_argument);
}

// The truck reward (thesis 5.3.3): an episode's return is C - sqrt(x^2 +
// y^2 + theta_s^2) + 1 on the final state (C = 0), or -600 after a
// jackknife (an 80-degree lock from (10, 0) jackknifes soon).
TEST(Sarsa, TruckRewardOfSection533) {
  auto world = worlds::parse_truck_world(
                   "[truck]\ncab_length = 6.0\nsemi_length = 14.0\nstep_distance = 1.0\n"
                   "max_steps = 600\nsteering_deg = [0.0, 80.0]\n[field]\nx = [0.0, 100.0]\n"
                   "y = [-100.0, 100.0]\n",
                   "no_wall")
                   .world;
  auto task = truck::make_truck_task(world, {});
  SarsaParams p;
  p.basis = BasisKind::tiles;
  p.tiles = {4, 4, 4, 4};
  p.lo = {0.0, -100.0, -3.2, -3.2};
  p.hi = {100.0, 100.0, 3.2, 3.2};
  p.reward = RewardKind::truck;
  p.epsilon = 0.0;  // all values 0: ties broken at random between the two actions
  p.alpha = 0.1;
  SarsaAgent agent(*task, p);
  auto ep = task->make_episode();
  // Train until an episode ends by jackknife; check every return on the way.
  bool jack = false;
  for (int i = 0; i < 200 && !jack; ++i) {
    TrainingEpisode e = agent.run_episode(*ep, truck::make_point({10.0, 0.0, 0.0, 0.0}),
                                          task->evaluation_mode());
    if (e.outcome.reason == truck::kJackknife) {
      EXPECT_DOUBLE_EQ(e.ret, -600.0);
      jack = true;
    } else {
      std::span<const double> o = ep->observation();
      EXPECT_DOUBLE_EQ(e.ret, 1.0 - std::sqrt(o[0] * o[0] + o[1] * o[1] + o[3] * o[3]));
    }
  }
  EXPECT_TRUE(jack);
}

}  // namespace
}  // namespace baselines::sarsa
