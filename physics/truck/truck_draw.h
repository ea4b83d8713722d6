// physics/truck/truck_draw.h: `sbb world draw` for truck worlds: the start
// field, the walls, the dock (the y-axis and the solved square round the
// origin), a metre grid, and optionally a trajectory of raw states drawn as
// the path of the rear of the semi, coloured by label, with the truck's
// outline at the start, every 25 states and at the end, and a legend.
#pragma once

#include <filesystem>

#include "physics/registry.h"
#include "worlds/truck_world.h"

namespace truck {

// Writes the drawing to `out`: PNG if it ends in ".png", SVG if ".svg".
// `trajectory` may be null; its states are raw states {x, y, theta_c,
// theta_s}, its labels (one per state, -1 = none) index label_names. Throws
// std::runtime_error on another extension, a malformed trajectory or a
// cairo error.
void draw_truck_world(const worlds::TruckWorld& world, const std::filesystem::path& out,
                      const physics::Trajectory* trajectory);

}  // namespace truck
