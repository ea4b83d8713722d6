// tests/sbb/selection_test.cpp: fitness sharing on a hand-computed matrix and
// the breeder's removals.
#include "sbb/selection.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace sbb {
namespace {

TEST(Selection, MedianHandComputed) {
  EXPECT_EQ(median({}), 0.0);
  EXPECT_EQ(median({7.0}), 7.0);
  EXPECT_EQ(median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(median({4.0, 1.0, 3.0, 2.0}), 2.5);
  // One easy point that every host solves lifts the mean, not the median.
  EXPECT_EQ(median({0.1, 0.1, 0.1, 0.1, 1.0}), 0.1);
}

TEST(Selection, SharedFitnessHandComputed) {
  // Column sums 2, 1, 1, 0 (the last point is skipped).
  // s0 = (1/2)^3 + 0 + (0.5/1)^3 = 0.25
  // s1 = (1/2)^3 + 1 + (0.5/1)^3 = 1.25
  // s2 = 0
  std::vector<std::vector<double>> G = {{1, 0, 0.5, 0}, {1, 1, 0.5, 0}, {0, 0, 0, 0}};
  std::vector<double> s = shared_fitness(G);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_DOUBLE_EQ(s[0], 0.25);
  EXPECT_DOUBLE_EQ(s[1], 1.25);
  EXPECT_DOUBLE_EQ(s[2], 0.0);
}

TEST(Selection, SharingRewardsUniqueSolutions) {
  // Host 0 alone solves point 1; hosts 1..3 share point 0.
  std::vector<std::vector<double>> G = {{0, 0.5}, {1, 0}, {1, 0}, {1, 0}};
  std::vector<double> s = shared_fitness(G);
  EXPECT_DOUBLE_EQ(s[0], 1.0);
  EXPECT_DOUBLE_EQ(s[1], 1.0 / 27.0);
}

Level level_with_ids(std::vector<int64_t> ids) {
  Level l;
  for (int64_t id : ids) {
    Host h;
    h.id = id;
    l.hosts.push_back(h);
  }
  return l;
}

TEST(Selection, WorstHostsLowestFitnessThenOlderFirst) {
  Level l = level_with_ids({3, 5, 7, 9});
  std::vector<double> f = {1.25, 0.25, 0.0, 0.0};
  EXPECT_EQ(worst_hosts(l, f, 2), (std::vector<int>{2, 3}));
  EXPECT_EQ(worst_hosts(l, f, 3), (std::vector<int>{2, 3, 1}));
  remove_hosts(l, worst_hosts(l, f, 2));
  ASSERT_EQ(l.hosts.size(), 2u);
  EXPECT_EQ(l.hosts[0].id, 3);
  EXPECT_EQ(l.hosts[1].id, 5);
}

TEST(Selection, OrphansAreDeleted) {
  Level l;
  for (int64_t id = 0; id < 4; ++id) {
    Symbiont s;
    s.id = id;
    l.symbionts.push_back(s);
  }
  Host a, b;
  a.id = 0;
  a.members = {0, 1};
  b.id = 1;
  b.members = {1, 2};
  l.hosts = {a, b};
  EXPECT_EQ(remove_orphans(l), 1);
  ASSERT_EQ(l.symbionts.size(), 3u);
  EXPECT_EQ(find_symbiont(l, 3), -1);
  EXPECT_EQ(find_symbiont(l, 2), 2);
}

TEST(Selection, RemovePointsDropsTheirOutcomes) {
  std::vector<Point> points(10);
  Level l = level_with_ids({0, 1});
  for (int k = 0; k < 10; ++k) {
    points[k].id = k;
    for (Host& h : l.hosts) h.outcomes.push_back({k, {}});
  }
  Rng rng(1, 1);
  remove_points(points, l, 4, rng);
  EXPECT_EQ(points.size(), 6u);
  for (const Host& h : l.hosts) {
    ASSERT_EQ(h.outcomes.size(), 6u);
    for (size_t k = 0; k < 6; ++k) EXPECT_EQ(h.outcomes[k].point_id, points[k].id);
  }
  EXPECT_NO_THROW(outcome_matrix(l, points));
}

}  // namespace
}  // namespace sbb
