// physics/pinball/step_csv.h: `sbb step` for pinball: replays a list of
// atomic actions from a start on either plant and prints the episode as
// CSV, the stable format for comparing with other Pinball implementations
// (docs/pinball.md, "sbb step"):
//
//   step,action,x,y,xdot,ydot,reward,terminal
//   0,-1,0.55,0.06,0,0,0,0           <- the start
//   1,2,0.547,...                    <- the state after each action
//
// Values are printed in the shortest form that parses back to the same
// double (base/format.h); velocities are raw (not normalised). The output
// stops at the terminal step.
#pragma once

#include <iosfwd>
#include <span>

#include "physics/pinball/plant.h"
#include "worlds/maze.h"

namespace pinball {

// Places the ball exactly at `start` (velocity 0) on `plant`, runs
// `actions` (each 0..4) towards the maze's target and writes the CSV to
// `out`; warnings (a start overlapping an obstacle, outside the square or
// inside the target; actions left after the terminal step) go to `err`.
// Throws std::invalid_argument for an action outside 0..4 (before printing).
void write_step_csv(const worlds::Maze& maze, PlantKind plant, worlds::Vec2 start,
                    std::span<const int> actions, std::ostream& out, std::ostream& err);

}  // namespace pinball
