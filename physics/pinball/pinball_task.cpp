// physics/pinball/pinball_task.cpp: the pinball Task and its Episode over
// either plant (see pinball_task.h).
#include "physics/pinball/pinball_task.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "physics/pinball/reference_plant.h"
#include "base/format.h"

namespace pinball {
namespace {

double distance(worlds::Vec2 a, worlds::Vec2 b) {
  double dx = a.x - b.x, dy = a.y - b.y;
  return std::sqrt(dx * dx + dy * dy);
}

// One episode on a plant (ReferencePlant or Box2dPlant): the budget of
// Eq. 4.1, the observation, the outcome. No allocation in step().
template <class Plant>
class PinballEpisode final : public sbb::Episode {
 public:
  PinballEpisode(std::shared_ptr<const worlds::Maze> maze, const TaskOptions& options,
                 Plant plant)
      : maze_(std::move(maze)), options_(options), plant_(std::move(plant)) {}

  void reset(const sbb::Point& point, sbb::Mode, const sbb::HostContext* ctx) override {
    exit_ = {{point.v[2], point.v[3]}, maze_->target.radius};
    plant_.reset({point.v[0], point.v[1], 0.0, 0.0});
    budget_ = episode_budget(ctx, options_.tau, options_.first_budget, options_.eval_budget);
    g_ = 0.0;
    raw_return_ = 0.0;
    steps_ = 0;
    reached_ = false;
    update();
  }

  std::span<const double> observation() const override { return obs_; }
  std::span<const double> raw_state() const override { return raw_; }

  sbb::Step step(int action) override {
    StepResult r = plant_.step(action, exit_);
    ++steps_;
    raw_return_ += r.reward;
    update();
    if (r.terminal) {
      // The goal step's +10,000 is tau itself, not part of g; the goal step
      // costs nothing (as in the original, which returns the goal reward
      // instead of the action's cost).
      reached_ = true;
      return {r.reward, true, false};
    }
    g_ += r.reward;
    return {r.reward, false, budget_ + g_ <= 0.0};
  }

  sbb::Outcome finish(sbb::HostContext* ctx) override {
    sbb::Outcome o;
    o.G = episodic_reward(reached_, g_, options_.tau);
    o.solved = reached_;
    o.steps = steps_;
    o.raw_return = raw_return_;
    o.reason = reached_ ? kEndExit : kEndBudget;
    if (ctx) {
      ctx->episodes += 1;
      ctx->sum_return += g_;
    }
    return o;
  }

 private:
  void update() {
    const BallState& b = plant_.state();
    raw_[0] = b.x;
    raw_[1] = b.y;
    raw_[2] = b.xdot;
    raw_[3] = b.ydot;
    obs_[0] = b.x;
    obs_[1] = b.y;
    if (options_.observation == Observation::original) {
      obs_[2] = (b.xdot + 1.0) / 2.0;
      obs_[3] = (b.ydot + 1.0) / 2.0;
    } else {
      obs_[2] = b.xdot;
      obs_[3] = b.ydot;
    }
  }

  std::shared_ptr<const worlds::Maze> maze_;  // keeps the plant's maze alive
  TaskOptions options_;
  Plant plant_;
  worlds::Circle exit_;
  double budget_ = 0.0;
  double g_ = 0.0;           // raw return without the goal step (<= 0)
  double raw_return_ = 0.0;  // sum of the plant's rewards
  int32_t steps_ = 0;
  bool reached_ = false;
  double obs_[4] = {};
  double raw_[4] = {};
};

class PinballTask final : public sbb::Task {
 public:
  PinballTask(std::shared_ptr<const worlds::Maze> maze, const TaskOptions& options)
      : maze_(std::move(maze)), options_(options) {
    if (!maze_) throw std::invalid_argument("pinball: no maze");
    const worlds::Maze& m = *maze_;
    if (!(options_.tau > 0.0 && std::isfinite(options_.tau)))
      throw std::invalid_argument("pinball: tau must be > 0");
    if (!(options_.first_budget > 0.0 && options_.first_budget <= options_.tau))
      throw std::invalid_argument("pinball: first_budget must be in (0, tau]");
    if (!(options_.eval_budget > 0.0 && options_.eval_budget <= options_.tau))
      throw std::invalid_argument("pinball: eval_budget must be in (0, tau]");
    goal_ = m.target;
    if (options_.exit) {
      worlds::Vec2 e = *options_.exit;
      if (!(e.x >= 0.0 && e.x <= 1.0 && e.y >= 0.0 && e.y <= 1.0))
        throw std::invalid_argument("pinball: the exit must lie in the unit square");
      if (worlds::polygon_containing(m, e) >= 0)
        throw std::invalid_argument("pinball: the exit (" + sbb::format_number(e.x) + ", " +
                                    sbb::format_number(e.y) + ") is inside an obstacle of " +
                                    m.file_name);
      goal_.centre = e;
    }
    for (worlds::Vec2 s : m.starts)
      if (distance(s, goal_.centre) >= goal_.radius) maze_starts_.push_back(s);
    // A maze with (almost) no free room is reported now, not when sampling.
    sbb::Rng probe(1, 1);
    sample_start(probe);
  }

  std::string_view domain() const override { return "pinball"; }
  int state_dim() const override { return 4; }
  std::vector<std::string> state_names() const override {
    if (options_.observation == Observation::original)
      return {"x", "y", "(xdot+1)/2", "(ydot+1)/2"};
    return {"x", "y", "xdot", "ydot"};
  }
  std::vector<std::string> raw_state_names() const override {
    return {"x", "y", "xdot", "ydot"};
  }
  bool observation_is_raw_state() const override { return options_.observation == Observation::raw; }
  int num_actions() const override { return kNumActions; }
  std::vector<std::string> action_names() const override {
    return {"+x", "+y", "-x", "-y", "none"};
  }
  std::vector<std::string> point_names() const override {
    return {"x", "y", "exit_x", "exit_y"};
  }
  std::vector<std::string> point_routines() const override {
    return {"start", "start_exit", "maze_start"};
  }
  std::vector<std::string> reward_modes() const override { return {"budget"}; }
  std::vector<std::string> end_reasons() const override { return {"exit", "budget"}; }

  sbb::Point sample_point(int routine, sbb::Rng& rng) const override {
    sbb::Point p;
    switch (routine) {
      case kRoutineStart: {
        worlds::Vec2 s = sample_start(rng);
        p.v = {s.x, s.y, goal_.centre.x, goal_.centre.y};
        return p;
      }
      case kRoutineStartExit: {
        // Start and exit drawn together and rejected together, so that the
        // pairs are uniform over the valid pairs (thesis 4.1.4, steps 1-3).
        for (int i = 0; i < kMaxSamplingAttempts; ++i) {
          worlds::Vec2 s = uniform(rng), e = uniform(rng);
          if (valid_start(*maze_, goal_, s) && valid_exit(*maze_, goal_, s, e)) {
            p.v = {s.x, s.y, e.x, e.y};
            return p;
          }
        }
        throw std::runtime_error(no_room("a start and exit pair"));
      }
      case kRoutineMazeStart: {
        if (maze_starts_.empty())
          throw std::runtime_error(maze_->file_name +
                                   ": point routine \"maze_start\" needs a start line whose "
                                   "starts lie outside the exit");
        worlds::Vec2 s = maze_starts_[rng.below(static_cast<uint32_t>(maze_starts_.size()))];
        p.v = {s.x, s.y, goal_.centre.x, goal_.centre.y};
        return p;
      }
      default:
        throw std::invalid_argument("pinball: unknown point routine " + std::to_string(routine));
    }
  }

  std::vector<sbb::Point> evaluation_set(sbb::PointSet which, int count,
                                         uint64_t seed) const override {
    // One generator per set, seeded from the seed and the set, so the two
    // sets differ and each is fixed by the seed alone.
    const uint64_t tag = which == sbb::PointSet::validation ? 1 : 2;
    sbb::Rng rng(sbb::derive_seed(seed, tag), tag);
    std::vector<sbb::Point> out;
    out.reserve(static_cast<size_t>(count > 0 ? count : 0));
    for (int i = 0; i < count; ++i) {
      sbb::Point p = sample_point(kRoutineStart, rng);
      p.id = i;
      out.push_back(p);
    }
    return out;
  }

  // Transfer to this maze: the start must be valid here; the exit is this
  // maze's global exit, as in this task's own evaluation sets.
  std::optional<sbb::Point> carry_evaluation_point(const sbb::Point& p,
                                                   std::string* why) const override {
    if (!valid_start(*maze_, goal_, {p.v[0], p.v[1]})) {
      if (why)
        *why = "not a valid start on " + maze_->file_name +
               " (the ball must lie in the unit square, clear of every obstacle, outside the exit)";
      return std::nullopt;
    }
    sbb::Point q = p;
    q.v[2] = goal_.centre.x;
    q.v[3] = goal_.centre.y;
    return q;
  }

  sbb::Mode evaluation_mode() const override { return {kRoutineStart, kRewardBudget}; }
  sbb::ChampionRule champion_rule() const override { return sbb::ChampionRule::most_solved; }

  std::unique_ptr<sbb::Episode> make_episode() const override {
    if (options_.plant == PlantKind::reference)
      return std::make_unique<PinballEpisode<ReferencePlant>>(maze_, options_,
                                                              ReferencePlant(*maze_));
    return std::make_unique<PinballEpisode<Box2dHolder>>(maze_, options_,
                                                         Box2dHolder(*maze_, options_.box2d));
  }

  std::string world_text() const override { return maze_->source_text; }
  std::string world_name() const override { return maze_->file_name; }
  std::string engines() const override { return box2d_version(); }
  std::string engine_plant() const override {
    return options_.plant == PlantKind::box2d ? "box2d (" + box2d_version() + ")" : std::string();
  }
  double typical_episode_steps() const override { return kTypicalEpisodeSteps; }

 private:
  // Box2dPlant is not movable (it owns a b2World); the episode holds it
  // through this thin owner.
  class Box2dHolder {
   public:
    Box2dHolder(const worlds::Maze& maze, const Box2dOptions& o)
        : plant_(std::make_unique<Box2dPlant>(maze, o)) {}
    void reset(const BallState& s) { plant_->reset(s); }
    StepResult step(int action, const worlds::Circle& exit) { return plant_->step(action, exit); }
    const BallState& state() const { return plant_->state(); }

   private:
    std::unique_ptr<Box2dPlant> plant_;
  };

  static worlds::Vec2 uniform(sbb::Rng& rng) {
    double x = rng.uniform();
    double y = rng.uniform();
    return {x, y};
  }

  worlds::Vec2 sample_start(sbb::Rng& rng) const {
    for (int i = 0; i < kMaxSamplingAttempts; ++i) {
      worlds::Vec2 s = uniform(rng);
      if (valid_start(*maze_, goal_, s)) return s;
    }
    throw std::runtime_error(no_room("a start"));
  }

  std::string no_room(const std::string& what) const {
    return maze_->file_name + ": found no valid " + what + " in " +
           std::to_string(kMaxSamplingAttempts) +
           " uniform draws; the maze leaves (almost) no room for the ball";
  }

  std::shared_ptr<const worlds::Maze> maze_;
  TaskOptions options_;
  worlds::Circle goal_;                    // the global exit
  std::vector<worlds::Vec2> maze_starts_;  // the file's starts outside the exit
};

}  // namespace

double episode_budget(const sbb::HostContext* ctx, double tau, double first_budget,
                      double eval_budget) {
  if (!ctx) return eval_budget;
  if (ctx->episodes <= 0) return first_budget;
  return tau + ctx->sum_return / static_cast<double>(ctx->episodes);
}

double episodic_reward(bool reached, double g, double tau) {
  return reached ? 1.0 + g / tau : 0.0;
}

bool valid_start(const worlds::Maze& maze, const worlds::Circle& goal, worlds::Vec2 p) {
  if (!(p.x >= 0.0 && p.x <= 1.0 && p.y >= 0.0 && p.y <= 1.0)) return false;
  if (distance(p, goal.centre) < goal.radius) return false;
  return worlds::ball_clear_of_obstacles(maze, p, maze.ball_radius);
}

bool valid_exit(const worlds::Maze& maze, const worlds::Circle& goal, worlds::Vec2 start,
                worlds::Vec2 exit) {
  if (!(exit.x >= 0.0 && exit.x <= 1.0 && exit.y >= 0.0 && exit.y <= 1.0)) return false;
  if (!worlds::ball_clear_of_obstacles(maze, exit, maze.ball_radius)) return false;
  if (distance(exit, goal.centre) < 2.0 * goal.radius) return false;       // overlaps the goal
  if (distance(exit, start) <= goal.radius + maze.ball_radius) return false;  // touches the ball
  return true;
}

std::unique_ptr<sbb::Task> make_pinball_task(std::shared_ptr<const worlds::Maze> maze,
                                             const TaskOptions& options) {
  return std::make_unique<PinballTask>(std::move(maze), options);
}

TaskOptions read_task_options(sbb::ConfigTable& d) {
  TaskOptions o;
  o.plant = plant_from_name(d.choice("plant", "box2d", plant_names()));
  o.box2d.world_steps =
      static_cast<int>(d.integer("box2d_world_steps", o.box2d.world_steps, 1, kSubSteps));
  if (!valid_world_steps(o.box2d.world_steps))
    d.fail("box2d_world_steps", "expected a divisor of 20 (1, 2, 4, 5, 10 or 20)");
  o.observation = d.choice("observation", "raw", {"raw", "original"}) == "original"
                      ? Observation::original
                      : Observation::raw;
  if (d.has("exit")) {
    std::vector<double> e = d.numbers("exit", {}, 2);
    if (!(e[0] >= 0.0 && e[0] <= 1.0 && e[1] >= 0.0 && e[1] <= 1.0))
      d.fail("exit", "expected [x, y] in the unit square");
    o.exit = worlds::Vec2{e[0], e[1]};
  }
  o.tau = d.number("tau", kTau, 1.0, 1e12);
  o.first_budget = d.number("first_budget", kFirstBudget, 1.0, o.tau);
  o.eval_budget = d.number("eval_budget", o.tau, 1.0, o.tau);
  return o;
}

}  // namespace pinball
