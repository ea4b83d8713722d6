// tests/sbb/run_config_test.cpp: reading a run's configuration: the
// {name}/{seed} pattern, errors that name the key, load phases, defaults
// from RunConfig and the domain, the generation cap written back.
#include "sbb/run_config.h"

#include <gtest/gtest.h>

#include "tests/sbb/run_fixture.h"

#include <memory>

#include "physics/corridor/corridor_domain.h"

namespace sbb {
namespace {

using run_fixture::Experiment;
using run_fixture::kBase;
using run_fixture::kOnePhase;
using run_fixture::kTwoLevels;

TEST(RunPattern, ReplacesNameAndSeedEverywhere) {
  EXPECT_EQ(expand_run_pattern("runs/{name}-seed{seed}/{name}.h5", "quick", 7),
            "runs/quick-seed7/quick.h5");
  EXPECT_EQ(expand_run_pattern("plain.h5", "quick", 7), "plain.h5");
  EXPECT_EQ(expand_run_pattern("{name", "quick", 7), "{name");
}

// Found by config_fuzz (docs/reliability.md): a run name holding "{name}"
// made the expansion loop forever, growing the string. What is put in is
// not expanded again.
TEST(RunPattern, AValueHoldingAPlaceholderIsNotExpandedAgain) {
  EXPECT_EQ(expand_run_pattern("runs/{name}-seed{seed}.h5", "runs/{name}-seed{seedn}.h5", 1),
            "runs/runs/{name}-seed{seedn}.h5-seed1.h5");
  EXPECT_EQ(expand_run_pattern("{name}/{seed}", "{seed}", 3), "{seed}/3");
}

// The ConfigError message of reading `phases` with `sets` applied.
std::string config_error(const std::string& phases, std::vector<std::string> sets = {}) {
  try {
    Experiment s(phases, std::move(sets));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(ReadRunConfig, BadConfigurationsNameTheKey) {
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  std::string e;
  e = config_error(kOnePhase, {"sbb.pgap=20"});
  EXPECT_TRUE(has(e, "pgap") && has(e, "smaller than psize")) << e;
  e = config_error(kOnePhase, {"sbb.hgap=25"});
  EXPECT_TRUE(has(e, "hgap")) << e;
  e = config_error(kOnePhase, {"sbb.omega=1"});
  EXPECT_TRUE(has(e, "omega") && has(e, "[2, 10000]")) << e;
  e = config_error(kOnePhase, {"sbb.p_md=1.5"});
  EXPECT_TRUE(has(e, "p_md")) << e;
  e = config_error(kOnePhase, {"sbb.registers=17"});
  EXPECT_TRUE(has(e, "registers")) << e;
  e = config_error(kOnePhase, {"sbb.colour=3"});
  EXPECT_TRUE(has(e, "sbb.colour") && has(e, "unknown key")) << e;
  e = config_error("[[phase]]\nlevel = \"new\"\ngenerations = 4\npoints = \"anywhere\"\n");
  EXPECT_TRUE(has(e, "test.toml:") && has(e, "points") && has(e, "\"start_goal\"")) << e;
  e = config_error("[[phase]]\nlevel = \"sideways\"\n");
  EXPECT_TRUE(has(e, "phase[0].level")) << e;
  e = config_error("[[phase]]\nlevel = \"new\"\ngenerations = 0\n");
  EXPECT_TRUE(has(e, "generations")) << e;
  e = config_error("");
  EXPECT_TRUE(has(e, "at least one [[phase]]")) << e;
  e = config_error(std::string(kOnePhase) + "[[phase]]\nlevel = \"load\"\nfrom = \"x.h5\"\n");
  EXPECT_TRUE(has(e, "only the first phase")) << e;
  e = config_error(kOnePhase, {"evaluation.validation=0"});
  EXPECT_TRUE(has(e, "evaluation.validation")) << e;
}

// Issue 14: `from` on an evolving phase was "unknown key", and turning a
// phase into a load phase from the command line failed on its
// `generations`.
TEST(ReadRunConfig, LoadPhaseKeysExplainThemselves) {
  auto has = [](const std::string& msg, const std::string& part) {
    return msg.find(part) != std::string::npos;
  };
  std::string e = config_error(kOnePhase, {"phase.0.from=x.h5"});
  EXPECT_TRUE(has(e, "--set phase.0.from=x.h5") && has(e, "only a load phase")) << e;
  e = config_error("[[phase]]\nlevel = \"load\"\nfrom = \"x.h5\"\ngenerations = 3\n");
  EXPECT_TRUE(has(e, "test.toml:") && has(e, "phase[0].generations") &&
              has(e, "a load phase")) << e;
  // From the command line the evolving phase's keys are dropped.
  Experiment s(std::string(kOnePhase) + kOnePhase, {"phase.0.level=load", "phase.0.from=x.h5"});
  ASSERT_EQ(s.rc.phases.size(), 2u);
  EXPECT_EQ(s.rc.phases[0].level, PhaseConfig::LevelAction::load);
  std::string toml = s.cfg.to_toml();
  EXPECT_EQ(toml.find("generations"), toml.rfind("generations")) << toml;  // phase 1's only
}

// The [run] and [evaluation] defaults are RunConfig's members, and a domain
// may give its own evaluation size (the truck's 1,000).
TEST(ReadRunConfig, DefaultsComeFromRunConfigAndTheDomain) {
  auto task = corridor::make_corridor_task({});
  Config cfg = Config::from_string(kOnePhase, "t.toml");
  RunConfig rc = read_run_config(cfg, *task);
  const RunConfig def;
  EXPECT_EQ(rc.seed, def.seed);
  EXPECT_EQ(rc.out, def.out);
  EXPECT_EQ(rc.evaluation.validation, EvaluationConfig{}.validation);
  EXPECT_EQ(rc.evaluation.seed, EvaluationConfig{}.seed);
  EXPECT_NE(cfg.to_toml().find("seed = 20130901"), std::string::npos);

  // The corridor with a domain default of 77 points.
  struct Sized : Task {
    std::unique_ptr<Task> t = corridor::make_corridor_task({});
    std::string_view domain() const override { return t->domain(); }
    int state_dim() const override { return t->state_dim(); }
    std::vector<std::string> state_names() const override { return t->state_names(); }
    std::vector<std::string> raw_state_names() const override { return t->raw_state_names(); }
    int num_actions() const override { return t->num_actions(); }
    std::vector<std::string> action_names() const override { return t->action_names(); }
    std::vector<std::string> point_names() const override { return t->point_names(); }
    std::vector<std::string> point_routines() const override { return t->point_routines(); }
    std::vector<std::string> reward_modes() const override { return t->reward_modes(); }
    std::vector<std::string> end_reasons() const override { return t->end_reasons(); }
    Point sample_point(int r, Rng& rng) const override { return t->sample_point(r, rng); }
    std::vector<Point> evaluation_set(PointSet w, int n, uint64_t seed) const override {
      return t->evaluation_set(w, n, seed);
    }
    std::optional<int> evaluation_size() const override { return 77; }
    Mode evaluation_mode() const override { return t->evaluation_mode(); }
    ChampionRule champion_rule() const override { return t->champion_rule(); }
    std::unique_ptr<Episode> make_episode() const override { return t->make_episode(); }
    std::string world_text() const override { return ""; }
    std::string world_name() const override { return ""; }
  } sized;
  Config c2 = Config::from_string(std::string(kOnePhase) + "[evaluation]\ntest = 5\n", "t.toml");
  RunConfig r2 = read_run_config(c2, sized);
  EXPECT_EQ(r2.evaluation.validation, 77);
  EXPECT_EQ(r2.evaluation.test, 5);  // the file still wins
}

TEST(ReadRunConfig, GenerationCapIsWrittenBack) {
  auto task = corridor::make_corridor_task({});
  Config cfg = Config::from_string(std::string(kBase) + kTwoLevels, "t.toml");
  RunConfig rc = read_run_config(cfg, *task, 2);
  EXPECT_EQ(rc.phases[0].generations, 2);
  EXPECT_EQ(rc.phases[1].generations, 2);
  EXPECT_NE(cfg.to_toml().find("generations = 2"), std::string::npos);
}

}  // namespace
}  // namespace sbb
