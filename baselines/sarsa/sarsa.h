// baselines/sarsa/sarsa.h: linear gradient-descent Sarsa(lambda) with
// epsilon-greedy action selection (Sutton and Barto 1998, Figure 8.8), on
// the Fourier basis (fourier.h) or hashed tile coding (tiles.h), consuming
// only the adaptor (sbb/environment.h). The thesis's baseline, Section 4.3.2
// and Table 4.3; docs/baselines.md states every choice.
//
//   SarsaParams p = ...;                     // read_sarsa_params in experiments/cli
//   SarsaResult r = train_sarsa(task, p);    // sequential, seeded by p.seed
//   baselines::evaluate(*r.policy, task, points, mode, threads);
//
// Table 4.3's labels are swapped against the usual names: its "eligibility
// trace (gamma)" row holds 1.0 and its "discount factor (lambda)" row 0.9 /
// 0.25. We read discount gamma = 1.0 and trace decay lambda = 0.9 (pinball) /
// 0.25 (truck).
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "baselines/policy.h"
#include "baselines/sarsa/fourier.h"
#include "baselines/sarsa/tiles.h"
#include "sbb/environment.h"

namespace baselines::sarsa {

enum class BasisKind { fourier, tiles };

// Eligibility traces. Accumulating: e += phi_i; replacing: e = phi_i (for
// binary features the usual replacing trace).
enum class TraceKind { accumulating, replacing };

// The reward Sarsa learns from (the episode's Outcome, and so the champion's
// records, are the domain's own whatever this is).
enum class RewardKind {
  domain,     // Step::reward as the domain gives it (pinball: the original
              // PinBall's -1 / -5 per step and +10,000 at the exit)
  step_cost,  // -1 per step (the corridor: the return is minus the path length)
  truck,      // thesis 5.3.3: 0 per step; -600 on a jackknife; else at the end
              // C - sqrt(x^2 + y^2 + theta_s^2) + 1 (observation 0, 1, 3)
};

struct SarsaParams {
  double alpha = 0.001;    // learning rate (Table 4.3: 0.001 pinball, 0.25 truck)
  double gamma = 1.0;      // discount (Table 4.3's "eligibility trace" row)
  double lambda = 0.9;     // trace decay (Table 4.3's "discount factor" row)
  double epsilon = 0.01;   // exploration (Table 4.3: 0.01 pinball, 0.05 truck)
  int64_t episodes = 1000; // training episodes
  int max_steps = 0;       // step limit of a training episode (0: the domain's own)
  int point_routine = 0;   // the task's point routine for training starts
  BasisKind basis = BasisKind::fourier;
  int fourier_order = 4;   // (order + 1)^d functions per action
  // The range of every observation variable: the Fourier basis scales
  // the state to [0, 1] with it (clamping outside), tile coding tiles it.
  std::vector<double> lo, hi;
  int tilings = 16;            // tile coding: T
  std::vector<int> tiles;      // tile coding: tiles across each range
  int memory = 65536;          // tile coding: hashed weights per action
  TraceKind trace = TraceKind::accumulating;
  double min_trace = 1e-5;     // tile coding: traces below this are dropped (cost
                               // only; the Fourier basis keeps all, densely)
  RewardKind reward = RewardKind::domain;
  double truck_c = 0.0;        // C of the truck reward (thesis: best with 0)
  uint64_t seed = 1;
};

// Throws std::invalid_argument naming the first parameter out of range for
// `task` (sizes of lo/hi/tiles against the state, ranges, the truck reward
// on a task without a "jackknife" end).
void check_params(const SarsaParams& p, const sbb::Task& task);

// The state -> active features map of either basis: `active()` (index,
// value) pairs per state, indices in [0, size()).
class FeatureMap {
 public:
  explicit FeatureMap(const SarsaParams& p);
  int size() const;    // weights per action
  int active() const;  // features per state
  // Per-weight learning rate for base rate alpha: Fourier alpha / ||c_i||
  // (alpha for c = 0); tile coding alpha / tilings (so that a full update
  // moves Q by alpha times the error).
  double rate(int i, double alpha) const;

  struct Workspace {
    FourierBasis::Workspace fourier;
    std::vector<double> scaled;
  };
  Workspace workspace() const;
  void encode(std::span<const double> obs, Workspace& ws, std::span<int32_t> index,
              std::span<double> value) const;

  BasisKind kind() const { return kind_; }
  const FourierBasis* fourier() const { return fourier_.get(); }
  const TileCoder* tiles() const { return tiles_.get(); }

 private:
  BasisKind kind_;
  std::vector<double> lo_, hi_;
  std::shared_ptr<const FourierBasis> fourier_;
  std::shared_ptr<const TileCoder> tiles_;
};

// The learned action values: weights[a * map.size() + i].
struct LinearQ {
  FeatureMap map;
  int actions = 0;
  std::vector<double> weights;
};

// The greedy policy on learned values (ties: the lowest action).
class SarsaPolicy final : public Policy {
 public:
  explicit SarsaPolicy(std::shared_ptr<const LinearQ> q) : q_(std::move(q)) {}
  std::unique_ptr<Actor> actor() const override;
  std::string describe() const override;
  const LinearQ& q() const { return *q_; }

 private:
  std::shared_ptr<const LinearQ> q_;
};

// One training episode's figures (the training curve).
struct TrainingEpisode {
  double ret = 0.0;        // return under params.reward
  sbb::Outcome outcome;    // the domain's outcome (G, solved, steps, reason)
};

struct SarsaResult {
  std::shared_ptr<const SarsaPolicy> policy;
  std::vector<TrainingEpisode> curve;  // one per training episode
  int64_t steps = 0;                   // training steps in all
};

// Called after every training episode (0-based); return false to stop early.
using SarsaProgress = std::function<bool(int64_t episode, const TrainingEpisode&)>;

// Everything training needs to continue bit for bit after `episodes`
// training episodes: the traces are cleared at the end of every episode, so
// between two episodes the learner is its weights, its two generators and
// its counters (a checkpoint, baselines/run).
struct SarsaState {
  int64_t episodes = 0;                 // training episodes completed
  std::vector<double> weights;          // LinearQ::weights
  uint64_t point_rng_state = 0, point_rng_increment = 0;    // the starts' generator
  uint64_t action_rng_state = 0, action_rng_increment = 0;  // exploration and ties
  int64_t steps = 0;                    // training steps so far
  std::vector<TrainingEpisode> curve;   // one per completed episode
};
using SarsaCheckpoint = std::function<void(const SarsaState&)>;

// Trains from params.episodes starts drawn by the task's point routine.
// Sequential and deterministic for a seed. With `from`, continues that state
// (of the same parameters) instead of starting afresh; with
// `checkpoint_every` > 0, calls `checkpoint` after every such number of
// completed episodes (not after the last one). A run continued from a
// checkpoint ends exactly as the uninterrupted run.
SarsaResult train_sarsa(const sbb::Task& task, const SarsaParams& params,
                        const SarsaProgress& progress = {}, const SarsaState* from = nullptr,
                        int64_t checkpoint_every = 0, const SarsaCheckpoint& checkpoint = {});

// The agent's state, exposed for tests and the benchmark: one Sarsa(lambda)
// learner on one episode. train_sarsa is a loop of run_episode.
class SarsaAgent {
 public:
  SarsaAgent(const sbb::Task& task, const SarsaParams& params);
  // Plays one training episode from `start` with learning.
  TrainingEpisode run_episode(sbb::Episode& episode, const sbb::Point& start, sbb::Mode mode);
  // One Sarsa step's work without the plant (the benchmark's unit):
  // features of `obs`, the action values, epsilon-greedy, marking the traces,
  // the weight update and the trace decay. The update's size is scaled by
  // 1e-9 so that the weights stay bounded over a benchmark's millions of
  // calls on unrelated states; the work is that of a real step.
  int step_work(std::span<const double> obs, double reward);
  const LinearQ& q() const { return q_; }
  std::shared_ptr<const LinearQ> snapshot() const { return std::make_shared<LinearQ>(q_); }
  int64_t steps() const { return steps_; }
  const sbb::Rng& rng() const { return rng_; }
  // Continues from a checkpoint's weights, generator and step count
  // (std::invalid_argument if the weights do not fit).
  void restore(const std::vector<double>& weights, uint64_t rng_state, uint64_t rng_increment,
               int64_t steps);

 private:
  void q_values(std::span<const int32_t> idx, std::span<const double> val, std::span<double> q) const;
  int choose(std::span<const double> q);
  void mark(int action, std::span<const int32_t> idx, std::span<const double> val);
  void update(double delta);
  void decay();
  void clear_traces();

  SarsaParams p_;
  LinearQ q_;
  bool dense_ = false;               // Fourier: dense traces, no active list
  std::vector<double> rate_;         // per weight (Fourier), or one (tile coding)
  std::vector<double> trace_;
  std::vector<int32_t> active_;
  std::vector<uint8_t> listed_;
  FeatureMap::Workspace ws_;
  std::vector<int32_t> idx_, idx2_;
  std::vector<double> val_, val2_, qv_, qv2_;
  sbb::Rng rng_;
  int jackknife_reason_ = -1;
  int64_t steps_ = 0;
};

}  // namespace baselines::sarsa
