// sbb/environment.h: the environment adaptor, the one interface through which
// the learner meets a task domain. A domain implements two classes:
//
//   Task     the loaded, immutable domain (world, constants, point routines);
//            shared read-only by every evaluation thread.
//   Episode  one simulator instance with its small mutable state; each
//            evaluation thread owns one (Task::make_episode) and resets it to
//            a point for every episode. Reset never rebuilds the world.
//
// The learner calls, for every (host, point) pair:
//
//   episode.reset(point, mode, ctx);
//   while (true) {
//     action = policy(episode.observation());
//     Step s = episode.step(action);
//     if (s.terminated || s.truncated) break;
//   }
//   Outcome o = episode.finish(ctx);
//
// The full contract (who owns what, what must be deterministic) is written
// down in docs/adaptor.md. Nothing here includes an engine header.
#pragma once

#include <array>
#include <bit>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "base/rng.h"

namespace sbb {

// Largest observation a domain may have (doubles).
inline constexpr int kMaxStateDim = 16;
// Number of values a point may carry (a start, an exit, angles...).
inline constexpr int kMaxPointDim = 8;

// A point: one initial configuration of the task (thesis 3.1.3), plus, with
// goal diversity, its own goal. The meaning of `v` is the domain's (see its
// point_names()). Points are immutable once made; `id` orders them.
struct Point {
  int64_t id = -1;
  std::array<double, kMaxPointDim> v{};
};

// A phase's interaction with the domain: which point routine makes training
// points and which reward (goal) function scores episodes. Both are indices
// into the domain's point_routines() and reward_modes() lists.
struct Mode {
  int points = 0;
  int reward = 0;
  friend bool operator==(const Mode&, const Mode&) = default;
};

// What a domain may remember about one host across that host's episodes
// (pinball's evaluation budget, Eq. 4.1, depends on the host's earlier
// episodes). Owned by the learner, one per host, updated only by
// Episode::finish in the order the host's points are evaluated (point id).
// Validation and test episodes get no context (nullptr): they are
// independent of one another and of the host's training history.
//
// Episode::finish only adds to it: its update is `*ctx += what finish adds
// to a zero context`. The learner relies on that to play a host's episodes
// several at once (Task::reset_reads_context) and add their contributions
// in point order afterwards, which gives the same bits.
struct HostContext {
  int64_t episodes = 0;       // completed training episodes of this host
  double sum_return = 0.0;    // sum of their raw returns g (domain-defined)
  HostContext& operator+=(const HostContext& d) {
    episodes += d.episodes;
    sum_return += d.sum_return;
    return *this;
  }
  friend bool operator==(const HostContext&, const HostContext&) = default;
};

// The result of one atomic action.
struct Step {
  double reward = 0.0;       // instantaneous reward r(t) (domain units)
  bool terminated = false;   // the task ended (goal, failure)
  bool truncated = false;    // a limit ended it (budget, time)
};

// The outcome of a finished episode, G(h, p) of Eq. 3.1 and what the
// champion selection and the logs need.
struct Outcome {
  double G = 0.0;            // episodic reward, >= 0 (fitness sharing needs it)
  bool solved = false;       // the domain's "solved" test
  int32_t steps = 0;         // atomic actions taken
  double raw_return = 0.0;   // sum of instantaneous rewards
  int32_t reason = 0;        // index into Task::end_reasons()
  friend bool operator==(const Outcome&, const Outcome&) = default;
};

// A continuous action a domain may take besides its atomic ones (the truck's
// steering angle, for tree GP, thesis Appendix A). Values outside [lo, hi]
// are clamped by the domain.
struct ContinuousAction {
  std::string name;   // "steering"
  std::string unit;   // "rad"
  double lo = 0.0;    // smallest value
  double hi = 0.0;    // largest value
};

// Which of the fixed evaluation sets (thesis 5.1).
enum class PointSet { validation, test };

// How the champion is picked from the validation results (thesis 5.1).
enum class ChampionRule {
  most_solved,      // pinball: most validation points solved; ties: mean G
  highest_mean_G,   // truck: highest mean G; ties: most solved
};

// One simulator instance. Not thread-safe; one per thread.
class Episode {
 public:
  virtual ~Episode() = default;

  // Starts an episode at `point` under `mode`. `ctx` is the host's context
  // for training episodes, nullptr for validation and test episodes.
  virtual void reset(const Point& point, Mode mode, const HostContext* ctx) = 0;

  // The state variables the learner sees, Task::state_dim() values. Valid
  // until the next reset or step.
  virtual std::span<const double> observation() const = 0;

  // The domain's raw state (Task::raw_state_names()), for logs and replays.
  virtual std::span<const double> raw_state() const = 0;

  // Applies atomic action `action` (0 <= action < Task::num_actions()).
  // Must not allocate. Deterministic: the same reset and actions give the
  // same states, bit for bit, on the same build.
  virtual Step step(int action) = 0;

  // Applies the continuous action `value` (Task::continuous_action(); the
  // domain clamps it to [lo, hi]). Only for domains that declare one; the
  // default throws std::logic_error. Same contract as step(int).
  virtual Step step_continuous(double value) {
    (void)value;
    throw std::logic_error("this domain has no continuous action");
  }

  // Ends the episode: computes G(h, p) and, for training episodes, updates
  // the host's context. Call once after the last step.
  virtual Outcome finish(HostContext* ctx) = 0;
};

// The loaded domain. Immutable after construction; shared by all threads.
class Task {
 public:
  virtual ~Task() = default;

  // Registered domain name ("pinball", "truck", ...).
  virtual std::string_view domain() const = 0;

  // Observation size and names (for logs), state_dim() <= kMaxStateDim.
  virtual int state_dim() const = 0;
  virtual std::vector<std::string> state_names() const = 0;
  virtual std::vector<std::string> raw_state_names() const = 0;
  // True if every observation equals the raw state, value for value (logs
  // then store only the raw state).
  virtual bool observation_is_raw_state() const { return false; }

  // Atomic actions 0..num_actions()-1 and their names.
  virtual int num_actions() const = 0;
  virtual std::vector<std::string> action_names() const = 0;

  // The continuous action episodes accept through Episode::step_continuous,
  // or nullopt (the default) if the domain has none.
  virtual std::optional<ContinuousAction> continuous_action() const { return std::nullopt; }

  // Names of the values of a Point (point_dim() <= kMaxPointDim).
  virtual std::vector<std::string> point_names() const = 0;

  // Point routines and reward modes a phase may name (index = Mode field).
  virtual std::vector<std::string> point_routines() const = 0;
  virtual std::vector<std::string> reward_modes() const = 0;

  // Why episodes end (index = Outcome::reason).
  virtual std::vector<std::string> end_reasons() const = 0;

  // A new training point under point routine `routine`, drawn from `rng`
  // (thesis 4.1.4, 4.2.4). Never an invalid point. `id` is the caller's.
  virtual Point sample_point(int routine, Rng& rng) const = 0;

  // The fixed validation or test set: `count` points drawn from a generator
  // seeded by `seed`, with the domain's rules for that set (thesis 5.1,
  // 5.3.1). Ids are 0..count-1. The same arguments give the same set.
  virtual std::vector<Point> evaluation_set(PointSet which, int count,
                                            uint64_t seed) const = 0;

  // An evaluation point drawn by another task of this domain (the run's
  // validation or test set, drawn on the world the run was evolved on)
  // carried onto this task, for `sbb evaluate --world` (transfer between
  // worlds): the same start, with this task's rules for evaluation points
  // applied (pinball: the exit becomes this world's global exit). nullopt,
  // with the reason in `why`, if the start is not a valid evaluation start
  // here (inside an obstacle, a wall). The default keeps every point as it
  // is, for domains whose points do not depend on a world.
  virtual std::optional<Point> carry_evaluation_point(const Point& p, std::string* why) const {
    (void)why;
    return p;
  }

  // The domain's default number of validation and test points, if it has
  // its own (the truck's 1,000, thesis 5.3.1); else EvaluationConfig's.
  virtual std::optional<int> evaluation_size() const { return std::nullopt; }

  // The mode used for validation and test episodes.
  virtual Mode evaluation_mode() const = 0;

  // True (the default) if Episode::reset reads the host's context, so that
  // a host's training episodes must be played one after the other (pinball:
  // the budget of Eq. 4.1 depends on the earlier episodes' returns). False
  // lets the learner play them several at once in SIMD lanes.
  virtual bool reset_reads_context() const { return true; }

  // How the champion is chosen.
  virtual ChampionRule champion_rule() const = 0;

  // A new simulator for one thread.
  virtual std::unique_ptr<Episode> make_episode() const = 0;

  // Steps several of this task's episodes at once: for every e set in
  // `active`, out[e] = episodes[e]->step(actions[e]). The default does just
  // that; a domain may step them together (the truck's kinematic plant
  // computes its sines, cosines and atan2 for all of them in SIMD lanes)
  // with the same results bit for bit. Must not allocate.
  virtual void step_all(std::span<Episode* const> episodes, const int32_t* actions,
                        uint32_t active, Step* out) const {
    for (uint32_t a = active; a; a &= a - 1) {
      const int e = std::countr_zero(a);
      out[e] = episodes[static_cast<size_t>(e)]->step(actions[e]);
    }
  }

  // The physics engines behind this domain's plants and their versions
  // ("Box2D 2.4.1"), for run files' provenance; empty for none.
  virtual std::string engines() const { return {}; }

  // For `sbb run`'s estimate of a trial's time (sbb/estimate.h): the
  // engine-backed plant the episodes run on ("dynamic (Bullet 3.24 (double
  // precision))"), or empty when they run on a plain-function plant, whose
  // cost is small beside the learner's; and the mean steps of a training
  // episode to assume before any has run (the domain's figure from measured
  // thesis-scale runs, docs/performance.md; 0 if it has none).
  virtual std::string engine_plant() const { return {}; }
  virtual double typical_episode_steps() const { return 0.0; }

  // The world file's contents and name, for run files (may be empty).
  virtual std::string world_text() const = 0;
  virtual std::string world_name() const = 0;
};

}  // namespace sbb
