// tests/sbb/run_test.cpp: the generation loop and the phase schedule on the
// corridor test domain: population sizes, breeder selection, hierarchy,
// determinism across thread counts, learning, and configuration errors.
#include "sbb/run.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "physics/corridor/corridor_domain.h"

namespace sbb {
namespace {

const char* kBase = R"(
[run]
seed = 7
threads = 1
[sbb]
psize = 20
pgap = 5
hsize = 20
hgap = 10
omega = 6
[evaluation]
validation = 60
test = 60
)";

struct Experiment {
  std::unique_ptr<Task> task = corridor::make_corridor_task({});
  Config cfg;
  RunConfig rc;
  Experiment(const std::string& phases, std::vector<std::string> sets = {})
      : cfg(Config::from_string(std::string(kBase) + phases, "test.toml")) {
    for (auto& s : sets) cfg.set(s);
    rc = read_run_config(cfg, *task);
  }
};

const char* kOnePhase = R"(
[[phase]]
level = "new"
generations = 4
points = "start"
)";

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

const char* kTwoLevels = R"(
[[phase]]
level = "new"
generations = 3
points = "start_goal"
[[phase]]
level = "new"
generations = 3
points = "start"
)";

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

// The ConfigError message of reading `phases` with `sets` applied.
std::string config_error(const std::string& phases, std::vector<std::string> sets = {}) {
  try {
    Experiment s(phases, std::move(sets));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Run, BadConfigurationsNameTheKey) {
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

// Issue 14: `from` on an evolving phase was "unknown key", and turning a
// phase into a load phase from the command line failed on its
// `generations`.
TEST(Run, LoadPhaseKeysExplainThemselves) {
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
TEST(Run, DefaultsComeFromRunConfigAndTheDomain) {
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

TEST(Run, GenerationCapIsWrittenBack) {
  auto task = corridor::make_corridor_task({});
  Config cfg = Config::from_string(std::string(kBase) + kTwoLevels, "t.toml");
  RunConfig rc = read_run_config(cfg, *task, 2);
  EXPECT_EQ(rc.phases[0].generations, 2);
  EXPECT_EQ(rc.phases[1].generations, 2);
  EXPECT_NE(cfg.to_toml().find("generations = 2"), std::string::npos);
}

}  // namespace
}  // namespace sbb
