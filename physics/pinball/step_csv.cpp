// physics/pinball/step_csv.cpp: the `sbb step` CSV (see step_csv.h).
#include "physics/pinball/step_csv.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <ostream>
#include <stdexcept>
#include <string>

#include "physics/pinball/box2d_plant.h"
#include "physics/pinball/pinball_constants.h"
#include "physics/pinball/reference_plant.h"
#include "base/format.h"

namespace pinball {
namespace {

std::string g17(double v) { return sbb::format_number(v); }

void row(std::ostream& out, int step, int action, const BallState& b, double reward,
         bool terminal) {
  out << step << ',' << action << ',' << g17(b.x) << ',' << g17(b.y) << ',' << g17(b.xdot) << ','
      << g17(b.ydot) << ',' << g17(reward) << ',' << (terminal ? 1 : 0) << '\n';
}

template <class Plant>
void run(Plant& plant, const worlds::Maze& maze, worlds::Vec2 start,
         std::span<const int> actions, std::ostream& out, std::ostream& err) {
  BallState s{start.x, start.y, 0.0, 0.0};
  plant.reset(s);
  out << "step,action,x,y,xdot,ydot,reward,terminal\n";
  row(out, 0, -1, s, 0.0, false);
  for (size_t i = 0; i < actions.size(); ++i) {
    StepResult r = plant.step(actions[i], maze.target);
    row(out, static_cast<int>(i) + 1, actions[i], plant.state(), r.reward, r.terminal);
    if (r.terminal) {
      if (i + 1 < actions.size())
        err << "warning: the ball reached the target at step " << i + 1 << "; the remaining "
            << actions.size() - i - 1 << " action(s) were not run\n";
      return;
    }
  }
}

}  // namespace

void write_step_csv(const worlds::Maze& maze, PlantKind plant, worlds::Vec2 start,
                    std::span<const int> actions, std::ostream& out, std::ostream& err) {
  for (size_t i = 0; i < actions.size(); ++i)
    if (actions[i] < 0 || actions[i] >= kNumActions)
      throw std::invalid_argument("action " + std::to_string(i + 1) + " is " +
                                  std::to_string(actions[i]) +
                                  "; expected 0 (+x), 1 (+y), 2 (-x), 3 (-y) or 4 (none)");

  // Warn, but obey: users compare odd starts with other implementations.
  const std::string where = "warning: the start (" + sbb::format_number(start.x) + ", " +
                            sbb::format_number(start.y) + ")";
  if (!(start.x >= 0.0 && start.x <= 1.0 && start.y >= 0.0 && start.y <= 1.0))
    err << where << " lies outside the unit square; the bounds net moves it after the first "
        << "action\n";
  if (worlds::polygon_containing(maze, start) >= 0)
    err << where << " is inside an obstacle\n";
  else if (!worlds::ball_clear_of_obstacles(maze, start, maze.ball_radius))
    err << where << ": the ball (radius " << sbb::format_number(maze.ball_radius)
        << ") overlaps an obstacle"
        << (plant == PlantKind::box2d ? " (Box2D will push it out; the reference plant does not)"
                                      : "")
        << "\n";
  double dx = start.x - maze.target.centre.x, dy = start.y - maze.target.centre.y;
  if (std::sqrt(dx * dx + dy * dy) < maze.target.radius)
    err << where << " is inside the target; the first action ends the episode\n";

  if (plant == PlantKind::reference) {
    ReferencePlant p(maze);
    run(p, maze, start, actions, out, err);
  } else {
    auto p = std::make_unique<Box2dPlant>(maze);
    run(*p, maze, start, actions, out, err);
  }
}

}  // namespace pinball
