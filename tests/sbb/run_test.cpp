// tests/sbb/run_test.cpp: the generation loop and the phase schedule on the
// corridor test domain: population sizes, breeder selection, hierarchy,
// determinism across thread counts, learning, loaded levels. Reading the
// configuration is run_config_test.cpp's.
#include "sbb/run.h"

#include <gtest/gtest.h>

#include "tests/sbb/run_fixture.h"

#include <algorithm>
#include <set>

#include "physics/corridor/corridor_domain.h"

namespace sbb {
namespace {

using run_fixture::Experiment;
using run_fixture::kBase;
using run_fixture::kOnePhase;
using run_fixture::kTwoLevels;

TEST(Run, PopulationSizesFollowTheBreeder) {
  Experiment s(kOnePhase);
  Learner learner(*s.task, s.rc);
  for (int g = 0; g < 4; ++g) {
    GenerationStats st = learner.run_generation();
    const RunState& state = learner.state();
    EXPECT_EQ(static_cast<int>(st.host_ids.size()), s.rc.params.hsize);
    EXPECT_EQ(static_cast<int>(state.current.hosts.size()), s.rc.params.hsize - s.rc.params.hgap);
    EXPECT_EQ(static_cast<int>(state.points.size()), s.rc.params.psize - s.rc.params.pgap);
    // Every surviving host holds an outcome for every surviving point.
    for (const Host& h : state.current.hosts) EXPECT_EQ(h.outcomes.size(), state.points.size());
    // Only new pairs were evaluated: the first generation evaluates all
    // hsize x psize pairs, later ones the children on all points and the
    // survivors on the new points.
    int64_t expected = g == 0 ? 20 * 20 : 10 * 20 + 10 * 5;
    EXPECT_EQ(st.episodes, expected);
  }
  EXPECT_TRUE(learner.finished());
}

TEST(Run, BreederRemovesExactlyTheWorstHosts) {
  Experiment s(kOnePhase);
  Learner learner(*s.task, s.rc);
  for (int g = 0; g < 3; ++g) {
    GenerationStats st = learner.run_generation();
    // Rank the evaluated hosts as the breeder must: by shared fitness, ties
    // removing the lower id first.
    std::vector<size_t> order(st.host_ids.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      if (st.host_shared[a] != st.host_shared[b]) return st.host_shared[a] < st.host_shared[b];
      return st.host_ids[a] < st.host_ids[b];
    });
    std::set<int64_t> expected;
    for (size_t i = s.rc.params.hgap; i < order.size(); ++i) expected.insert(st.host_ids[order[i]]);
    std::set<int64_t> survivors;
    for (const Host& h : learner.state().current.hosts) survivors.insert(h.id);
    EXPECT_EQ(survivors, expected);
    // No orphans, no missing members.
    std::set<int64_t> used;
    for (const Host& h : learner.state().current.hosts) used.insert(h.members.begin(), h.members.end());
    EXPECT_EQ(used.size(), learner.state().current.symbionts.size());
  }
}

TEST(Run, NewLevelFreezesTheCurrentOne) {
  Experiment s(kTwoLevels);
  Learner learner(*s.task, s.rc);
  for (int g = 0; g < 3; ++g) learner.run_generation();
  EXPECT_EQ(learner.state().level(), 0);
  std::vector<int64_t> level0_ids;
  for (const Host& h : learner.state().current.hosts) level0_ids.push_back(h.id);
  learner.run_generation();
  const RunState& st = learner.state();
  ASSERT_EQ(st.level(), 1);
  ASSERT_EQ(st.frozen[0].hosts.size(), level0_ids.size());
  for (size_t i = 0; i < level0_ids.size(); ++i) EXPECT_EQ(st.frozen[0].hosts[i].id, level0_ids[i]);
  // Level-1 actions index the frozen hosts.
  for (const Symbiont& sym : st.current.symbionts) {
    EXPECT_GE(sym.action, 0);
    EXPECT_LT(sym.action, static_cast<int>(level0_ids.size()));
  }
  for (int g = 0; g < 2; ++g) learner.run_generation();
  EXPECT_TRUE(learner.finished());
  ChampionReport r = learner.select_champion();
  EXPECT_EQ(r.level, 1);
  EXPECT_EQ(r.validation_solved.size(), learner.state().current.hosts.size());
  EXPECT_EQ(r.test.outcomes.size(), 60u);
}

TEST(Run, ContinueKeepsTheLevelAndRenewsThePoints) {
  Experiment s(R"(
[[phase]]
level = "new"
generations = 2
points = "start_goal"
[[phase]]
level = "continue"
generations = 2
points = "start"
)");
  Learner learner(*s.task, s.rc);
  learner.run_generation();
  learner.run_generation();
  std::vector<int64_t> before;
  for (const Point& p : learner.state().points) before.push_back(p.id);
  learner.run_generation();
  const RunState& st = learner.state();
  EXPECT_EQ(st.level(), 0);
  EXPECT_TRUE(st.frozen.empty());
  for (const Point& p : st.points) {
    EXPECT_GT(p.id, before.back());  // all points are new
    // "start" points have the goal at the centre of the 9 x 9 grid.
    EXPECT_EQ(p.v[2], 4);
    EXPECT_EQ(p.v[3], 4);
  }
}

uint64_t run_with_threads(int threads, ChampionReport* report) {
  Experiment s(kTwoLevels, {"run.threads=" + std::to_string(threads)});
  Learner learner(*s.task, s.rc);
  RunObserver quiet;
  EXPECT_TRUE(learner.run(quiet));
  *report = learner.select_champion();
  return fingerprint(learner.state());
}

TEST(Run, BitIdenticalWithOneAndTwoThreads) {
  ChampionReport r1, r2;
  uint64_t a = run_with_threads(1, &r1);
  uint64_t b = run_with_threads(2, &r2);
  EXPECT_EQ(a, b);
  EXPECT_EQ(r1.host_id, r2.host_id);
  EXPECT_EQ(r1.validation_solved, r2.validation_solved);
  EXPECT_EQ(r1.test.outcomes, r2.test.outcomes);
  // And a different seed gives a different run.
  Experiment s(kTwoLevels, {"run.seed=8"});
  Learner other(*s.task, s.rc);
  RunObserver quiet;
  other.run(quiet);
  EXPECT_NE(fingerprint(other.state()), a);
}

TEST(Run, LearnsTheCorridorOptimum) {
  // Monolithic evolution on the 9 x 9 corridor with the goal at the centre:
  // within 100 generations the champion walks a shortest path (G = 1) from
  // every test start. The initial population does not.
  Experiment s(R"(
[[phase]]
level = "new"
generations = 100
points = "start"
)", {"sbb.psize=40", "sbb.pgap=10", "sbb.hsize=40", "sbb.hgap=20", "run.threads=2"});
  Learner learner(*s.task, s.rc);
  learner.run_generation();
  ChampionReport initial = learner.select_champion();
  EXPECT_LT(initial.test.mean_G, 0.9);
  RunObserver quiet;
  learner.run(quiet);
  ChampionReport r = learner.select_champion();
  EXPECT_EQ(r.test.solved, 60);
  EXPECT_DOUBLE_EQ(r.test.mean_G, 1.0);
}

// Issue 14: a run that loads levels numbered its new hosts and symbionts
// from 0 again, so ids repeated between the loaded level and the new one.
TEST(Run, IdsStayUniqueAfterLoadingLevels) {
  Experiment first(kOnePhase);
  Learner donor(*first.task, first.rc);
  while (!donor.finished()) donor.run_generation();
  const Level loaded = donor.state().current;
  ASSERT_FALSE(loaded.hosts.empty());

  Experiment second("[[phase]]\nlevel = \"load\"\nfrom = \"donor.h5\"\n" + std::string(kOnePhase));
  Learner learner(*second.task, second.rc);
  learner.set_level_loader([&](const std::string&, int) { return std::vector<Level>{loaded}; });
  while (!learner.finished()) learner.run_generation();
  std::set<int64_t> host_ids, symbiont_ids;
  for (const Host& h : loaded.hosts) host_ids.insert(h.id);
  for (const Symbiont& sym : loaded.symbionts) symbiont_ids.insert(sym.id);
  const RunState& st = learner.state();
  ASSERT_EQ(st.frozen.size(), 1u);
  ASSERT_FALSE(st.current.hosts.empty());
  for (const Host& h : st.current.hosts) EXPECT_TRUE(host_ids.insert(h.id).second) << h.id;
  for (const Symbiont& sym : st.current.symbionts)
    EXPECT_TRUE(symbiont_ids.insert(sym.id).second) << sym.id;
}

}  // namespace
}  // namespace sbb
