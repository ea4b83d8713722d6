// tests/sbb/estimate_test.cpp: the trial-time estimate of `sbb run`
// (sbb/estimate.h): the training episodes counted from the configuration
// against hand-computed counts and against the episodes a real run plays,
// and the estimate's arithmetic on a stand-in engine task.
#include "sbb/estimate.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "physics/corridor/corridor_domain.h"
#include "base/config.h"
#include "sbb/run.h"

namespace sbb {
namespace {

const char* kConfig = R"(
[run]
name = "estimate"
seed = 3
threads = 1
out = ""
[sbb]
psize = 10
pgap = 2
hsize = 6
hgap = 3
omega = 4
[evaluation]
validation = 10
test = 10
[[phase]]
level = "new"
generations = 1
points = "start"
[[phase]]
level = "new"
generations = 4
points = "start"
)";

TEST(Estimate, TrainingEpisodesByHand) {
  auto task = corridor::make_corridor_task({});
  Config cfg = Config::from_string(kConfig, "estimate.toml");
  RunConfig rc = read_run_config(cfg, *task);
  // Phase 1: 6 hosts x 10 points. Phase 2: the same first generation, then
  // 3 generations of 3 new hosts x 10 points + 3 old hosts x 2 new points.
  EXPECT_EQ(training_episodes(rc), 60 + 60 + 3 * (30 + 6));
  // Table 4.2 sizes, 1000 + 1000 generations: 2 x (14,400 + 999 x 8,400).
  rc.params.psize = rc.params.hsize = 120;
  rc.params.pgap = 20;
  rc.params.hgap = 60;
  rc.phases[0].generations = rc.phases[1].generations = 1000;
  EXPECT_EQ(training_episodes(rc), 16812000);
  rc.phases[1].level = PhaseConfig::LevelAction::load;  // plays no training episodes
  EXPECT_EQ(training_episodes(rc), 8406000);
}

TEST(Estimate, TrainingEpisodesAreTheOnesARunPlays) {
  auto task = corridor::make_corridor_task({});
  Config cfg = Config::from_string(kConfig, "estimate.toml");
  RunConfig rc = read_run_config(cfg, *task);
  Learner learner(*task, rc);
  int64_t played = 0;
  while (!learner.finished()) played += learner.run_generation().episodes;
  EXPECT_EQ(played, training_episodes(rc));
}

// The corridor with an "engine" plant and a typical episode length.
class EngineCorridor final : public Task {
 public:
  EngineCorridor() : inner_(corridor::make_corridor_task({})) {}
  std::string_view domain() const override { return inner_->domain(); }
  int state_dim() const override { return inner_->state_dim(); }
  std::vector<std::string> state_names() const override { return inner_->state_names(); }
  std::vector<std::string> raw_state_names() const override { return inner_->raw_state_names(); }
  int num_actions() const override { return inner_->num_actions(); }
  std::vector<std::string> action_names() const override { return inner_->action_names(); }
  std::vector<std::string> point_names() const override { return inner_->point_names(); }
  std::vector<std::string> point_routines() const override { return inner_->point_routines(); }
  std::vector<std::string> reward_modes() const override { return inner_->reward_modes(); }
  std::vector<std::string> end_reasons() const override { return inner_->end_reasons(); }
  Point sample_point(int routine, Rng& rng) const override { return inner_->sample_point(routine, rng); }
  std::vector<Point> evaluation_set(PointSet which, int count, uint64_t seed) const override {
    return inner_->evaluation_set(which, count, seed);
  }
  Mode evaluation_mode() const override { return inner_->evaluation_mode(); }
  ChampionRule champion_rule() const override { return inner_->champion_rule(); }
  std::unique_ptr<Episode> make_episode() const override { return inner_->make_episode(); }
  std::string world_text() const override { return inner_->world_text(); }
  std::string world_name() const override { return inner_->world_name(); }
  std::string engine_plant() const override { return "stand-in"; }
  double typical_episode_steps() const override { return 50.0; }

 private:
  std::unique_ptr<Task> inner_;
};

TEST(Estimate, OnlyForEnginePlantsWithATypicalLength) {
  auto plain = corridor::make_corridor_task({});
  Config cfg = Config::from_string(kConfig, "estimate.toml");
  RunConfig rc = read_run_config(cfg, *plain);
  EXPECT_FALSE(estimate_trial(*plain, rc, 2).has_value());

  EngineCorridor engine;
  std::optional<TrialEstimate> e = estimate_trial(engine, rc, 2);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->plant, "stand-in");
  EXPECT_EQ(e->episodes, training_episodes(rc));
  EXPECT_EQ(e->threads, 2);
  EXPECT_GT(e->step_seconds, 0.0);
  EXPECT_LT(e->step_seconds, 1e-3);  // a corridor step is well under a millisecond
  EXPECT_DOUBLE_EQ(e->seconds(), static_cast<double>(e->episodes) * 50.0 * e->step_seconds / 2);
  EXPECT_NE(e->line().find("on 2 thread(s)"), std::string::npos) << e->line();
  EXPECT_NE(e->line().find("stand-in"), std::string::npos) << e->line();
}

}  // namespace
}  // namespace sbb
