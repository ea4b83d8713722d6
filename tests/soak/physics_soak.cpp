// tests/soak/physics_soak.cpp: the physics soak (docs/reliability.md, "Physics
// soak"). Random actions from random valid starts, for many steps, on every
// shipped world and plant, checking after every step what must always hold:
//
//   pinball  every state value finite; the ball's centre in the unit square;
//            the ball never left inside an obstacle deeper than the plant's
//            tolerance (below); episodes restart at the target or after
//            kPinballEpisodeSteps steps.
//   truck    every observation finite; every episode ends by one of its
//            rules (jackknife, wall, y-axis, time) within max_steps steps.
//
// Depth of a ball in an obstacle: for the obstacle whose boundary is
// nearest, r - distance (centre outside) or r + distance (centre inside);
// 0 when clear. Tolerances, as fractions of the ball radius r:
//   reference  sqrt(2) / kSubSteps: the longest sub-step move (|v| <= sqrt(2)
//              after the clip), by which the original's move-then-test rule
//              may overlap an edge before it reflects;
//   box2d      kBox2dMaxOverlap (0.05): the plant redoes any world step that
//              ends deeper, in shorter steps. Box2D's linear slop (0.005 m =
//              0.005 r at kBox2dBallMeters = 1 m) is the floor.
// The figures (steps, episodes, deepest overlap, ends by rule) are printed;
// the exit status is 1 if any check failed.
//
//   physics_soak [--pinball-steps N] [--kinematic-steps N] [--dynamic-steps N]
//                [--seed S]
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "physics/pinball/box2d_plant.h"
#include "physics/pinball/pinball_constants.h"
#include "physics/pinball/reference_plant.h"
#include "physics/truck/truck_rules.h"
#include "physics/truck/truck_task.h"
#include "base/rng.h"
#include "worlds/maze.h"
#include "worlds/truck_world.h"

namespace {

constexpr int64_t kPinballEpisodeSteps = 5000;  // a restart from a new start

struct Options {
  int64_t pinball_steps = 10'000'000;
  int64_t kinematic_steps = 10'000'000;
  int64_t dynamic_steps = 1'000'000;
  uint64_t seed = 1;
};

// How deep a ball of radius r centred at p overlaps the maze's obstacles.
double overlap_depth(const worlds::Maze& maze, worlds::Vec2 p) {
  const double r = maze.ball_radius;
  double depth = 0.0;
  for (const worlds::Polygon& poly : maze.polygons) {
    if (p.x < poly.lo.x - r || p.x > poly.hi.x + r || p.y < poly.lo.y - r || p.y > poly.hi.y + r)
      continue;
    const double d = worlds::distance_to_boundary(poly, p);
    const double here = worlds::inside_polygon(poly, p) ? r + d : r - d;
    depth = std::max(depth, here);
  }
  return depth;
}

// A uniformly drawn start where the ball is clear of every obstacle and
// outside the target.
worlds::Vec2 random_start(const worlds::Maze& maze, sbb::Rng& rng) {
  for (;;) {
    worlds::Vec2 p{rng.uniform(), rng.uniform()};
    const double dx = p.x - maze.target.centre.x, dy = p.y - maze.target.centre.y;
    if (std::sqrt(dx * dx + dy * dy) < maze.target.radius + maze.ball_radius) continue;
    if (worlds::ball_clear_of_obstacles(maze, p, maze.ball_radius)) return p;
  }
}

struct PinballFigures {
  int64_t steps = 0, episodes = 0, goals = 0;
  int64_t non_finite = 0, outside = 0, too_deep = 0;
  double deepest = 0.0;  // fraction of r
};

template <class Plant>
PinballFigures soak_pinball(const worlds::Maze& maze, Plant& plant, int64_t steps, double tol,
                            sbb::Rng& rng) {
  PinballFigures f;
  const double r = maze.ball_radius;
  int64_t in_episode = kPinballEpisodeSteps;  // forces a start first
  for (; f.steps < steps; ++f.steps) {
    if (in_episode == kPinballEpisodeSteps) {
      worlds::Vec2 s = random_start(maze, rng);
      plant.reset({s.x, s.y, 0.0, 0.0});
      in_episode = 0;
      ++f.episodes;
    }
    pinball::StepResult res = plant.step(static_cast<int>(rng.below(5)), maze.target);
    ++in_episode;
    const pinball::BallState& b = plant.state();
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.xdot) ||
        !std::isfinite(b.ydot)) {
      if (f.non_finite++ == 0)
        std::printf("  step %lld: non-finite state\n", static_cast<long long>(f.steps));
      in_episode = kPinballEpisodeSteps;
      continue;
    }
    if (b.x < 0.0 || b.x > 1.0 || b.y < 0.0 || b.y > 1.0) {
      if (f.outside++ == 0)
        std::printf("  step %lld: ball at (%.17g, %.17g), outside the unit square\n",
                    static_cast<long long>(f.steps), b.x, b.y);
    }
    const double depth = overlap_depth(maze, {b.x, b.y}) / r;
    f.deepest = std::max(f.deepest, depth);
    if (depth > tol && f.too_deep++ == 0)
      std::printf("  step %lld: ball at (%.17g, %.17g) overlaps an obstacle by %.3g r (> %.3g r)\n",
                  static_cast<long long>(f.steps), b.x, b.y, depth, tol);
    if (res.terminal) {
      ++f.goals;
      in_episode = kPinballEpisodeSteps;
    }
  }
  return f;
}

bool report_pinball(const char* maze, const char* plant, double tol, const PinballFigures& f) {
  std::printf("pinball %-22s %-9s steps %lld episodes %lld goals %lld deepest %.4f r (tol %.4f r) "
              "non-finite %lld outside %lld too-deep %lld\n",
              maze, plant, static_cast<long long>(f.steps), static_cast<long long>(f.episodes),
              static_cast<long long>(f.goals), f.deepest, tol, static_cast<long long>(f.non_finite),
              static_cast<long long>(f.outside), static_cast<long long>(f.too_deep));
  std::fflush(stdout);
  return f.non_finite == 0 && f.outside == 0 && f.too_deep == 0;
}

struct TruckFigures {
  int64_t steps = 0, episodes = 0, non_finite = 0, no_rule = 0, overlong = 0;
  int64_t ends[truck::kNumEndReasons] = {};
};

TruckFigures soak_truck(const sbb::Task& task, int max_steps, int64_t steps, sbb::Rng& rng) {
  TruckFigures f;
  std::unique_ptr<sbb::Episode> ep = task.make_episode();
  const int n_actions = task.num_actions();
  while (f.steps < steps) {
    ep->reset(task.sample_point(truck::kStartRoutine, rng), task.evaluation_mode(), nullptr);
    ++f.episodes;
    int64_t len = 0;
    bool ended = false;
    while (!ended) {
      sbb::Step st = ep->step(static_cast<int>(rng.below(static_cast<uint32_t>(n_actions))));
      ++len;
      ++f.steps;
      for (double v : ep->observation())
        if (!std::isfinite(v)) ++f.non_finite;
      ended = st.terminated || st.truncated;
      if (!ended && len > max_steps) {
        ++f.overlong;
        break;
      }
    }
    sbb::Outcome out = ep->finish(nullptr);
    if (ended && out.reason >= 0 && out.reason < truck::kUnfinished)
      ++f.ends[out.reason];
    else
      ++f.no_rule;
  }
  return f;
}

bool report_truck(const char* world, const char* plant, const TruckFigures& f) {
  std::printf("truck   %-22s %-9s steps %lld episodes %lld ends:", world, plant,
              static_cast<long long>(f.steps), static_cast<long long>(f.episodes));
  for (int k = 0; k < truck::kUnfinished; ++k)
    std::printf(" %s %lld", truck::kEndReasonNames[k], static_cast<long long>(f.ends[k]));
  std::printf(" | non-finite %lld no-rule %lld overlong %lld\n",
              static_cast<long long>(f.non_finite), static_cast<long long>(f.no_rule),
              static_cast<long long>(f.overlong));
  std::fflush(stdout);
  return f.non_finite == 0 && f.no_rule == 0 && f.overlong == 0;
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    auto value = [&]() -> int64_t {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s: expected a number after it\n", argv[i]);
        std::exit(2);
      }
      return std::strtoll(argv[++i], nullptr, 10);
    };
    if (!std::strcmp(argv[i], "--pinball-steps")) o.pinball_steps = value();
    else if (!std::strcmp(argv[i], "--kinematic-steps")) o.kinematic_steps = value();
    else if (!std::strcmp(argv[i], "--dynamic-steps")) o.dynamic_steps = value();
    else if (!std::strcmp(argv[i], "--seed")) o.seed = static_cast<uint64_t>(value());
    else {
      std::fprintf(stderr,
                   "usage: physics_soak [--pinball-steps N] [--kinematic-steps N] "
                   "[--dynamic-steps N] [--seed S]\n");
      std::exit(2);
    }
  }
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  const std::string data = std::string(SBB_SOURCE_DIR) + "/data/worlds/";
  bool ok = true;
  uint64_t stream = 0;

  const double ref_tol = std::sqrt(2.0) / pinball::kSubSteps;
  const double box2d_tol = pinball::kBox2dMaxOverlap;
  for (const char* name : {"pinball_simple.maze", "pinball_hard.maze", "pinball_pockets.maze"}) {
    worlds::LoadedMaze loaded = worlds::load_maze(data + name);
    const worlds::Maze& maze = *loaded.maze;
    {
      sbb::Rng rng(o.seed, ++stream);
      pinball::ReferencePlant plant(maze);
      ok &= report_pinball(name, "reference", ref_tol,
                           soak_pinball(maze, plant, o.pinball_steps, ref_tol, rng));
    }
    {
      sbb::Rng rng(o.seed, ++stream);
      pinball::Box2dPlant plant(maze);
      ok &= report_pinball(name, "box2d", box2d_tol,
                           soak_pinball(maze, plant, o.pinball_steps, box2d_tol, rng));
    }
  }

  for (const char* name : {"thesis.truck", "two_walls.truck"}) {
    worlds::LoadedTruckWorld loaded = worlds::load_truck_world(data + name);
    for (truck::Plant plant : {truck::Plant::kinematic, truck::Plant::dynamic}) {
      truck::TaskOptions opt;
      opt.plant = plant;
      std::unique_ptr<sbb::Task> task = truck::make_truck_task(loaded.world, opt);
      const bool kin = plant == truck::Plant::kinematic;
      sbb::Rng rng(o.seed, ++stream);
      ok &= report_truck(name, kin ? "kinematic" : "dynamic",
                         soak_truck(*task, loaded.world->max_steps,
                                    kin ? o.kinematic_steps : o.dynamic_steps, rng));
    }
  }
  std::printf("%s\n", ok ? "soak: every check held" : "soak: FAILED");
  return ok ? 0 : 1;
}
