// physics/corridor/corridor_domain.cpp: the corridor grid domain.
#include "physics/corridor/corridor_domain.h"

#include <cstdlib>
#include <ostream>
#include <stdexcept>

namespace corridor {
namespace {

enum Routine { kStart = 0, kStartGoal = 1 };

class CorridorEpisode final : public sbb::Episode {
 public:
  explicit CorridorEpisode(const CorridorSpec& spec) : spec_(spec) {}

  void reset(const sbb::Point& p, sbb::Mode, const sbb::HostContext*) override {
    x_ = static_cast<int>(p.v[0]);
    y_ = static_cast<int>(p.v[1]);
    gx_ = static_cast<int>(p.v[2]);
    gy_ = static_cast<int>(p.v[3]);
    distance_ = std::abs(gx_ - x_) + std::abs(gy_ - y_);
    steps_ = 0;
    ret_ = 0.0;
    reached_ = (distance_ == 0);
    update();
  }

  std::span<const double> observation() const override { return obs_; }
  std::span<const double> raw_state() const override { return raw_; }

  sbb::Step step(int action) override {
    switch (action) {
      case 0: if (x_ + 1 < spec_.width) ++x_; break;
      case 1: if (x_ > 0) --x_; break;
      case 2: if (y_ + 1 < spec_.height) ++y_; break;
      case 3: if (y_ > 0) --y_; break;
      default: break;
    }
    ++steps_;
    reached_ = (x_ == gx_ && y_ == gy_);
    double r = reached_ ? 1.0 : -0.01;
    ret_ += r;
    update();
    return {r, reached_, !reached_ && steps_ >= spec_.max_steps};
  }

  sbb::Outcome finish(sbb::HostContext* ctx) override {
    sbb::Outcome o;
    o.steps = steps_;
    o.solved = reached_;
    o.G = reached_ && steps_ > 0 ? static_cast<double>(distance_) / steps_ : 0.0;
    o.raw_return = ret_;
    o.reason = reached_ ? 0 : 1;
    if (ctx) {
      ctx->episodes += 1;
      ctx->sum_return += ret_;
    }
    return o;
  }

 private:
  void update() {
    obs_[0] = x_;
    obs_[1] = y_;
    obs_[2] = gx_ - x_;
    obs_[3] = gy_ - y_;
    raw_[0] = x_;
    raw_[1] = y_;
    raw_[2] = gx_;
    raw_[3] = gy_;
  }

  CorridorSpec spec_;
  int x_ = 0, y_ = 0, gx_ = 0, gy_ = 0, distance_ = 0, steps_ = 0;
  double ret_ = 0.0;
  bool reached_ = false;
  double obs_[4] = {};
  double raw_[4] = {};
};

class CorridorTask final : public sbb::Task {
 public:
  explicit CorridorTask(const CorridorSpec& spec) : spec_(spec) {
    if (spec.width < 2 || spec.height < 2 || spec.max_steps < 1)
      throw std::invalid_argument("corridor: width, height >= 2 and max_steps >= 1 required");
  }
  std::string_view domain() const override { return "corridor"; }
  int state_dim() const override { return 4; }
  std::vector<std::string> state_names() const override { return {"x", "y", "dx", "dy"}; }
  std::vector<std::string> raw_state_names() const override { return {"x", "y", "gx", "gy"}; }
  int num_actions() const override { return 4; }
  std::vector<std::string> action_names() const override { return {"+x", "-x", "+y", "-y"}; }
  std::vector<std::string> point_names() const override { return {"x", "y", "gx", "gy"}; }
  std::vector<std::string> point_routines() const override { return {"start", "start_goal"}; }
  std::vector<std::string> reward_modes() const override { return {"efficiency"}; }
  std::vector<std::string> end_reasons() const override { return {"goal", "max_steps"}; }

  sbb::Point sample_point(int routine, sbb::Rng& rng) const override {
    sbb::Point p;
    int gx = spec_.width / 2, gy = spec_.height / 2;
    if (routine == kStartGoal) {
      gx = static_cast<int>(rng.below(static_cast<uint32_t>(spec_.width)));
      gy = static_cast<int>(rng.below(static_cast<uint32_t>(spec_.height)));
    }
    int x, y;
    do {
      x = static_cast<int>(rng.below(static_cast<uint32_t>(spec_.width)));
      y = static_cast<int>(rng.below(static_cast<uint32_t>(spec_.height)));
    } while (x == gx && y == gy);
    p.v[0] = x;
    p.v[1] = y;
    p.v[2] = gx;
    p.v[3] = gy;
    return p;
  }

  std::vector<sbb::Point> evaluation_set(sbb::PointSet which, int count,
                                         uint64_t seed) const override {
    sbb::Rng rng(seed, which == sbb::PointSet::validation ? 1 : 2);
    std::vector<sbb::Point> out;
    for (int i = 0; i < count; ++i) {
      sbb::Point p = sample_point(kStart, rng);
      p.id = i;
      out.push_back(p);
    }
    return out;
  }

  sbb::Mode evaluation_mode() const override { return {kStart, 0}; }
  // reset ignores the context; finish only adds to it (sbb/environment.h).
  bool reset_reads_context() const override { return false; }
  sbb::ChampionRule champion_rule() const override { return sbb::ChampionRule::most_solved; }
  std::unique_ptr<sbb::Episode> make_episode() const override {
    return std::make_unique<CorridorEpisode>(spec_);
  }
  std::string world_text() const override { return ""; }
  std::string world_name() const override { return "corridor"; }

 private:
  CorridorSpec spec_;
};

bool recognizes(const std::filesystem::path&) { return false; }

std::unique_ptr<sbb::Task> make_task(sbb::ConfigTable& t, const sbb::Config&) {
  CorridorSpec s;
  s.width = static_cast<int>(t.integer("width", s.width, 2, 1000));
  s.height = static_cast<int>(t.integer("height", s.height, 2, 1000));
  s.max_steps = static_cast<int>(t.integer("max_steps", s.max_steps, 1, 1000000));
  return make_corridor_task(s);
}

[[noreturn]] void no_world() {
  throw std::runtime_error("the corridor domain has no world files (its grid is set by "
                           "[domain] width, height and max_steps)");
}
void check_world(const std::filesystem::path&, std::ostream&, std::ostream&) { no_world(); }
void draw_world(const std::filesystem::path&, const std::filesystem::path&,
                const physics::Trajectory*) {
  no_world();
}
void step(const physics::StepOptions&, std::ostream&, std::ostream&) { no_world(); }

}  // namespace

std::unique_ptr<sbb::Task> make_corridor_task(const CorridorSpec& spec) {
  return std::make_unique<CorridorTask>(spec);
}

physics::Domain domain() {
  return {"corridor", "grid walk to a goal cell (for tests and examples)", recognizes,
          make_task, check_world, draw_world, step};
}

}  // namespace corridor
