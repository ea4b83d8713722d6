// physics/truck/truck_domain.h: the truck domain's registry entry
// (physics/registry.h): .truck worlds, make_task from the [domain] table,
// `sbb world check`, `sbb world draw` and `sbb step`.
//
// [domain] keys (docs/truck.md): world (required), plant = "kinematic" |
// "dynamic", full_outline, spatiotemporal_theta_deg, and the dynamic
// plant's dynamic_speed, dynamic_substeps, dynamic_solver_iterations,
// dynamic_cornering, dynamic_friction, dynamic_cab_mass, dynamic_semi_mass,
// dynamic_geometry = "matched" | "literal".
//
// `sbb step` CSV: header step,action,x,y,theta_c,theta_s,reward,terminal,
// reason; the start row first (step 0, action -1, reward 0); angles wrapped
// to (-pi, pi]; numbers in the shortest form that parses back exactly (base/format.h); reward is 0 on
// every row but the last, which holds G under the standard reward (Eq. 4.2);
// terminal is 1 on the last row if the episode ended by itself; reason is
// empty except on the last row, which names the end (truck_rules.h) or
// "unfinished" when the action list ran out first (with no actions the start
// row is the last row). --start is
// X,Y,THETA_S[,THETA_C] in metres and radians (THETA_C defaults to THETA_S).
#pragma once

#include "physics/registry.h"

namespace truck {

// The registry entry for the truck domain (physics/registry.cpp).
physics::Domain domain();

}  // namespace truck
