// physics/truck/truck_task.cpp: TruckTask and TruckEpisode, the truck
// domain behind the adaptor.
#include "physics/truck/truck_task.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "physics/truck/kinematic_plant.h"
#include "physics/truck/truck_collision.h"
#include "base/dmath.h"

namespace truck {

TruckState sample_start(const worlds::TruckWorld& w, sbb::Rng& rng) {
  for (int draw = 0; draw < kMaxStartDraws; ++draw) {
    // Steps 1-2 of Section 4.2.4: (x, y) on the open field, again if in a wall.
    double x = rng.uniform(w.field_x_min, w.field_x_max);
    double y = rng.uniform(w.field_y_min, w.field_y_max);
    if (x == w.field_x_min || y == w.field_y_min) continue;  // open ranges
    if (worlds::wall_containing(w, {x, y}) >= 0) continue;
    // Steps 3-4: theta_s on (-pi, pi], theta_c = theta_s.
    double theta = kPi - 2.0 * kPi * rng.uniform();
    return {x, y, theta, theta};
  }
  throw std::runtime_error(w.file_name + ": no start found outside the walls in " +
                           std::to_string(kMaxStartDraws) + " draws");
}

bool straight_path_clear(const worlds::TruckWorld& w, const TruckState& s) {
  const double dx = -dmath::cos(s.theta_s), dy = -dmath::sin(s.theta_s);
  // Distance along (dx, dy) to the field's boundary.
  double t = std::numeric_limits<double>::infinity();
  if (dx < 0.0) t = std::min(t, (w.field_x_min - s.x) / dx);
  if (dx > 0.0) t = std::min(t, (w.field_x_max - s.x) / dx);
  if (dy < 0.0) t = std::min(t, (w.field_y_min - s.y) / dy);
  if (dy > 0.0) t = std::min(t, (w.field_y_max - s.y) / dy);
  t = std::max(t, 0.0);
  worlds::TruckPoint a{s.x, s.y}, b{s.x + t * dx, s.y + t * dy};
  for (const worlds::TruckWall& wall : w.walls)
    if (worlds::segment_meets_wall(wall, a, b)) return false;
  return true;
}

sbb::Point make_point(const TruckState& s, int64_t id) {
  sbb::Point p;
  p.id = id;
  p.v[0] = s.x;
  p.v[1] = s.y;
  p.v[2] = s.theta_c;
  p.v[3] = s.theta_s;
  return p;
}

TruckState point_state(const sbb::Point& p) { return {p.v[0], p.v[1], p.v[2], p.v[3]}; }

namespace {

class TruckEpisode final : public sbb::Episode {
 public:
  TruckEpisode(std::shared_ptr<const worlds::TruckWorld> world, const TaskOptions& options)
      : world_(std::move(world)), options_(options), model_(*world_) {
    if (options_.plant == Plant::dynamic)
      dynamic_ = std::make_unique<DynamicPlant>(world_, options_.dynamic);
    else if (options_.full_outline)
      collision_ = std::make_unique<TruckCollision>(world_);
  }

  void reset(const sbb::Point& point, sbb::Mode mode, const sbb::HostContext*) override {
    state_ = point_state(point);
    reward_mode_ = mode.reward;
    steps_ = 0;
    reason_ = kUnfinished;
    return_ = 0.0;
    if (dynamic_) dynamic_->reset(state_);
    publish();
  }

  std::span<const double> observation() const override { return obs_; }
  std::span<const double> raw_state() const override { return raw_; }

  sbb::Step step(int action) override {
    if (reason_ != kUnfinished) return {0.0, reason_ != kTime, reason_ == kTime};
    if (dynamic_) {
      dynamic_->step(action);
      state_ = dynamic_->state();
    } else {
      state_ = kinematic_step(model_, state_, action);
    }
    return after_step();
  }

  // The continuous action: the steering angle in radians, clamped to
  // [-kMaxContinuousSteering, kMaxContinuousSteering].
  sbb::Step step_continuous(double u) override {
    if (reason_ != kUnfinished) return {0.0, reason_ != kTime, reason_ == kTime};
    u = std::clamp(u, -kMaxContinuousSteering, kMaxContinuousSteering);
    if (dynamic_) {
      dynamic_->step_angle(u);
      state_ = dynamic_->state();
    } else {
      state_ = kinematic_step_angle(model_, state_, u);
    }
    return after_step();
  }

  // For TruckTask::step_all: whether step(action) would move the
  // kinematic plant, the state it moves, and the step given the plant's
  // next state (what step(action) does after kinematic_step).
  bool kinematic_pending() const { return !dynamic_ && reason_ == kUnfinished; }
  const TruckState& state() const { return state_; }
  const KinematicModel& model() const { return model_; }
  sbb::Step advance(const TruckState& next) {
    state_ = next;
    return after_step();
  }

  sbb::Outcome finish(sbb::HostContext* ctx) override {
    sbb::Outcome o;
    o.G = reward();
    o.solved = solved(state_, reason_);
    o.steps = steps_;
    o.raw_return = return_;
    o.reason = reason_;
    if (ctx) {
      ctx->episodes += 1;
      ctx->sum_return += return_;
    }
    return o;
  }

 private:
  // The end tests and the reward after the plant moved (both step kinds).
  sbb::Step after_step() {
    ++steps_;
    reason_ = end_reason();
    publish();
    sbb::Step s;
    if (reason_ != kUnfinished) {
      s.reward = reward();
      s.terminated = reason_ != kTime;
      s.truncated = reason_ == kTime;
      return_ += s.reward;
    }
    return s;
  }

  // The first end (truck_rules.h order) that holds after a step.
  int end_reason() {
    if (jackknifed(state_)) return kJackknife;
    if (touches_wall()) return kWall;
    if (crossed_y_axis(state_)) return kYAxis;
    if (over_time(state_, steps_, world_->step_distance, world_->max_steps)) return kTime;
    return kUnfinished;
  }

  bool touches_wall() {
    if (!options_.full_outline) return worlds::wall_containing(*world_, {state_.x, state_.y}) >= 0;
    return dynamic_ ? dynamic_->outline_touching() >= 0
                    : collision_->outline_touching(state_) >= 0;
  }

  double reward() const {
    if (reward_mode_ == kSpatiotemporalReward)
      return spatiotemporal_reward(state_, reason_, steps_, world_->max_steps,
                                   options_.spatiotemporal_theta);
    return standard_reward(state_, reason_);
  }

  void publish() {
    obs_[0] = raw_[0] = state_.x;
    obs_[1] = raw_[1] = state_.y;
    raw_[2] = state_.theta_c;
    raw_[3] = state_.theta_s;
    obs_[2] = wrap_angle(state_.theta_c);
    obs_[3] = wrap_angle(state_.theta_s);
  }

  std::shared_ptr<const worlds::TruckWorld> world_;
  TaskOptions options_;
  KinematicModel model_;
  std::unique_ptr<DynamicPlant> dynamic_;
  std::unique_ptr<TruckCollision> collision_;

  TruckState state_;
  int reward_mode_ = kStandardReward;
  int steps_ = 0;
  int reason_ = kUnfinished;
  double return_ = 0.0;
  double obs_[4] = {};
  double raw_[4] = {};
};

class TruckTask final : public sbb::Task {
 public:
  TruckTask(std::shared_ptr<const worlds::TruckWorld> world, const TaskOptions& options)
      : world_(std::move(world)), options_(options) {
    if (!(options_.spatiotemporal_theta > 0.0 && options_.spatiotemporal_theta <= kPi))
      throw std::invalid_argument("truck: spatiotemporal_theta must be in (0, pi] rad");
    if (world_->steering.size() > static_cast<size_t>(kMaxActions))
      throw std::invalid_argument("truck: more than 16 steering angles");
    // Builds one episode now so that bad dynamic parameters fail here.
    if (options_.plant == Plant::dynamic) DynamicPlant check(world_, options_.dynamic);
  }

  std::string_view domain() const override { return "truck"; }
  int state_dim() const override { return 4; }
  std::vector<std::string> state_names() const override {
    return {"x", "y", "theta_c", "theta_s"};
  }
  std::vector<std::string> raw_state_names() const override {
    return {"x", "y", "theta_c", "theta_s"};
  }
  int num_actions() const override { return static_cast<int>(world_->steering.size()); }
  std::optional<sbb::ContinuousAction> continuous_action() const override {
    return sbb::ContinuousAction{"steering", "rad", -kMaxContinuousSteering,
                                 kMaxContinuousSteering};
  }
  std::vector<std::string> action_names() const override {
    std::vector<std::string> names;
    for (double u : world_->steering) {
      char buf[32];
      double deg = u / kDegree;
      if (deg == 0.0) std::snprintf(buf, sizeof buf, "straight");
      else std::snprintf(buf, sizeof buf, "steer %+.4g deg", deg);
      names.emplace_back(buf);
    }
    return names;
  }
  std::vector<std::string> point_names() const override {
    return {"x", "y", "theta_c", "theta_s"};
  }
  std::vector<std::string> point_routines() const override { return {"start"}; }
  std::vector<std::string> reward_modes() const override {
    return {"standard", "spatiotemporal"};
  }
  std::vector<std::string> end_reasons() const override {
    return {std::begin(kEndReasonNames), std::end(kEndReasonNames)};
  }

  sbb::Point sample_point(int, sbb::Rng& rng) const override {
    return make_point(sample_start(*world_, rng));
  }

  std::vector<sbb::Point> evaluation_set(sbb::PointSet which, int count,
                                         uint64_t seed) const override {
    sbb::Rng rng(seed, which == sbb::PointSet::validation ? kValidationStream : kTestStream);
    std::vector<sbb::Point> out;
    out.reserve(static_cast<size_t>(std::max(count, 0)));
    int rejected = 0;
    while (static_cast<int>(out.size()) < count) {
      TruckState s = sample_start(*world_, rng);
      if (!straight_path_clear(*world_, s)) {
        if (++rejected > kMaxStartDraws)
          throw std::runtime_error(world_->file_name + ": no evaluation start with a straight "
                                   "path clear of the walls in " + std::to_string(kMaxStartDraws) +
                                   " draws");
        continue;
      }
      out.push_back(make_point(s, static_cast<int64_t>(out.size())));
    }
    return out;
  }

  // Transfer to this world: the start must be one this world's evaluation
  // sets could hold (on the open field, outside every wall, the
  // straight-line rule); the point is kept as it is.
  std::optional<sbb::Point> carry_evaluation_point(const sbb::Point& p,
                                                   std::string* why) const override {
    const TruckState s = point_state(p);
    const worlds::TruckWorld& w = *world_;
    std::string reason;
    if (!(s.x > w.field_x_min && s.x < w.field_x_max && s.y > w.field_y_min && s.y < w.field_y_max))
      reason = "outside the open field of " + w.file_name;
    else if (worlds::wall_containing(w, {s.x, s.y}) >= 0)
      reason = "inside a wall of " + w.file_name;
    else if (!straight_path_clear(w, s))
      reason = "reversing straight from it meets a wall of " + w.file_name +
               " (the straight-line rule of the evaluation sets)";
    if (reason.empty()) return p;
    if (why) *why = reason;
    return std::nullopt;
  }

  std::optional<int> evaluation_size() const override { return kEvaluationPoints; }
  sbb::Mode evaluation_mode() const override { return {kStartRoutine, kStandardReward}; }
  // reset ignores the context; finish only adds to it (sbb/environment.h).
  bool reset_reads_context() const override { return false; }
  sbb::ChampionRule champion_rule() const override { return sbb::ChampionRule::highest_mean_G; }
  std::unique_ptr<sbb::Episode> make_episode() const override {
    return std::make_unique<TruckEpisode>(world_, options_);
  }
  std::string world_text() const override { return world_->source_text; }
  std::string world_name() const override { return world_->file_name; }
  std::string engines() const override { return bullet_version(); }
  std::string engine_plant() const override {
    return options_.plant == Plant::dynamic ? "dynamic (" + bullet_version() + ")" : std::string();
  }
  double typical_episode_steps() const override { return kTypicalEpisodeSteps; }

  // The kinematic plant's steps of all the episodes together
  // (kinematic_step_many: its trigonometry in SIMD lanes); the others one
  // by one. The same results as step() bit for bit.
  void step_all(std::span<sbb::Episode* const> episodes, const int32_t* actions, uint32_t active,
                sbb::Step* out) const override {
    StateBatch in, next;
    int act[kMaxBatch], which[kMaxBatch];
    int n = 0;
    for (uint32_t a = active; a; a &= a - 1) {
      const int e = std::countr_zero(a);
      auto* ep = static_cast<TruckEpisode*>(episodes[static_cast<size_t>(e)]);
      if (!ep->kinematic_pending() || n == kMaxBatch) {
        out[e] = ep->step(actions[e]);
        continue;
      }
      in.at[n] = ep->state();
      act[n] = actions[e];
      which[n++] = e;
    }
    if (n == 0) return;
    // Every episode's model is this task's world's.
    const KinematicModel& model = static_cast<TruckEpisode*>(episodes[static_cast<size_t>(which[0])])->model();
    kinematic_step_many(model, in.at, act, n, next.at);
    for (int i = 0; i < n; ++i)
      out[which[i]] = static_cast<TruckEpisode*>(episodes[static_cast<size_t>(which[i])])->advance(next.at[i]);
  }

 private:
  std::shared_ptr<const worlds::TruckWorld> world_;
  TaskOptions options_;
};

}  // namespace

std::unique_ptr<sbb::Task> make_truck_task(std::shared_ptr<const worlds::TruckWorld> world,
                                           const TaskOptions& options) {
  return std::make_unique<TruckTask>(std::move(world), options);
}

}  // namespace truck
