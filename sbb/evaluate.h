// sbb/evaluate.h: running episodes, alone or many in parallel. Parallel
// evaluation writes each result into its own slot, so results do not depend
// on the number of threads or on the order in which threads finish.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <memory>
#include <vector>

#include "sbb/environment.h"
#include "sbb/policy.h"
#include "sbb/population.h"

namespace sbb {

// One step of a recorded episode.
struct TraceStep {
  std::vector<double> observation;  // before the action
  std::vector<double> raw_state;    // before the action
  Decision decision;
  Step step;
};

// A recorded episode: its steps and the final observation and raw state.
struct EpisodeTrace {
  std::vector<TraceStep> steps;
  std::vector<double> final_observation;
  std::vector<double> final_raw_state;
};

// Runs one episode of host `host` of level `level` from `point`. `ctx` is
// the host's context (training) or nullptr (validation, test). When `trace`
// is given, every step is recorded into it (this allocates; the untraced
// path does not).
Outcome run_episode(const PolicyGraph& graph, int level, int host, Episode& episode,
                    const Point& point, Mode mode, HostContext* ctx, EpisodeTrace* trace);

// Plays host `host`'s episodes from `points` (results[k] for points[k]),
// as many at a time as there are `episodes` (simulators, at most
// kInFlight), a simulator taking the next point as soon as its episode
// ends; the decisions of the episodes in flight are made together by
// PolicyGraph::decide_lanes, and their steps by task.step_all (the task
// that made the episodes). Each result is bit for bit what run_episode
// gives. With `ctx` (training), reset must not read it
// (Task::reset_reads_context() false): each episode finishes on a zero
// context and the contributions are added to *ctx in point order after
// the last, as the episodes one after the other would. Returns the steps.
int64_t run_episodes_in_lanes(const PolicyGraph& graph, int level, int host, const Task& task,
                              std::span<Episode* const> episodes,
                              std::span<const Point* const> points, Mode mode, HostContext* ctx,
                              Outcome* results);

// One thread's simulators: kInFlight of them, for a host's episodes in
// lanes, and whether the task allows lanes for training jobs.
struct EpisodeLanes {
  const Task* task = nullptr;  // the task that made them
  std::array<Episode*, kInFlight> episodes{};
  bool reset_reads_context = true;
};

// kInFlight simulators per thread, made from a task, reused across generations.
class EpisodePool {
 public:
  EpisodePool(const Task& task, int threads);
  int threads() const { return threads_; }
  Episode& at(int thread) { return *episodes_[static_cast<size_t>(thread * kInFlight)]; }
  EpisodeLanes lanes(int thread);

 private:
  int threads_ = 0;
  const Task* task_ = nullptr;
  bool reset_reads_context_ = true;
  std::vector<std::unique_ptr<Episode>> episodes_;  // thread by thread, kInFlight each
};

// A training job: host `host` plays `points` (ascending id) in that order,
// updating its context after each; results go to `results` (same order).
// A job is indivisible (its context carries from episode to episode), so
// jobs are handed out longest first by `expected_steps`, the learner's
// estimate of its cost (estimate_costs below); the estimate
// only orders the work and never changes a result.
struct TrainingJob {
  int host = -1;
  std::vector<const Point*> points;
  HostContext* context = nullptr;
  double expected_steps = 0;
  std::vector<Outcome> results;
  std::vector<EpisodeTrace> traces;  // filled when record is true
  std::vector<HostContext> contexts_before;  // likewise: the context before each episode
};

// Plays one job on one thread's simulators (its results, and its traces
// and contexts when `record`): in lanes where the graph has them, the task
// allows it and nothing is recorded, else one episode after the other on
// the first simulator. The results do not depend on which. Returns its
// steps.
int64_t run_training_job(const PolicyGraph& graph, int level, TrainingJob& job, Mode mode,
                         const EpisodeLanes& episodes, bool record);

// Sets each job's expected_steps: its number of points times its host's
// mean steps per episode so far, or, for a host without outcomes (a new
// one), the mean over every outcome of `level` (1 when there is none).
void estimate_costs(const Level& level, std::vector<TrainingJob>& jobs);

// The order in which to hand out `jobs`: by expected_steps, longest first
// (ties in job order).
std::vector<int> longest_first(const std::vector<TrainingJob>& jobs);

// Runs every job on the pool's threads (one job is one thread's work, in
// order), longest first. Episodes are counted into `episodes`, steps into
// `steps`.
void run_training_jobs(const PolicyGraph& graph, int level, std::vector<TrainingJob>& jobs,
                       Mode mode, EpisodePool& pool, bool record, int64_t& episodes,
                       int64_t& steps);

// Where a generation's training jobs run. Without one, the learner runs them
// on its own threads (run_training_jobs above); a backend may spread them
// over processes (experiments/mpi/ spreads them over MPI ranks). A backend
// must leave in `jobs` exactly what run_training_jobs would: each job's
// results, its traces and contexts when `record`, and its host's context
// updated. `state` is the run's state the jobs come from (their hosts are
// state.current's, their points state.points').
class EvaluationBackend {
 public:
  virtual ~EvaluationBackend() = default;
  virtual void run_training_jobs(const RunState& state, const PolicyGraph& graph, int level,
                                 std::vector<TrainingJob>& jobs, Mode mode, EpisodePool& pool,
                                 bool record, int64_t& episodes, int64_t& steps) = 0;
};

// Evaluates hosts `hosts` of level `level` on `points` with no context
// (validation or test): results[h][p]. Parallel over (host, point) pairs.
std::vector<std::vector<Outcome>> evaluate_set(const PolicyGraph& graph, int level,
                                               const std::vector<int>& hosts,
                                               const std::vector<Point>& points, Mode mode,
                                               EpisodePool& pool);

// Records the episodes of one host on `points` (no context), in parallel.
std::vector<EpisodeTrace> trace_set(const PolicyGraph& graph, int level, int host,
                                    const std::vector<Point>& points, Mode mode,
                                    EpisodePool& pool, std::vector<Outcome>* outcomes);

}  // namespace sbb
