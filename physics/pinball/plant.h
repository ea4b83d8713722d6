// physics/pinball/plant.h: what the two pinball plants (reference_plant.h,
// box2d_plant.h) share: the ball's state, a step's result and the plant
// names. Both plants advance the same state by one atomic action with the
// same impulse, clip, drag, target test, rewards and bounds net.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace pinball {

// The ball: centre in maze units (unit square), velocity in velocity units
// (1 = one ball radius per action step). Raw values, never normalised.
struct BallState {
  double x = 0.0;
  double y = 0.0;
  double xdot = 0.0;
  double ydot = 0.0;
  friend bool operator==(const BallState&, const BallState&) = default;
};

// The result of one action step.
struct StepResult {
  double reward = 0.0;    // kRewardNone, kRewardThrust, or kRewardGoal
  bool terminal = false;  // the ball's centre entered the target this step
};

// The plants, by name ("reference", "box2d").
enum class PlantKind { reference, box2d };

// Names accepted by plant_from_name, in PlantKind order.
std::vector<std::string> plant_names();
// The plant called `name`; "" gives the default (box2d). Throws
// std::invalid_argument listing the names.
PlantKind plant_from_name(std::string_view name);
std::string_view plant_name(PlantKind kind);

}  // namespace pinball
