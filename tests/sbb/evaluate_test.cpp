// tests/sbb/evaluate_test.cpp: the cost estimate that orders a generation's
// training jobs (estimate_costs, longest_first), against hand-worked cases;
// episodes played in SIMD lanes against the same episodes one at a time.
// That the order changes no result is tested by Run.BitIdenticalWithOneAndTwoThreads
// and the distributed runs (tests/experiments/mpi/).
#include "sbb/evaluate.h"

#include <gtest/gtest.h>

#include <bit>

#include "physics/corridor/corridor_domain.h"
#include "sbb/variation.h"

namespace sbb {
namespace {

Host host_with_steps(int64_t id, std::vector<int32_t> steps) {
  Host h;
  h.id = id;
  for (size_t k = 0; k < steps.size(); ++k) {
    PointOutcome o;
    o.point_id = static_cast<int64_t>(k);
    o.outcome.steps = steps[k];
    h.outcomes.push_back(o);
  }
  return h;
}

TrainingJob job(int host, const std::vector<Point>& points, size_t n) {
  TrainingJob j;
  j.host = host;
  for (size_t k = 0; k < n; ++k) j.points.push_back(&points[k]);
  return j;
}

TEST(EstimateCosts, OldHostsByTheirOwnMeanNewHostsByTheLevels) {
  Level level;
  level.hosts = {host_with_steps(1, {10, 30}), host_with_steps(2, {100}), host_with_steps(3, {})};
  const std::vector<Point> points(3);
  std::vector<TrainingJob> jobs = {job(0, points, 3), job(1, points, 1), job(2, points, 2)};
  estimate_costs(level, jobs);
  EXPECT_DOUBLE_EQ(jobs[0].expected_steps, 3 * 20.0);       // mean of 10 and 30
  EXPECT_DOUBLE_EQ(jobs[1].expected_steps, 1 * 100.0);
  EXPECT_DOUBLE_EQ(jobs[2].expected_steps, 2 * 140.0 / 3);  // (10 + 30 + 100) / 3 episodes
  EXPECT_EQ(longest_first(jobs), (std::vector<int>{1, 2, 0}));
}

TEST(EstimateCosts, WithoutAnyOutcomeEveryEpisodeCountsOne) {
  Level level;
  level.hosts = {host_with_steps(1, {}), host_with_steps(2, {})};
  const std::vector<Point> points(4);
  std::vector<TrainingJob> jobs = {job(0, points, 2), job(1, points, 4)};
  estimate_costs(level, jobs);
  EXPECT_DOUBLE_EQ(jobs[0].expected_steps, 2.0);
  EXPECT_DOUBLE_EQ(jobs[1].expected_steps, 4.0);
  EXPECT_EQ(longest_first(jobs), (std::vector<int>{1, 0}));
}

TEST(LongestFirst, TiesKeepTheJobOrder) {
  std::vector<TrainingJob> jobs(4);
  for (size_t k = 0; k < jobs.size(); ++k) jobs[k].expected_steps = k == 2 ? 9.0 : 5.0;
  EXPECT_EQ(longest_first(jobs), (std::vector<int>{2, 0, 1, 3}));
}

// Random hosts on the corridor (whose reset ignores the context), each
// playing 23 points: in lanes (every lane refilled as its episode ends) and
// one after the other give the same outcomes, and the same context bits
// when the contributions are added in point order.
TEST(Lanes, EpisodesInLanesEqualOneAfterTheOther) {
  std::unique_ptr<Task> task = corridor::make_corridor_task({});
  ASSERT_FALSE(task->reset_reads_context());
  Rng rng(5, 5);
  const ProgramShape shape{8, task->state_dim()};
  LearnerParams params;
  Level level;
  for (int h = 0; h < 12; ++h) {
    Host host;
    host.id = h;
    for (int m = 0; m < 6; ++m) {
      Symbiont s;
      s.id = static_cast<int64_t>(level.symbionts.size());
      s.action = static_cast<int32_t>(rng.below(static_cast<uint32_t>(task->num_actions())));
      s.program = random_program(rng, params, shape);
      level.symbionts.push_back(s);
      host.members.push_back(s.id);
    }
    level.hosts.push_back(host);
  }
  std::vector<Point> points;
  for (int k = 0; k < 23; ++k) {
    points.push_back(task->sample_point(0, rng));
    points.back().id = k;
  }
  std::vector<const Point*> ptrs;
  for (const Point& p : points) ptrs.push_back(&p);
  EpisodePool pool(*task, 1);
  const EpisodeLanes simulators = pool.lanes(0);
  const std::span<Episode* const> all = simulators.episodes;
  for (bool lanes : {true, false}) {
    PolicyGraph graph(std::vector<Level>{}, level, shape, BidEngine::compiled, lanes);
    for (int h = 0; h < 12; ++h) {
      // All the simulators in flight, or a few (a number that does not
      // divide the points), or one: the same results.
      const size_t in_flight = h % 3 == 0 ? all.size() : h % 3 == 1 ? 5 : 1;
      HostContext one{3, 0.1}, many{3, 0.1};
      std::vector<Outcome> expected(points.size()), got(points.size());
      for (size_t k = 0; k < points.size(); ++k)
        expected[k] = run_episode(graph, 0, h, pool.at(0), points[k], task->evaluation_mode(),
                                  &one, nullptr);
      run_episodes_in_lanes(graph, 0, h, *task, all.first(in_flight), ptrs, task->evaluation_mode(),
                            &many, got.data());
      EXPECT_EQ(got, expected) << "host " << h << ", " << in_flight << " in flight";
      EXPECT_EQ(many.episodes, one.episodes);
      EXPECT_EQ(std::bit_cast<uint64_t>(many.sum_return), std::bit_cast<uint64_t>(one.sum_return));
      // Validation and test episodes: no context.
      run_episodes_in_lanes(graph, 0, h, *task, all.first(in_flight), ptrs, task->evaluation_mode(),
                            nullptr, got.data());
      for (size_t k = 0; k < points.size(); ++k)
        EXPECT_EQ(got[k], run_episode(graph, 0, h, pool.at(0), points[k], task->evaluation_mode(),
                                      nullptr, nullptr));
    }
  }
}

}  // namespace
}  // namespace sbb
