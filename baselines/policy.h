// baselines/policy.h: what every baseline learner (baselines/sarsa,
// baselines/treegp) hands back, and how it is played on the adaptor
// (sbb/environment.h): a Policy is the learned, immutable champion; an Actor
// is one thread's instance of it (with its scratch space); play() runs one
// episode of an actor on an Episode, with a discrete or a continuous action.
// Also the training curve and the checkpoint, as the baseline run files
// store them (runfile/baseline_file.h).
// Nothing here knows a domain or the SBB learner.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "sbb/environment.h"

namespace baselines {

// An action: atomic action `index`, or, when `continuous`, the value given to
// Episode::step_continuous (the domain's unit, Task::continuous_action()).
struct Action {
  bool continuous = false;
  int index = 0;
  double value = 0.0;
};

// One thread's instance of a policy. Not thread-safe.
class Actor {
 public:
  virtual ~Actor() = default;
  // The action for `observation` (Task::state_dim() values).
  virtual Action act(std::span<const double> observation) = 0;
};

// A learned policy: immutable, shared by threads.
class Policy {
 public:
  virtual ~Policy() = default;
  virtual std::unique_ptr<Actor> actor() const = 0;
  // A readable description (for logs and run files): the tree, or the
  // basis and the size of the weights.
  virtual std::string describe() const = 0;
};

// One step of a played episode (for traces).
struct PlayedStep {
  std::vector<double> observation;  // before the action
  std::vector<double> raw_state;    // before the action
  Action action;
  sbb::Step step;
};

// Plays one episode of `actor` from `point` under `mode` (no host context:
// as SBB's validation and test episodes). Records every step into `trace`
// when given (this allocates; the untraced path does not).
sbb::Outcome play(Actor& actor, sbb::Episode& episode, const sbb::Point& point, sbb::Mode mode,
                  std::vector<PlayedStep>* trace = nullptr);

// What a policy did on one evaluation set (in set order), and the summary.
struct SetOutcomes {
  std::vector<sbb::Outcome> outcomes;
  int solved = 0;
  double mean_G = 0.0;
};

// Plays `policy` on every point of `points` with `threads` threads (<= 0: all
// cores), one episode and one actor per thread, results into their slots:
// the same for any thread count.
SetOutcomes evaluate(const Policy& policy, const sbb::Task& task,
                     const std::vector<sbb::Point>& points, sbb::Mode mode, int threads);

// A training curve: named columns of equal length (stored as float64).
struct Curve {
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
};

// A learner's state part way through training, as a checkpoint stores it
// (docs/baselines.md, Run files): named arrays the learner packs and
// unpacks itself, so the run file stores them without knowing what they mean.
struct LearnerCheckpoint {
  int64_t done = 0;  // Sarsa: training episodes completed; tree GP: generations
  std::map<std::string, std::vector<double>> reals;
  std::map<std::string, std::vector<uint64_t>> words;
  std::map<std::string, std::vector<std::string>> texts;
  bool operator==(const LearnerCheckpoint&) const = default;
};

}  // namespace baselines
