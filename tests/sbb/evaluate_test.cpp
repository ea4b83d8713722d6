// tests/sbb/evaluate_test.cpp: the cost estimate that orders a generation's
// training jobs (estimate_costs, longest_first), against hand-worked cases.
// That the order changes no result is tested by Run.BitIdenticalWithOneAndTwoThreads
// and the distributed runs (tests/experiments/mpi/).
#include "sbb/evaluate.h"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace sbb
