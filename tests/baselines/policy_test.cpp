// tests/baselines/policy_test.cpp: playing a policy on the adaptor and the
// parallel evaluation: the same outcomes for 1 and 2 threads, in set order.
#include "baselines/policy.h"

#include <gtest/gtest.h>

#include "baselines/sarsa/sarsa.h"
#include "physics/corridor/corridor_domain.h"

namespace baselines {
namespace {

// Walks +x, then +y once the column is right: reaches the centre goal of
// the corridor on a shortest path from any cell left of / below it.
class Scripted final : public Actor {
 public:
  Action act(std::span<const double> o) override {
    if (o[2] > 0) return {false, 0, 0.0};
    if (o[2] < 0) return {false, 1, 0.0};
    return {false, o[3] > 0 ? 2 : 3, 0.0};
  }
};
class ScriptedPolicy final : public Policy {
 public:
  std::unique_ptr<Actor> actor() const override { return std::make_unique<Scripted>(); }
  std::string describe() const override { return "scripted"; }
};

TEST(Policy, PlayRecordsEveryStep) {
  auto task = corridor::make_corridor_task({});
  auto ep = task->make_episode();
  Scripted actor;
  sbb::Rng rng(1, 1);
  std::vector<PlayedStep> trace;
  sbb::Outcome o = play(actor, *ep, task->sample_point(0, rng), task->evaluation_mode(), &trace);
  EXPECT_TRUE(o.solved);
  EXPECT_EQ(static_cast<size_t>(o.steps), trace.size());
  EXPECT_TRUE(trace.back().step.terminated);
  EXPECT_DOUBLE_EQ(o.G, 1.0);
}

TEST(Policy, EvaluationIsTheSameForOneAndTwoThreads) {
  auto task = corridor::make_corridor_task({});
  auto points = task->evaluation_set(sbb::PointSet::test, 64, 5);
  // A trained Sarsa policy (imperfect, so outcomes vary by point).
  sarsa::SarsaParams p;
  p.basis = sarsa::BasisKind::tiles;
  p.tilings = 4;
  p.tiles = {3, 3, 3, 3};
  p.lo = {0, 0, -9, -9};
  p.hi = {9, 9, 9, 9};
  p.reward = sarsa::RewardKind::step_cost;
  p.alpha = 0.2;
  p.episodes = 30;
  auto trained = sarsa::train_sarsa(*task, p).policy;
  SetOutcomes one = evaluate(*trained, *task, points, task->evaluation_mode(), 1);
  SetOutcomes two = evaluate(*trained, *task, points, task->evaluation_mode(), 2);
  EXPECT_EQ(one.outcomes, two.outcomes);
  EXPECT_EQ(one.solved, two.solved);
  EXPECT_EQ(one.mean_G, two.mean_G);
  // Slots are in set order: point i's outcome is the one played alone.
  auto ep = task->make_episode();
  auto actor = trained->actor();
  for (size_t i = 0; i < points.size(); i += 13)
    EXPECT_EQ(play(*actor, *ep, points[i], task->evaluation_mode()), one.outcomes[i]);
  SetOutcomes scripted = evaluate(ScriptedPolicy(), *task, points, task->evaluation_mode(), 2);
  EXPECT_EQ(scripted.solved, 64);
}

}  // namespace
}  // namespace baselines
