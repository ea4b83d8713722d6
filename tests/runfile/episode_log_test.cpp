// tests/runfile/episode_log_test.cpp: the concatenated episode
// log on hand-made traces: what each dataset holds (decision paths by level,
// padding, episode offsets), reading back, cutting back, and refusals.
#include "runfile/episode_log.h"

#include <gtest/gtest.h>

#include <cmath>

#include "runfile/h5.h"
#include "tests/support/run_support.h"

namespace runfile {
namespace {

using testing::TempDir;

sbb::TraceStep step(std::vector<double> obs, std::vector<double> raw, sbb::Decision d, double r,
                    bool term, bool trunc) {
  return {std::move(obs), std::move(raw), d, {r, term, trunc}};
}

// A level-1 decision: top host index 2 picks symbiont 100 (bid 0.5), whose
// meta action is host index 1 of level 0, which picks symbiont 7 (bid -2),
// atomic action 3.
sbb::Decision two_levels() {
  sbb::Decision d;
  d.action = 3;
  d.levels = 2;
  d.choices[0] = {2, 100, 0.5};
  d.choices[1] = {1, 7, -2.0};
  return d;
}

struct Fixture {
  TempDir dir;
  h5::Handle file;
  sbb::Level level0;
  std::vector<const sbb::Level*> levels;
  Fixture() {
    file = h5::create_file(dir.file("log.h5"));
    create_episode_log(file.id(), 2, 3, 3);
    for (int64_t id : {10, 11, 12}) {
      sbb::Host h;
      h.id = id;
      level0.hosts.push_back(h);
    }
    levels = {&level0};
  }
  void add_two(EpisodeBatch& batch) {
    EpisodeInfo a;
    a.set = EpisodeSet::training;
    a.generation = 6;
    a.level = 1;
    a.host = 2;
    a.host_id = 40;
    a.point.id = 17;
    a.point.v[0] = 1.5;
    a.seed = 11;
    a.mode = {1, 0};
    a.context_known = true;
    a.context = {3, 2.25};
    a.outcome = {0.5, true, 2, 0.99, 0};
    sbb::EpisodeTrace t;
    t.steps.push_back(step({1, 2}, {1, 2, 3}, two_levels(), -0.01, false, false));
    t.steps.push_back(step({3, 4}, {4, 5, 6}, two_levels(), 1.0, true, false));
    t.final_observation = {5, 6};
    t.final_raw_state = {7, 8, 9};
    batch.add(a, t, levels);

    EpisodeInfo b;
    b.set = EpisodeSet::test;
    b.level = 0;
    b.host = 0;
    b.host_id = 5;
    b.outcome = {0.0, false, 1, -0.01, 1};
    sbb::Decision d;
    d.action = 1;
    d.levels = 1;
    d.choices[0] = {0, 3, 9.0};
    sbb::EpisodeTrace u;
    u.steps.push_back(step({-1, -2}, {0, 0, 0}, d, -0.01, false, true));
    u.final_observation = {-3, -4};
    u.final_raw_state = {1, 1, 1};
    batch.add(b, u, levels);
  }
};

TEST(EpisodeLog, StoresStepsAndEpisodesAsWritten) {
  Fixture fx;
  EpisodeBatch batch(2, 3, 3);
  fx.add_two(batch);
  EXPECT_EQ(batch.episodes(), 2);
  EXPECT_EQ(batch.steps(), 3);
  batch.append_to(fx.file.id());
  ASSERT_EQ(episode_count(fx.file.id()), 2);
  ASSERT_EQ(step_count(fx.file.id()), 3);

  LoggedEpisode a = read_episode(fx.file.id(), 0);
  EXPECT_EQ(a.info.start, 0);
  EXPECT_EQ(a.info.length, 2);
  EXPECT_EQ(a.info.set, EpisodeSet::training);
  EXPECT_EQ(a.info.generation, 6);
  EXPECT_EQ(a.info.host_id, 40);
  EXPECT_EQ(a.info.point.id, 17);
  EXPECT_EQ(a.info.point.v[0], 1.5);
  EXPECT_EQ(a.info.seed, 11u);
  EXPECT_EQ(a.info.mode.points, 1);
  EXPECT_TRUE(a.info.context_known);
  EXPECT_EQ(a.info.context.episodes, 3);
  EXPECT_EQ(a.info.context.sum_return, 2.25);
  EXPECT_TRUE(a.info.outcome == (sbb::Outcome{0.5, true, 2, 0.99, 0}));
  // Observations and raw states: one row per step, then the final one.
  EXPECT_EQ(a.observations, (std::vector<double>{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(a.raw_states, (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  EXPECT_EQ(a.actions, (std::vector<int32_t>{3, 3}));
  EXPECT_EQ(a.rewards, (std::vector<double>{-0.01, 1.0}));
  EXPECT_EQ(a.terminated, (std::vector<uint8_t>{0, 1}));
  EXPECT_EQ(a.truncated, (std::vector<uint8_t>{0, 0}));
  // The path by level, 3 columns: column 0 = level 0 (host index 1, id 11
  // from the level, symbiont 7, bid -2), column 1 = level 1 (host 2, id 40),
  // column 2 padding.
  const size_t L = 3;
  EXPECT_EQ(a.path_levels, 3);
  ASSERT_EQ(a.path_host.size(), 2 * L);
  EXPECT_EQ(a.path_host[0], 1);
  EXPECT_EQ(a.path_host[1], 2);
  EXPECT_EQ(a.path_host[2], -1);
  EXPECT_EQ(a.path_host_id[0], 11);
  EXPECT_EQ(a.path_host_id[1], 40);
  EXPECT_EQ(a.path_host_id[L - 1], -1);
  EXPECT_EQ(a.path_symbiont[0], 7);
  EXPECT_EQ(a.path_symbiont[1], 100);
  EXPECT_EQ(a.path_bid[0], -2.0);
  EXPECT_EQ(a.path_bid[1], 0.5);
  EXPECT_TRUE(std::isnan(a.path_bid[2]));

  LoggedEpisode b = read_episode(fx.file.id(), 1);
  EXPECT_EQ(b.info.start, 2);
  EXPECT_EQ(b.info.set, EpisodeSet::test);
  EXPECT_FALSE(b.info.context_known);
  EXPECT_EQ(b.truncated, (std::vector<uint8_t>{1}));
  EXPECT_EQ(b.path_host_id[0], 5);  // the top host's id at level 0
  EXPECT_EQ(b.path_host[1], -1);
  EXPECT_EQ(episode_sets(fx.file.id()),
            (std::vector<EpisodeSet>{EpisodeSet::training, EpisodeSet::test}));

  // A second batch continues the step offsets.
  EpisodeBatch more(2, 3, 3);
  fx.add_two(more);
  more.append_to(fx.file.id());
  EXPECT_EQ(read_episode(fx.file.id(), 2).info.start, 3);
  EXPECT_EQ(read_episode(fx.file.id(), 3).info.start, 5);
}

TEST(EpisodeLog, CutsBackToAnEpisodeCount) {
  Fixture fx;
  EpisodeBatch batch(2, 3, 3);
  fx.add_two(batch);
  fx.add_two(batch);
  batch.append_to(fx.file.id());
  truncate_episode_log(fx.file.id(), 3);
  EXPECT_EQ(episode_count(fx.file.id()), 3);
  EXPECT_EQ(step_count(fx.file.id()), 5);  // 2 + 1 + 2 steps
  truncate_episode_log(fx.file.id(), 0);
  EXPECT_EQ(episode_count(fx.file.id()), 0);
  EXPECT_EQ(step_count(fx.file.id()), 0);
}

TEST(EpisodeLog, AnEpisodeOutOfRangeIsAnError) {
  Fixture fx;
  EpisodeBatch batch(2, 3, 3);
  fx.add_two(batch);
  batch.append_to(fx.file.id());
  try {
    read_episode(fx.file.id(), 2);
    FAIL() << "expected std::out_of_range";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("episodes 0..1"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_episode(fx.file.id(), -1), std::out_of_range);
}

TEST(EpisodeLog, RefusesTracesThatDoNotFit) {
  Fixture fx;
  EpisodeBatch narrow(2, 3, 1);  // paths one level wide: no room for two
  sbb::EpisodeTrace two;
  two.steps.push_back(step({1, 2}, {1, 2, 3}, two_levels(), 0, true, false));
  two.final_observation = {0, 0};
  two.final_raw_state = {0, 0, 0};
  EpisodeInfo top1;
  top1.level = 1;
  EXPECT_THROW(narrow.add(top1, two, fx.levels), std::logic_error);
  EpisodeBatch batch(2, 3, 3);
  EpisodeInfo info;
  info.level = 0;  // but the decisions span two levels
  sbb::EpisodeTrace t;
  t.steps.push_back(step({1, 2}, {1, 2, 3}, two_levels(), 0, true, false));
  t.final_observation = {0, 0};
  t.final_raw_state = {0, 0, 0};
  EXPECT_THROW(batch.add(info, t, fx.levels), std::logic_error);
  info.level = 1;
  t.steps[0].observation = {1, 2, 3};  // three values where the log has two
  EXPECT_THROW(batch.add(info, t, fx.levels), std::logic_error);
  EXPECT_EQ(batch.episodes(), 0);
}

}  // namespace
}  // namespace runfile
