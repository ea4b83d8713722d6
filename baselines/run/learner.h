// baselines/run/learner.h: the one interface through which `sbb run`,
// `sbb evaluate` and `sbb replay` drive a baseline learner: [learner] kind =
// "sarsa" | "treegp" picks it ("sbb", the default, is the SBB learner of
// sbb/, which the CLI runs itself), its own table ([sarsa], [treegp]) holds
// its parameters, and run() trains to a champion Policy (baselines/policy.h)
// that acts on an Episode, with its results on the task's fixed validation
// and test sets and its training curve.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "baselines/policy.h"
#include "base/config.h"
#include "sbb/environment.h"
#include "sbb/run.h"

namespace baselines {

// The learner kinds [learner] kind accepts.
inline const std::vector<std::string> kLearnerKinds = {"sbb", "sarsa", "treegp"};

// [learner] kind of `cfg`: "sbb" when there is no [learner] table (nothing
// is written into the document then), else the key (default "sbb"), checked
// against kLearnerKinds. Throws sbb::ConfigError.
std::string learner_kind(sbb::Config& cfg);

// What a baseline run produced.
struct BaselineResult {
  std::shared_ptr<const Policy> champion;
  std::string description;               // Policy::describe()
  std::string policy_text;               // what restore() needs besides weights ("" for Sarsa)
  std::vector<double> weights;           // Sarsa's weights (empty for tree GP)
  std::vector<sbb::Point> validation_points, test_points;
  SetOutcomes validation, test;          // validation empty if the learner has no validation
  Curve curve;
  int64_t steps = 0;                     // training steps in all
};

using CheckpointSink = std::function<void(const LearnerCheckpoint&)>;

class BaselineLearner {
 public:
  virtual ~BaselineLearner() = default;
  virtual std::string kind() const = 0;
  // Trains on `task` and picks and tests the champion on the sets of `ev`
  // (the learner's rule: Sarsa's final greedy policy; tree GP's individual
  // solving most test points). Progress lines go to `progress` (may be null).
  // With `from`, training continues that checkpoint (of this learner and
  // configuration; std::runtime_error if it does not fit); `checkpoint`, if
  // given, receives the state every checkpoint_every() units. A continued
  // run ends exactly as the uninterrupted one.
  virtual BaselineResult run(const sbb::Task& task, const sbb::EvaluationConfig& ev, int threads,
                             std::ostream* progress, const LearnerCheckpoint* from = nullptr,
                             const CheckpointSink& checkpoint = {}) = 0;
  // What run() has done after `done` units (LearnerCheckpoint::done), for
  // messages: "episode 3000 of 50000".
  virtual std::string describe_progress(int64_t done) const = 0;
  // The champion again from run()'s policy_text and weights (for sbb
  // evaluate and sbb replay). Throws std::runtime_error if they do not fit.
  virtual std::shared_ptr<const Policy> restore(const std::string& policy_text,
                                                const std::vector<double>& weights) const = 0;
};

// Reads the learner's table of `cfg` ([sarsa] or [treegp]; defaults written
// back) for `task`, seeded by `seed`. `generation_cap` >= 0 caps tree GP's
// generations (sbb run --generations); Sarsa refuses it. Throws
// sbb::ConfigError naming the key.
std::unique_ptr<BaselineLearner> make_learner(const std::string& kind, sbb::Config& cfg,
                                              const sbb::Task& task, uint64_t seed,
                                              int64_t generation_cap = -1);

}  // namespace baselines
