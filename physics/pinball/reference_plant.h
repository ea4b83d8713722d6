// physics/pinball/reference_plant.h: the "reference" plant, the original
// Java Pinball domain's dynamics in C++ (../shared/reference/pinball/
// DYNAMICS.md; docs/pinball.md), the same operations in the same order so
// that it reproduces the original to ~1e-9 over whole episodes. It is the
// oracle of the tests and the fast path. A plain function on a small state
// struct given the immutable maze; it allocates nothing.
#pragma once

#include "physics/pinball/plant.h"
#include "worlds/maze.h"

namespace pinball {

// Advances `ball` by one action step (0 = +x, 1 = +y, 2 = -x, 3 = -y,
// 4 = none; callers check the range) in `maze`, with `exit` as the
// target (the maze's own target, or another exit under goal diversity):
//   1. impulse +-kImpulse on one component, then clip both to [-1, 1];
//   2. kSubSteps moves of velocity * r / 20, each followed by the collision
//      rule (one edge: mirror about it; two edges of one polygon or two
//      polygons: reverse) and the target test (centre strictly inside
//      `exit`: return kRewardGoal at once, mid-step, no drag); a collision
//      in the last sub-step adds one more move;
//   3. drag kDrag; 4. bounds net (centre outside [0,1]: placed at 0.05 or
//      0.95, velocity 0).
// Returns the reward (kRewardNone / kRewardThrust, or kRewardGoal).
StepResult reference_step(const worlds::Maze& maze, const worlds::Circle& exit,
                          BallState& ball, int action);

// The reference plant with the same interface as Box2dPlant, for code that
// is generic over the plant (the task's episode, `sbb step`).
class ReferencePlant {
 public:
  // `maze` must outlive the plant.
  explicit ReferencePlant(const worlds::Maze& maze) : maze_(&maze) {}
  // Places the ball at `s` exactly (no check).
  void reset(const BallState& s) { ball_ = s; }
  StepResult step(int action, const worlds::Circle& exit) {
    return reference_step(*maze_, exit, ball_, action);
  }
  const BallState& state() const { return ball_; }

 private:
  const worlds::Maze* maze_;
  BallState ball_;
};

}  // namespace pinball
