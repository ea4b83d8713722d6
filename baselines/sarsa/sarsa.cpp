// baselines/sarsa/sarsa.cpp: linear Sarsa(lambda) (see sarsa.h).
#include "baselines/sarsa/sarsa.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "base/rng.h"

namespace baselines::sarsa {

namespace {

// Streams of the learner's two generators (ours).
constexpr uint64_t kPointStream = 0x5341525350ULL;  // "SARSP": training starts
constexpr uint64_t kActionStream = 0x5341525341ULL; // "SARSA": exploration, ties

void need(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("sarsa: " + what);
}

}  // namespace

void check_params(const SarsaParams& p, const sbb::Task& task) {
  const auto d = static_cast<size_t>(task.state_dim());
  need(p.alpha > 0.0 && p.alpha <= 1.0, "alpha must be in (0, 1]");
  need(p.gamma >= 0.0 && p.gamma <= 1.0, "gamma must be in [0, 1]");
  need(p.lambda >= 0.0 && p.lambda <= 1.0, "lambda must be in [0, 1]");
  need(p.epsilon >= 0.0 && p.epsilon <= 1.0, "epsilon must be in [0, 1]");
  need(p.episodes >= 0, "episodes must be >= 0");
  need(p.max_steps >= 0, "max_steps must be >= 0");
  need(p.point_routine >= 0 &&
           p.point_routine < static_cast<int>(task.point_routines().size()),
       "no such point routine");
  need(p.lo.size() == d && p.hi.size() == d,
       "lo and hi need one value per observation variable (" + std::to_string(d) + ")");
  for (size_t j = 0; j < d; ++j) need(p.lo[j] < p.hi[j], "lo must be below hi");
  if (p.basis == BasisKind::tiles)
    need(p.tiles.size() == d, "tiles needs one value per observation variable");
  need(p.min_trace >= 0.0 && p.min_trace < 1.0, "min_trace must be in [0, 1)");
  if (p.reward == RewardKind::truck) {
    auto reasons = task.end_reasons();
    need(std::find(reasons.begin(), reasons.end(), "jackknife") != reasons.end() && d >= 4,
         "the truck reward needs a task with a \"jackknife\" end and 4 state variables");
  }
}

// --- FeatureMap --------------------------------------------------------------

FeatureMap::FeatureMap(const SarsaParams& p) : kind_(p.basis), lo_(p.lo), hi_(p.hi) {
  if (kind_ == BasisKind::fourier) {
    fourier_ = std::make_shared<FourierBasis>(static_cast<int>(lo_.size()), p.fourier_order);
  } else {
    TileCodingSpec spec;
    spec.tilings = p.tilings;
    spec.tiles = p.tiles;
    spec.lo = p.lo;
    spec.hi = p.hi;
    spec.memory = p.memory;
    tiles_ = std::make_shared<TileCoder>(spec);
  }
}

int FeatureMap::size() const { return fourier_ ? fourier_->size() : tiles_->memory(); }
int FeatureMap::active() const { return fourier_ ? fourier_->size() : tiles_->tilings(); }

double FeatureMap::rate(int i, double alpha) const {
  return fourier_ ? fourier_->rate(i, alpha) : alpha / tiles_->tilings();
}

FeatureMap::Workspace FeatureMap::workspace() const {
  Workspace ws;
  if (fourier_) ws.fourier = fourier_->workspace();
  ws.scaled.resize(lo_.size());
  return ws;
}

void FeatureMap::encode(std::span<const double> obs, Workspace& ws, std::span<int32_t> index,
                        std::span<double> value) const {
  if (tiles_) {
    tiles_->indices(obs, index);
    std::fill(value.begin(), value.end(), 1.0);
    return;
  }
  for (size_t j = 0; j < lo_.size(); ++j)
    ws.scaled[j] = std::clamp((obs[j] - lo_[j]) / (hi_[j] - lo_[j]), 0.0, 1.0);
  fourier_->features(ws.scaled, value, ws.fourier);
  // The Fourier basis is dense: index[i] = i (filled once by the caller).
}

// --- the greedy policy ------------------------------------------------------

namespace {

class GreedyActor final : public Actor {
 public:
  explicit GreedyActor(std::shared_ptr<const LinearQ> q)
      : q_(std::move(q)), dense_(q_->map.kind() == BasisKind::fourier), ws_(q_->map.workspace()),
        idx_(static_cast<size_t>(q_->map.active())), val_(idx_.size()) {
    for (size_t i = 0; i < idx_.size(); ++i) idx_[i] = static_cast<int32_t>(i);
  }
  Action act(std::span<const double> obs) override {
    q_->map.encode(obs, ws_, idx_, val_);
    const auto n = static_cast<size_t>(q_->map.size());
    int best = 0;
    double best_q = 0.0;
    for (int a = 0; a < q_->actions; ++a) {
      const double* w = &q_->weights[static_cast<size_t>(a) * n];
      double v = 0.0;
      if (dense_) {
        for (size_t k = 0; k < val_.size(); ++k) v += w[k] * val_[k];
      } else {
        for (size_t k = 0; k < idx_.size(); ++k) v += w[idx_[k]] * val_[k];
      }
      if (a == 0 || v > best_q) {
        best = a;
        best_q = v;
      }
    }
    return {false, best, 0.0};
  }

 private:
  std::shared_ptr<const LinearQ> q_;
  bool dense_;  // Fourier: every function active, index k = k
  FeatureMap::Workspace ws_;
  std::vector<int32_t> idx_;
  std::vector<double> val_;
};

}  // namespace

std::unique_ptr<Actor> SarsaPolicy::actor() const { return std::make_unique<GreedyActor>(q_); }

std::string SarsaPolicy::describe() const {
  char buf[256];
  if (q_->map.kind() == BasisKind::fourier)
    std::snprintf(buf, sizeof buf, "sarsa greedy policy: Fourier basis order %d, %d x %d weights",
                  q_->map.fourier()->order(), q_->actions, q_->map.size());
  else
    std::snprintf(buf, sizeof buf, "sarsa greedy policy: tile coding, %d tilings, %d x %d weights",
                  q_->map.tiles()->tilings(), q_->actions, q_->map.size());
  return buf;
}

// --- the agent ----------------------------------------------------------------

SarsaAgent::SarsaAgent(const sbb::Task& task, const SarsaParams& params)
    : p_(params), q_{FeatureMap(params), task.num_actions(), {}},
      rng_(sbb::derive_seed(params.seed, kActionStream), kActionStream) {
  check_params(params, task);
  const auto n = static_cast<size_t>(q_.map.size());
  const auto actions = static_cast<size_t>(q_.actions);
  q_.weights.assign(actions * n, 0.0);
  trace_.assign(actions * n, 0.0);
  listed_.assign(actions * n, 0);
  // The Fourier basis is dense (every function is active in every state):
  // its traces are kept and decayed as one array, without the active list.
  dense_ = q_.map.kind() == BasisKind::fourier;
  if (!dense_) {
    rate_.assign(1, q_.map.rate(0, p_.alpha));
  } else {
    rate_.resize(actions * n);
    for (size_t f = 0; f < actions * n; ++f) rate_[f] = q_.map.rate(static_cast<int>(f % n), p_.alpha);
  }
  ws_ = q_.map.workspace();
  const auto m = static_cast<size_t>(q_.map.active());
  idx_.resize(m);
  idx2_.resize(m);
  val_.resize(m);
  val2_.resize(m);
  for (size_t i = 0; i < m; ++i) idx_[i] = idx2_[i] = static_cast<int32_t>(i);
  qv_.resize(actions);
  qv2_.resize(actions);
  auto reasons = task.end_reasons();
  for (size_t r = 0; r < reasons.size(); ++r)
    if (reasons[r] == "jackknife") jackknife_reason_ = static_cast<int>(r);
}

void SarsaAgent::q_values(std::span<const int32_t> idx, std::span<const double> val,
                          std::span<double> q) const {
  const auto n = static_cast<size_t>(q_.map.size());
  for (int a = 0; a < q_.actions; ++a) {
    const double* w = &q_.weights[static_cast<size_t>(a) * n];
    double v = 0.0;
    if (dense_) {
      for (size_t k = 0; k < val.size(); ++k) v += w[k] * val[k];  // index k = k
    } else {
      for (size_t k = 0; k < idx.size(); ++k) v += w[idx[k]] * val[k];
    }
    q[static_cast<size_t>(a)] = v;
  }
}

// Epsilon-greedy; ties between greedy actions broken uniformly at random.
int SarsaAgent::choose(std::span<const double> q) {
  const auto actions = static_cast<uint32_t>(q_.actions);
  if (rng_.chance(p_.epsilon)) return static_cast<int>(rng_.below(actions));
  double best = q[0];
  for (size_t a = 1; a < q.size(); ++a) best = std::max(best, q[a]);
  uint32_t ties = 0;
  for (double v : q) ties += v == best ? 1u : 0u;
  uint32_t pick = ties > 1 ? rng_.below(ties) : 0u;
  for (size_t a = 0; a < q.size(); ++a)
    if (q[a] == best && pick-- == 0) return static_cast<int>(a);
  return 0;
}

void SarsaAgent::mark(int action, std::span<const int32_t> idx, std::span<const double> val) {
  const size_t base = static_cast<size_t>(action) * static_cast<size_t>(q_.map.size());
  for (size_t k = 0; k < idx.size(); ++k) {
    const size_t f = base + static_cast<size_t>(idx[k]);
    if (p_.trace == TraceKind::accumulating) trace_[f] += val[k];
    else trace_[f] = val[k];
    if (dense_) continue;
    if (!listed_[f]) {
      listed_[f] = 1;
      active_.push_back(static_cast<int32_t>(f));
    }
  }
}

void SarsaAgent::update(double delta) {
  // Tile coding: one rate for every weight; Fourier: a rate per weight,
  // stored per (action, function) so that no index is divided.
  if (dense_) {
    const size_t m = q_.weights.size();
    double* w = q_.weights.data();
    const double* z = trace_.data();
    const double* r = rate_.data();
    for (size_t f = 0; f < m; ++f) w[f] += r[f] * delta * z[f];
    return;
  }
  if (rate_.size() == 1) {
    const double k = rate_[0] * delta;
    for (int32_t f : active_) q_.weights[static_cast<size_t>(f)] += k * trace_[static_cast<size_t>(f)];
    return;
  }
  for (int32_t f : active_)
    q_.weights[static_cast<size_t>(f)] +=
        rate_[static_cast<size_t>(f)] * delta * trace_[static_cast<size_t>(f)];
}

void SarsaAgent::decay() {
  const double k = p_.gamma * p_.lambda;
  if (dense_) {
    for (double& z : trace_) z *= k;
    return;
  }
  size_t keep = 0;
  for (size_t i = 0; i < active_.size(); ++i) {
    const auto f = static_cast<size_t>(active_[i]);
    trace_[f] *= k;
    if (std::abs(trace_[f]) < p_.min_trace || trace_[f] == 0.0) {
      trace_[f] = 0.0;
      listed_[f] = 0;
    } else {
      active_[keep++] = active_[i];
    }
  }
  active_.resize(keep);
}

void SarsaAgent::clear_traces() {
  if (dense_) {
    std::fill(trace_.begin(), trace_.end(), 0.0);
    return;
  }
  for (int32_t f : active_) {
    trace_[static_cast<size_t>(f)] = 0.0;
    listed_[static_cast<size_t>(f)] = 0;
  }
  active_.clear();
}

TrainingEpisode SarsaAgent::run_episode(sbb::Episode& episode, const sbb::Point& start,
                                        sbb::Mode mode) {
  TrainingEpisode out;
  episode.reset(start, mode, nullptr);
  q_.map.encode(episode.observation(), ws_, idx_, val_);
  q_values(idx_, val_, qv_);
  int a = choose(qv_);
  int t = 0;
  while (true) {
    sbb::Step s = episode.step(a);
    ++t;
    ++steps_;
    const bool end = s.terminated || s.truncated || (p_.max_steps > 0 && t >= p_.max_steps);
    // The reward under params.reward; the truck's end reward needs the
    // outcome's end reason, so the episode is finished here.
    double r = 0.0;
    switch (p_.reward) {
      case RewardKind::domain: r = s.reward; break;
      case RewardKind::step_cost: r = -1.0; break;
      case RewardKind::truck: r = 0.0; break;
    }
    if (end) {
      out.outcome = episode.finish(nullptr);
      if (p_.reward == RewardKind::truck) {
        std::span<const double> o = episode.observation();
        r = out.outcome.reason == jackknife_reason_
                ? -600.0
                : p_.truck_c - std::sqrt(o[0] * o[0] + o[1] * o[1] + o[3] * o[3]) + 1.0;
      }
    }
    out.ret += r;
    double delta = r - qv_[static_cast<size_t>(a)];
    mark(a, idx_, val_);
    if (end) {
      // Terminal (and cut) episodes do not bootstrap: Q(end) = 0.
      update(delta);
      break;
    }
    q_.map.encode(episode.observation(), ws_, idx2_, val2_);
    q_values(idx2_, val2_, qv2_);
    const int a2 = choose(qv2_);
    delta += p_.gamma * qv2_[static_cast<size_t>(a2)];
    update(delta);
    decay();
    std::swap(idx_, idx2_);
    std::swap(val_, val2_);
    std::swap(qv_, qv2_);
    a = a2;
  }
  clear_traces();
  return out;
}

int SarsaAgent::step_work(std::span<const double> obs, double reward) {
  q_.map.encode(obs, ws_, idx2_, val2_);
  q_values(idx2_, val2_, qv2_);
  const int a2 = choose(qv2_);
  const double delta = reward + p_.gamma * qv2_[static_cast<size_t>(a2)] - qv_[0];
  mark(a2, idx2_, val2_);
  update(delta * 1e-9);
  decay();
  return a2;
}

void SarsaAgent::restore(const std::vector<double>& weights, uint64_t rng_state,
                         uint64_t rng_increment, int64_t steps) {
  if (weights.size() != q_.weights.size())
    throw std::invalid_argument("sarsa: a checkpoint of " + std::to_string(weights.size()) +
                                " weights for a learner of " + std::to_string(q_.weights.size()));
  q_.weights = weights;
  rng_.restore(rng_state, rng_increment);
  steps_ = steps;
}

SarsaResult train_sarsa(const sbb::Task& task, const SarsaParams& params,
                        const SarsaProgress& progress, const SarsaState* from,
                        int64_t checkpoint_every, const SarsaCheckpoint& checkpoint) {
  SarsaAgent agent(task, params);
  sbb::Rng point_rng(sbb::derive_seed(params.seed, kPointStream), kPointStream);
  std::unique_ptr<sbb::Episode> episode = task.make_episode();
  const sbb::Mode mode{params.point_routine, task.evaluation_mode().reward};
  SarsaResult result;
  result.curve.reserve(static_cast<size_t>(params.episodes));
  int64_t first = 0;
  if (from) {
    if (from->episodes < 0 || from->episodes > params.episodes ||
        static_cast<int64_t>(from->curve.size()) != from->episodes)
      throw std::invalid_argument("sarsa: a checkpoint after " + std::to_string(from->episodes) +
                                  " episodes does not fit a run of " +
                                  std::to_string(params.episodes));
    agent.restore(from->weights, from->action_rng_state, from->action_rng_increment, from->steps);
    point_rng.restore(from->point_rng_state, from->point_rng_increment);
    result.curve = from->curve;
    first = from->episodes;
  }
  for (int64_t e = first; e < params.episodes; ++e) {
    sbb::Point start = task.sample_point(params.point_routine, point_rng);
    start.id = e;
    result.curve.push_back(agent.run_episode(*episode, start, mode));
    if (progress && !progress(e, result.curve.back())) break;
    if (checkpoint && checkpoint_every > 0 && (e + 1) % checkpoint_every == 0 &&
        e + 1 < params.episodes) {
      SarsaState st;
      st.episodes = e + 1;
      st.weights = agent.q().weights;
      st.point_rng_state = point_rng.state();
      st.point_rng_increment = point_rng.increment();
      st.action_rng_state = agent.rng().state();
      st.action_rng_increment = agent.rng().increment();
      st.steps = agent.steps();
      st.curve = result.curve;
      checkpoint(st);
    }
  }
  result.steps = agent.steps();
  result.policy = std::make_shared<SarsaPolicy>(agent.snapshot());
  return result;
}

}  // namespace baselines::sarsa
