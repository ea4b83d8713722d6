// sbb/run_config.h: a run's configuration, as [run], [sbb], [evaluation] and
// [[phase]] of its TOML file give it (docs/configuration.md): the schedule
// of phases (thesis 5.2.1, 5.3.1), the learner's parameters (Table 4.2), the
// validation and test sets (thesis 5.1) and what the run file records. The
// defaults are the members' initial values; read_run_config fills in and
// writes back the rest. The loop that runs it is run.h's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "base/config.h"
#include "sbb/environment.h"
#include "sbb/params.h"

namespace sbb {

struct PhaseConfig {
  enum class LevelAction {
    new_level,       // freeze the current level (if any) and start a new one
    continue_level,  // keep evolving the current level
    load,            // take frozen levels from another run's file
  };
  LevelAction level = LevelAction::new_level;
  int64_t generations = 0;
  Mode mode;                // resolved point routine and reward mode
  std::string points;       // their names, as configured
  std::string reward;
  std::string load_from;    // load: the run file
  int load_levels = 0;      // load: how many levels (0 = all)
  friend bool operator==(const PhaseConfig&, const PhaseConfig&) = default;
};

// The defaults of [evaluation]; a domain may give its own set size
// (Task::evaluation_size: the truck's 1,000, thesis 5.3.1).
struct EvaluationConfig {
  int validation = 500;          // validation points (thesis 5.1, 5.2.2)
  int test = 500;                // test points
  uint64_t seed = 20130901;      // fixes both sets, the same for every trial
  friend bool operator==(const EvaluationConfig&, const EvaluationConfig&) = default;
};

// The range of a phase's `generations`, shared by `sbb run --generations`.
inline constexpr int64_t kMinGenerations = 1;
inline constexpr int64_t kMaxGenerations = INT64_MAX;
// The range of [run] threads (0 = all cores), shared by --threads.
inline constexpr int64_t kMaxThreads = 1024;

// [run]'s defaults are the values below; read_run_config takes them from
// here.
struct RunConfig {
  std::string name = "run";
  uint64_t seed = 1;
  int threads = 0;               // 0 = all cores
  std::string out = "runs/{name}-seed{seed}.h5";  // run file path ("" = none)
  LearnerParams params;
  std::vector<PhaseConfig> phases;
  EvaluationConfig evaluation;
  int64_t checkpoint_every = 10; // generations between checkpoints (0 = only on exit)
  int64_t log_training_every = 0;// record training episodes every N generations (0 = never)
  // What the run file records at the end (docs/hdf5-layout.md, "Final").
  int test_episodes = 20;        // the champion's step-level test episodes: the first N test points (-1 = all)
  bool record_host_tests = true; // every host of every level on every test point
  bool record_policy_tree = true;// the champion's policy tree
  bool record_training_points = true;  // each level's last training points and every host's outcomes on them
  bool record_level_champions = true;  // every level's hosts on the validation set, and that level's champion
  friend bool operator==(const RunConfig&, const RunConfig&) = default;
};

// Reads only [run] and [evaluation] of `cfg` into `rc` (what every learner
// shares, the baselines of baselines/ too); the evaluation sets default to
// `task`'s size. Throws ConfigError.
void read_run_and_evaluation(Config& cfg, const Task& task, RunConfig& rc);

// Reads [run], [sbb], [evaluation] and [[phase]] of `cfg`, checking phase
// point routines and reward modes against `task`. `generation_cap` >= 0
// caps every phase at that many generations (written back into `cfg`; it
// must be >= kMinGenerations, -1 for no cap).
// Throws ConfigError.
RunConfig read_run_config(Config& cfg, const Task& task, int64_t generation_cap = -1);

// `pattern` with "{name}" and "{seed}" replaced by the run's name and seed
// (for [run] out and a load phase's `from`).
std::string expand_run_pattern(std::string pattern, const std::string& name, uint64_t seed);

}  // namespace sbb
