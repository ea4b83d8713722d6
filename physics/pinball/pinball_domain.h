// physics/pinball/pinball_domain.h: the pinball domain's registry entry
// (physics/registry.cpp): mazes (.maze, or the original's .cfg), the task
// of thesis 4.1 (pinball_task.h), `sbb world check|draw` and `sbb step`.
//
// [domain] keys read by make_task: world (required; relative to the config
// file), plant, box2d_world_steps, observation, exit, tau, first_budget,
// eval_budget (see pinball_task.h and docs/pinball.md).
#pragma once

#include "physics/registry.h"

namespace pinball {

// The registry entry for the pinball domain.
physics::Domain domain();

}  // namespace pinball
