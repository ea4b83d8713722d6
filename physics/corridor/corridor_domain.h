// physics/corridor/corridor_domain.h: "corridor", a grid world with a known
// optimum for testing the learner (tests and examples only).
//
// The agent walks on a W x H grid of cells towards a goal cell. Actions:
// 0 = +x, 1 = -x, 2 = +y, 3 = -y (a move off the grid stays put).
// Observation: {x, y, gx - x, gy - y}. An episode ends on the goal
// (terminated) or after max_steps moves (truncated). G = d / steps when the
// goal is reached, d being the Manhattan distance from the start (so G = 1
// exactly on a shortest path), else 0. Point routines: "start" (goal at the
// grid's centre) and "start_goal" (goal drawn too, goal diversity). Reward
// mode: "efficiency". Champion: most solved.
#pragma once

#include <memory>

#include "physics/registry.h"
#include "sbb/environment.h"

namespace corridor {

// Task constants (defaults are the [domain] defaults).
struct CorridorSpec {
  int width = 9;        // cells, >= 2
  int height = 9;       // cells, >= 2
  int max_steps = 40;   // moves before truncation, >= 1
};

std::unique_ptr<sbb::Task> make_corridor_task(const CorridorSpec& spec);

physics::Domain domain();

}  // namespace corridor
