// sbb/run_config.cpp: reading a run's configuration ([run], [sbb],
// [evaluation], [[phase]]), with positions in its errors and every default
// written back into the effective configuration.
#include "sbb/run_config.h"

#include <filesystem>
#include <optional>
#include <stdexcept>

#include "sbb/policy.h"

namespace sbb {

namespace {

int index_of(const std::vector<std::string>& names, const std::string& name) {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

}  // namespace

std::string expand_run_pattern(std::string pattern, const std::string& name, uint64_t seed) {
  // One pass over the pattern: what is put in is never scanned again (a
  // name holding "{name}" once made this loop forever, found by fuzzing).
  const std::string seed_text = std::to_string(seed);
  std::string out;
  for (size_t i = 0; i < pattern.size();) {
    if (pattern.compare(i, 6, "{name}") == 0) {
      out += name;
      i += 6;
    } else if (pattern.compare(i, 6, "{seed}") == 0) {
      out += seed_text;
      i += 6;
    } else {
      out += pattern[i++];
    }
  }
  return out;
}

void read_run_and_evaluation(Config& cfg, const Task& task, RunConfig& rc) {
  ConfigTable root = cfg.root();
  ConfigTable run = root.table("run");
  rc.name = run.string("name", rc.name);
  rc.seed = static_cast<uint64_t>(run.integer("seed", static_cast<int64_t>(rc.seed), 0, INT64_MAX));
  rc.threads = static_cast<int>(run.integer("threads", rc.threads, 0, kMaxThreads));
  rc.out = run.string("out", rc.out);
  rc.checkpoint_every = run.integer("checkpoint_every", rc.checkpoint_every, 0, INT64_MAX);
  rc.log_training_every = run.integer("log_training_every", rc.log_training_every, 0, INT64_MAX);
  rc.test_episodes = static_cast<int>(run.integer("test_episodes", rc.test_episodes, -1, 10000000));
  rc.record_host_tests = run.boolean("record_host_tests", rc.record_host_tests);
  rc.record_policy_tree = run.boolean("record_policy_tree", rc.record_policy_tree);
  rc.record_training_points = run.boolean("record_training_points", rc.record_training_points);
  rc.record_level_champions = run.boolean("record_level_champions", rc.record_level_champions);
  run.finish();

  ConfigTable ev = root.table("evaluation");
  EvaluationConfig& e = rc.evaluation;
  if (std::optional<int> n = task.evaluation_size()) e.validation = e.test = *n;
  e.validation = static_cast<int>(ev.integer("validation", e.validation, 1, 10000000));
  e.test = static_cast<int>(ev.integer("test", e.test, 1, 10000000));
  e.seed = static_cast<uint64_t>(ev.integer("seed", static_cast<int64_t>(e.seed), 0, INT64_MAX));
  ev.finish();
}

RunConfig read_run_config(Config& cfg, const Task& task, int64_t generation_cap) {
  if (generation_cap >= 0 && generation_cap < kMinGenerations)
    throw std::invalid_argument("read_run_config: a generation cap below " +
                                std::to_string(kMinGenerations));
  RunConfig rc;  // its members hold the defaults
  read_run_and_evaluation(cfg, task, rc);
  ConfigTable root = cfg.root();

  ConfigTable sbb = root.table("sbb");
  rc.params = read_learner_params(sbb);
  sbb.finish();

  const std::vector<std::string> routines = task.point_routines();
  const std::vector<std::string> rewards = task.reward_modes();
  std::vector<ConfigTable> phases = root.tables("phase");
  if (phases.empty())
    root.fail("phase", "expected at least one [[phase]] table (level, generations, points, reward)");
  for (size_t i = 0; i < phases.size(); ++i) {
    ConfigTable& t = phases[i];
    PhaseConfig ph;
    std::string level = t.choice("level", "new", {"new", "continue", "load"});
    if (level == "load") {
      ph.level = PhaseConfig::LevelAction::load;
      // A phase the command line turned into a load phase drops the keys of
      // the evolving phase it was; in the file they are errors.
      for (const char* key : {"generations", "points", "reward"}) {
        if (!t.has(key)) continue;
        if (t.overridden("level")) t.erase(key);
        else t.fail(key, "a load phase (level = \"load\") runs no generations: remove the key");
      }
      ph.load_from = t.string("from", "");
      if (ph.load_from.empty()) t.fail("from", "a load phase needs the run file to load from");
      // Absolute in the effective configuration, which a resumed run is
      // rebuilt from without the original file's folder.
      ph.load_from = std::filesystem::absolute(
                         cfg.resolve_path(expand_run_pattern(ph.load_from, rc.name, rc.seed)))
                         .lexically_normal()
                         .string();
      t.set_string("from", ph.load_from);
      ph.load_levels = static_cast<int>(t.integer("levels", 0, 0, kMaxLevels));
      if (i != 0) t.fail("level", "only the first phase may load levels");
    } else {
      ph.level = level == "new" ? PhaseConfig::LevelAction::new_level
                                : PhaseConfig::LevelAction::continue_level;
      for (const char* key : {"from", "levels"})
        if (t.has(key))
          t.fail(key, "only a load phase (level = \"load\") takes levels from a run file; "
                      "this phase has level = \"" + level + "\"");
      ph.generations = t.integer("generations", 100, kMinGenerations, kMaxGenerations);
      if (generation_cap >= 0 && ph.generations > generation_cap) {
        ph.generations = generation_cap;
        t.set_integer("generations", ph.generations);
      }
      ph.points = t.choice("points", routines.at(0), routines);
      ph.reward = t.choice("reward", rewards.at(0), rewards);
      ph.mode = {index_of(routines, ph.points), index_of(rewards, ph.reward)};
    }
    t.finish();
    rc.phases.push_back(ph);
  }
  return rc;
}

}  // namespace sbb
