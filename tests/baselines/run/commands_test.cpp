// tests/baselines/run/commands_test.cpp: `sbb run`, `sbb evaluate` and
// `sbb replay` for the baselines: [learner] kind, the learners' tables and
// --set overrides, a run file read back with its champion records and
// curve, and evaluate / replay reproducing the stored results.
#include "baselines/run/commands.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "baselines/run/baseline_file.h"
#include "baselines/run/learner.h"

namespace baselines {
namespace {

std::filesystem::path temp_dir(const std::string& name) {
  auto d = std::filesystem::temp_directory_path() / ("sbb-baselines-test-" + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

void no_remove(const std::string&) { FAIL() << "nothing to overwrite"; }

const char* kSarsaCorridor = R"(
[run]
name = "corridor-sarsa"
seed = 5
threads = 2
[learner]
kind = "sarsa"
[domain]
name = "corridor"
width = 5
height = 5
max_steps = 30
[sarsa]
basis = "tiles"
tilings = 1
tiles = [5, 5, 1, 1]
lo = [-0.5, -0.5, -5.0, -5.0]
hi = [4.5, 4.5, 5.0, 5.0]
memory = 4096
alpha = 0.5
epsilon = 0.1
reward = "step_cost"
episodes = 20
[evaluation]
validation = 30
test = 40
seed = 9
)";

TEST(LearnerKind, DefaultsToSbbWithoutTouchingTheDocument) {
  sbb::Config cfg = sbb::Config::from_string("[run]\nname = \"x\"\n", "t");
  const std::string before = cfg.to_toml();
  EXPECT_EQ(learner_kind(cfg), "sbb");
  EXPECT_EQ(cfg.to_toml(), before);
  sbb::Config bad = sbb::Config::from_string("[learner]\nkind = \"neat\"\n", "t");
  EXPECT_THROW(learner_kind(bad), sbb::ConfigError);
  sbb::Config extra = sbb::Config::from_string("[learner]\nkind = \"sarsa\"\nfoo = 1\n", "t");
  EXPECT_THROW(learner_kind(extra), sbb::ConfigError);
}

TEST(BaselineRun, SarsaRunFileEvaluateAndReplay) {
  const auto dir = temp_dir("sarsa");
  const std::string out = (dir / "run.h5").string();
  sbb::Config cfg = sbb::Config::from_string(kSarsaCorridor, "corridor-sarsa");
  cfg.set("sarsa.episodes=1000");  // the size is a --set like any key
  cfg.set("run.out=\"" + out + "\"");
  ASSERT_EQ(learner_kind(cfg), "sarsa");
  std::ostringstream o, e;
  ASSERT_EQ(run_command(std::move(cfg), "sarsa", {-1, true, false, false, "t", "test"}, no_remove, o, e), 0)
      << e.str();
  ASSERT_TRUE(is_baseline_file(out));
  BaselineFile f = read_baseline_file(out);
  EXPECT_EQ(f.learner, "sarsa");
  EXPECT_EQ(f.domain, "corridor");
  EXPECT_EQ(f.seed, 5u);
  ASSERT_EQ(f.curve.names.at(1), "return");
  EXPECT_EQ(f.curve.columns.at(1).size(), 1000u);  // one row per training episode
  EXPECT_EQ(f.validation.outcomes.size(), 30u);
  EXPECT_EQ(f.test.outcomes.size(), 40u);
  EXPECT_EQ(f.test.solved, 40);  // the corridor is learnt (sarsa_test.cpp)
  EXPECT_EQ(f.weights.size(), 4u * 4096u);
  EXPECT_NE(f.config_toml.find("episodes = 1000"), std::string::npos);
  // evaluate and replay reproduce the stored results, for 1 and 2 threads.
  for (int threads : {1, 2}) {
    std::ostringstream eo, ee;
    EXPECT_EQ(evaluate_command(out, "test", threads, eo, ee), 0) << ee.str();
    EXPECT_NE(ee.str().find("reproduced"), std::string::npos);
  }
  std::ostringstream ro, re;
  EXPECT_EQ(replay_command(out, 7, "", ro, re), 0) << re.str();
  EXPECT_THROW(replay_command(out, 40, "", ro, re), std::out_of_range);
  // A run file is never overwritten without --overwrite.
  sbb::Config again = sbb::Config::from_string(kSarsaCorridor, "again");
  again.set("run.out=\"" + out + "\"");
  EXPECT_THROW(run_command(std::move(again), "sarsa", {-1, true, false, false, "t", "test"},
                           no_remove, o, e),
               std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(BaselineRun, UnknownKeysAndMissingRangesAreRefused) {
  sbb::Config cfg = sbb::Config::from_string(std::string(kSarsaCorridor) + "\n[sbb]\nomega = 3\n", "t");
  std::ostringstream o, e;
  EXPECT_THROW(run_command(std::move(cfg), "sarsa", {-1, true, true, false, "t", "test"}, no_remove, o, e),
               sbb::ConfigError);
  std::string text = kSarsaCorridor;
  text.erase(text.find("lo = "), text.find("hi = ") - text.find("lo = "));
  sbb::Config nolo = sbb::Config::from_string(text, "t");
  EXPECT_THROW(run_command(std::move(nolo), "sarsa", {-1, true, true, false, "t", "test"}, no_remove, o, e),
               sbb::ConfigError);
  // Sarsa has no generations to cap.
  sbb::Config capped = sbb::Config::from_string(kSarsaCorridor, "t");
  EXPECT_THROW(run_command(std::move(capped), "sarsa", {5, true, true, false, "t", "test"}, no_remove, o, e),
               sbb::ConfigError);
}

TEST(BaselineRun, TreeGpRunFileWithTheChampionProgram) {
  const auto dir = temp_dir("treegp");
  const std::string out = (dir / "run.h5").string();
  sbb::Config cfg = sbb::Config::from_string(
      "[run]\nseed = 2\nthreads = 2\n[learner]\nkind = \"treegp\"\n[domain]\nname = \"truck\"\n"
      "world = \"" + std::string(SBB_SOURCE_DIR) + "/data/worlds/thesis.truck\"\n"
      "[treegp]\nadfs = 2\ncases = 6\npgap = 2\n[evaluation]\nvalidation = 1\ntest = 12\n",
      "treegp");
  cfg.set("treegp.population=30");
  cfg.set("treegp.generations=9");
  cfg.set("run.out=\"" + out + "\"");
  std::ostringstream o, e;
  // --generations caps tree GP's generations.
  ASSERT_EQ(run_command(std::move(cfg), "treegp", {3, true, false, false, "t", "test"}, no_remove, o, e), 0)
      << e.str();
  BaselineFile f = read_baseline_file(out);
  EXPECT_EQ(f.learner, "treegp");
  EXPECT_EQ(f.curve.columns.at(0).size(), 3u);  // generations 0, 1, 2
  EXPECT_EQ(f.curve.names.at(2), "median_adjusted");
  EXPECT_TRUE(f.validation.outcomes.empty());  // A.0.2: no validation set
  EXPECT_EQ(f.test.outcomes.size(), 12u);
  EXPECT_NE(f.policy_text.find("ADF1(ARG0, ARG1): "), std::string::npos);
  std::ostringstream eo, ee;
  EXPECT_EQ(evaluate_command(out, "test", 1, eo, ee), 0) << ee.str();
  std::ostringstream ro, re;
  EXPECT_EQ(replay_command(out, 11, "", ro, re), 0) << re.str();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace baselines
