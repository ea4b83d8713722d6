// sbb/run.h: a run is a schedule of phases (thesis 5.2.1, 5.3.1). Each phase
// starts a new level of the hierarchy or continues the current one, runs
// some generations, and names the domain's point routine and reward mode.
// Monolithic, Incremental, Modular and Layered evolution are configurations
// of this one loop (experiments/*/). After the last phase the champion is
// chosen on the validation set and tested on the test set (thesis 5.1).
// The run's configuration, and its reading, are run_config.h's.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/config.h"
#include "sbb/environment.h"
#include "sbb/evaluate.h"
#include "sbb/params.h"
#include "sbb/policy.h"
#include "sbb/population.h"
#include "sbb/run_config.h"

namespace sbb {

// Loads frozen levels from another run's file (for `level = "load"`
// phases): (path, number of levels, 0 = all) -> levels. Provided by the
// run-file module; the learner does not know the file format.
using LevelLoader = std::function<std::vector<Level>(const std::string& path, int levels)>;

// The effective thread count (threads <= 0: all cores).
int resolve_threads(int threads);

// Per-generation figures (enough for the thesis's learning curves).
struct GenerationStats {
  int32_t phase = 0;
  int32_t level = 0;
  int64_t phase_generation = 0;  // 0-based within the phase
  int64_t generation = 0;        // 0-based within the run
  double shared_max = 0, shared_mean = 0, shared_min = 0;  // Eq. 3.1
  double raw_max = 0, raw_mean = 0, raw_min = 0;           // mean G over points
  double raw_median_max = 0;     // best host's median G over points (rare easy points don't dominate it)
  double solved_max = 0;         // best host's fraction of points solved
  double mean_host_size = 0;
  int64_t symbionts = 0;         // alive after cleanup
  double mean_effective_length = 0;  // over alive symbionts, post intron removal
  int64_t episodes = 0;          // episodes run this generation
  int64_t steps = 0;             // atomic steps this generation
  double seconds = 0;            // wall time of this generation
  // Every host evaluated this generation (before removal), ascending id,
  // with its shared fitness.
  std::vector<int64_t> host_ids;
  std::vector<double> host_shared;
};

// A recorded training episode (for episode logs).
struct TrainingRecord {
  int64_t generation = 0;
  int64_t host_id = -1;
  HostContext context_before;  // the host's context as the episode began
  Point point;
  Outcome outcome;
  EpisodeTrace trace;
};

// What a champion did on one evaluation set.
struct SetResult {
  std::vector<Outcome> outcomes;  // per point, in set order
  int solved = 0;
  double mean_G = 0.0;
};

// Every host of one level on the validation set, and the host the task's
// champion rule picks among them (Learner::validate_level).
struct LevelValidation {
  std::vector<SetResult> hosts;  // by host index
  int champion = -1;             // host index
};

struct ChampionReport {
  int level = -1;                 // level of the champion's host
  int host = -1;                  // its index in that level
  int64_t host_id = -1;
  std::vector<int> validation_solved;   // per host of the level
  std::vector<double> validation_mean_G;
  SetResult validation;           // the champion's
  SetResult test;
};

// Called as the run goes; every method optional.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual void on_phase_start(const RunState&, const PhaseConfig&) {}
  virtual void on_generation(const RunState&, const GenerationStats&) {}
  virtual void on_training_records(const RunState&, const std::vector<TrainingRecord>&) {}
};

// The learner: a task, a configuration and the run state, advanced one
// generation at a time.
class Learner {
 public:
  // A fresh run seeded by config.seed.
  Learner(const Task& task, RunConfig config);
  // A run resumed from a checkpointed state.
  Learner(const Task& task, RunConfig config, RunState state);

  const RunState& state() const { return state_; }
  const RunConfig& config() const { return config_; }
  const Task& task() const { return task_; }
  int threads() const { return pool_.threads(); }

  // True when every phase has run all its generations.
  bool finished() const;

  // Runs one generation (starting the next phase first if needed).
  // Training episodes are recorded into `records` when it is given.
  GenerationStats run_generation(std::vector<TrainingRecord>* records = nullptr);

  // Runs generations until finished() or `*stop` becomes true (checked
  // between generations). Returns true if finished.
  bool run(RunObserver& observer, const std::atomic<bool>* stop = nullptr);

  // The level whose hosts are the candidates for champion: the current
  // level, or the top frozen level when the current one is empty.
  int top_level() const;

  // Evaluates every host of level `level` on the validation set and picks
  // that level's champion by the task's rule (the one rule; ties: lower
  // host index).
  LevelValidation validate_level(int level);

  // The champion: validate_level(top_level()), its pick evaluated on the
  // test set.
  ChampionReport select_champion();

  // The policy graph over all levels of the state (rebuilt on each call).
  PolicyGraph graph() const;

  EpisodePool& pool() { return pool_; }

  // Runs training episodes through `backend` (nullptr: this process's
  // threads). The backend must outlive the learner's use of it.
  void set_evaluation_backend(EvaluationBackend* backend) { backend_ = backend; }

  // Sets the loader used by `level = "load"` phases.
  void set_level_loader(LevelLoader loader) { loader_ = std::move(loader); }

 private:
  void start_phase();
  void fill_points();
  std::vector<std::vector<double>> sample_states();

  const Task& task_;
  RunConfig config_;
  RunState state_;
  EpisodePool pool_;
  LevelLoader loader_;
  EvaluationBackend* backend_ = nullptr;  // nullptr: pool_'s threads
};

}  // namespace sbb
