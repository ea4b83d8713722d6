// sbb/estimate.h: what a run will cost before it starts, for `sbb run` on
// engine plants (Task::engine_plant()): the training episodes its phases
// play (exact, from the [sbb] sizes and the generations), the mean steps of
// an episode (the domain's figure from measured thesis-scale runs,
// Task::typical_episode_steps()) and the plant's cost per step, measured
// here and now on this machine. docs/performance.md ("Expected trial time")
// shows the figures against measured trials.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "sbb/environment.h"
#include "sbb/run.h"

namespace sbb {

// The training episodes of `rc`'s phases (load phases play none). Each
// phase starts a new ecology: its first generation plays every host on every
// point (hsize x psize); every later one the hgap new hosts on all points
// and the hsize - hgap others on the pgap new points (Learner::step plays
// exactly the pairs without an outcome).
int64_t training_episodes(const RunConfig& rc);

// The CPU seconds per step of `task`'s episodes on one thread: random
// atomic actions from the task's own starts (point routine 0, evaluation
// mode), resets and finishes included, played for about `cpu_seconds`.
// Reads only the clock; changes nothing a run depends on.
double measure_step_seconds(const Task& task, double cpu_seconds);

struct TrialEstimate {
  std::string plant;            // Task::engine_plant()
  double step_seconds = 0;      // measured, one thread
  int64_t episodes = 0;         // training_episodes()
  double episode_steps = 0;     // Task::typical_episode_steps()
  int threads = 1;
  // Plant time of the training on `threads` threads: episodes x
  // episode_steps x step_seconds / threads (the learner's own time and the
  // end-of-run work come on top).
  double seconds() const;
  // One line for the terminal, e.g. "expected plant time of the training:
  // 1h05m on 2 threads (dynamic (Bullet 3.24 ...) 5.1 us a step here x
  // 16.8 M episodes x ~100 steps, the thesis-scale mean); the learner's time
  // comes on top".
  std::string line() const;
};

// The estimate for `rc` on `task` with `threads` threads, or nullopt when the
// task's episodes run on a plain-function plant or the domain has no typical
// episode length. Measures the plant for about 0.2 s of CPU.
std::optional<TrialEstimate> estimate_trial(const Task& task, const RunConfig& rc, int threads);

}  // namespace sbb
