// physics/pinball/pinball_task.h: the pinball task behind the environment
// adaptor (sbb/environment.h): thesis Section 4.1. Owns the state the
// learner sees, the five atomic actions, the point routines of 4.1.4 (start
// only; start and exit pairs), the evaluation budget of Eq. 4.1 and the
// fixed validation and test sets. docs/pinball.md documents every choice.
//
//   auto maze = worlds::load_maze("data/worlds/pinball_hard.maze").maze;
//   pinball::TaskOptions o;                 // box2d, raw state, maze exit
//   std::unique_ptr<sbb::Task> task = pinball::make_pinball_task(maze, o);
//
// Point layout (Task::point_names()): v = {x, y, exit_x, exit_y}: the start
// of the ball (velocity 0) and the exit's centre; the exit's radius is the
// maze target's. Observation: {x, y, xdot, ydot} (raw, thesis Table 4.1) or
// the original's {x, y, (xdot+1)/2, (ydot+1)/2}.
#pragma once

#include <memory>
#include <optional>

#include "physics/pinball/box2d_plant.h"
#include "physics/pinball/pinball_constants.h"
#include "physics/pinball/plant.h"
#include "base/config.h"
#include "sbb/environment.h"
#include "worlds/maze.h"

namespace pinball {

// The state the learner sees.
enum class Observation {
  raw,       // {x, y, xdot, ydot} as the thesis lists them (Table 4.1)
  original,  // {x, y, (xdot+1)/2, (ydot+1)/2}, the original's descriptor
};

// Indices into Task::point_routines(), reward_modes(), end_reasons().
enum PointRoutine : int {
  kRoutineStart = 0,      // "start": uniform valid start, the global exit
  kRoutineStartExit = 1,  // "start_exit": uniform valid start and exit (goal diversity)
  kRoutineMazeStart = 2,  // "maze_start": one of the maze file's starts, the global exit
};
enum RewardMode : int { kRewardBudget = 0 };  // "budget": Eq. 4.1
enum EndReason : int { kEndExit = 0, kEndBudget = 1 };  // "exit", "budget"

// Options of the task; each is a [domain] key of the same name (see
// read_task_options and docs/pinball.md).
struct TaskOptions {
  PlantKind plant = PlantKind::box2d;      // plant = "box2d" | "reference"
  Box2dOptions box2d;                      // box2d_world_steps = 1
  Observation observation = Observation::raw;  // observation = "raw" | "original"
  // exit = [x, y]: the global exit's centre instead of the maze target's
  // (thesis 5.2.5, the alternate goal); its radius stays the maze's.
  std::optional<worlds::Vec2> exit;
  double tau = kTau;                 // tau of Eq. 4.1, > 0
  double first_budget = kFirstBudget;  // tau-hat(h, 0), in (0, tau]
  // Budget of validation and test episodes (no host context), in (0, tau]:
  // fixed, so that those episodes are independent of each other.
  double eval_budget = kTau;
};

// Builds the task on `maze` (non-null). Throws std::invalid_argument if the
// options do not fit the maze (an exit outside the square or inside an
// obstacle, budgets out of range, a maze with no room for a start).
std::unique_ptr<sbb::Task> make_pinball_task(std::shared_ptr<const worlds::Maze> maze,
                                             const TaskOptions& options = {});

// Reads the options from an experiment's [domain] table (every key above;
// "world" and "name" are the caller's), with ranges; errors name the key.
TaskOptions read_task_options(sbb::ConfigTable& domain);

// --- Eq. 4.1 (thesis 4.1.5), exposed for the tests ------------------------

// The budget tau-hat of an episode: `first_budget` for a host's first
// training episode, tau + (mean of its earlier raw returns g) afterwards;
// `eval_budget` when there is no context (validation, test).
double episode_budget(const sbb::HostContext* ctx, double tau, double first_budget,
                      double eval_budget);

// G(h, p) of Eq. 4.1: 1 + g / tau if the exit was reached, else 0. `g` is
// the raw return without the goal step (<= 0, see docs/pinball.md).
double episodic_reward(bool reached, double g, double tau);

// --- Point validity (thesis 4.1.4), exposed for the tests -------------------

// A valid start: in the unit square, the ball clear of every obstacle, the
// centre not inside `goal` (the global exit).
bool valid_start(const worlds::Maze& maze, const worlds::Circle& goal, worlds::Vec2 p);

// A valid exit for `start` (goal diversity): valid as a start, its circle
// (radius goal.radius) not overlapping `goal` and not touching the ball at
// `start`.
bool valid_exit(const worlds::Maze& maze, const worlds::Circle& goal, worlds::Vec2 start,
                worlds::Vec2 exit);

}  // namespace pinball
