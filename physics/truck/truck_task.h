// physics/truck/truck_task.h: the truck reversal task behind the adaptor
// (sbb/environment.h): the Task (world, plant choice, point routine, the
// fixed evaluation sets) and its Episode (one plant instance and the small
// episode state). The rules are in truck_rules.h, the plants in
// kinematic_plant.h and dynamic_plant.h; docs/truck.md states all of it.
//
//   observation  {x, y, theta_c, theta_s}, angles wrapped to (-pi, pi]
//   raw state    the same four values with continuous (unwrapped) angles
//   actions      i = 0..n-1 steers the world's steering_deg[i]; in the
//                thesis world 0 = straight, 1 = +30 deg, 2 = -30 deg
//   points       {x, y, theta_c, theta_s} of the start; routine "start"
//                (Section 4.2.4)
//   rewards      "standard" (Eq. 4.2) and "spatiotemporal" (Eq. 5.1);
//                Step::reward is 0 on every step but the last, which carries
//                G under the episode's reward mode (so raw_return = G)
//   ends         end_reasons() = kEndReasonNames (truck_rules.h)
//   champion     highest mean G on the validation set, standard reward
#pragma once

#include <memory>

#include "physics/truck/dynamic_plant.h"
#include "physics/truck/truck_rules.h"
#include "sbb/environment.h"
#include "base/rng.h"
#include "worlds/truck_world.h"

namespace truck {

// The plants an episode may run on.
enum class Plant {
  kinematic,  // the thesis's map (kinematic_plant.h), the default
  dynamic,    // the Bullet vehicle (dynamic_plant.h)
};

// Indices into Task::point_routines() and Task::reward_modes().
enum PointRoutine : int { kStartRoutine = 0 };
enum RewardMode : int { kStandardReward = 0, kSpatiotemporalReward = 1 };

// Everything a truck task is built from besides the world ([domain] keys,
// docs/truck.md).
struct TaskOptions {
  Plant plant = Plant::kinematic;
  bool full_outline = false;  // wall test on the whole outline, not the rear
  double spatiotemporal_theta = kSpatiotemporalThetaDefault;  // rad, (0, pi]
  DynamicParams dynamic;      // used when plant == Plant::dynamic
};

// A start drawn by the routine of Section 4.2.4: x, y uniform on the field's
// open ranges, redrawn while (x, y) is in a wall; theta_s uniform on
// (-pi, pi]; theta_c = theta_s. Throws std::runtime_error after
// kMaxStartDraws rejected draws.
TruckState sample_start(const worlds::TruckWorld& world, sbb::Rng& rng);

// The straight-line rule of Section 5.3.1: true if the rear of the semi,
// reversing in a straight line from `s` along -(cos theta_s, sin theta_s)
// until it leaves the field (x <= field_x_min = 0 in the thesis world, or
// any other side), meets no wall.
bool straight_path_clear(const worlds::TruckWorld& world, const TruckState& s);

// A Point holding start `s` (v = {x, y, theta_c, theta_s}); and back.
sbb::Point make_point(const TruckState& s, int64_t id = -1);
TruckState point_state(const sbb::Point& p);

// The truck task on `world`. Throws std::invalid_argument on options out of
// range (spatiotemporal_theta outside (0, pi], bad dynamic parameters).
std::unique_ptr<sbb::Task> make_truck_task(std::shared_ptr<const worlds::TruckWorld> world,
                                           const TaskOptions& options);

}  // namespace truck
