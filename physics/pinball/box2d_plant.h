// physics/pinball/box2d_plant.h: the "box2d" plant (the default): the maze
// as a Box2D 2.4 world. The ball is a dynamic circle (a bullet, so it never
// tunnels), each obstacle a static chain loop (non-convex polygons
// allowed), contacts elastic and frictionless (restitution 1, friction 0,
// restitution threshold 0, no sleeping). Impulse, clip, drag, target test,
// rewards and bounds net are the reference plant's (reference_plant.h);
// the collisions are Box2D's. Box2D stays inside box2d_plant.cpp.
//
// Scaling (DEVELOPERS.md): the maze is scaled so that the ball's radius is
// kBox2dBallMeters and centred on Box2D's origin; one action step is
// kBox2dStepSeconds of simulated time split into `world_steps` Box2D steps.
// See docs/pinball.md for how the two plants differ.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "physics/pinball/pinball_constants.h"
#include "physics/pinball/plant.h"
#include "worlds/maze.h"

namespace pinball {

// Options of the Box2D plant.
struct Box2dOptions {
  // Box2D world steps per action step, one of 1, 2, 4, 5, 10, 20 (a divisor
  // of the 20 sub-steps at which the target is tested): valid_world_steps.
  int world_steps = kBox2dDefaultWorldSteps;
};

// The one rule for world_steps: a divisor of kSubSteps. The Box2D plant and
// the [domain] reader both check it with this function.
constexpr bool valid_world_steps(int world_steps) {
  return world_steps >= 1 && kSubSteps % world_steps == 0;
}

// The Box2D library this build links, "Box2D 2.4.1" (run files'
// provenance).
std::string box2d_version();

class Box2dPlant {
 public:
  // Builds the Box2D world of `maze` (which must outlive the plant). Throws
  // std::invalid_argument for bad options.
  explicit Box2dPlant(const worlds::Maze& maze, const Box2dOptions& options = {});
  ~Box2dPlant();
  Box2dPlant(const Box2dPlant&) = delete;
  Box2dPlant& operator=(const Box2dPlant&) = delete;

  // Places the ball at `s` (position and velocity) without rebuilding the
  // world; call it before the first step. Afterwards the plant behaves exactly as a freshly built one with
  // the ball placed at `s`, whatever ran before (the broad-phase is put back
  // in its built state; see box2d_plant.cpp).
  void reset(const BallState& s);

  // One action step (0..4) towards `exit`; see reference_step for the
  // sequence. On a terminal step state() is the mid-step position at which
  // the centre entered `exit` (velocity without drag).
  StepResult step(int action, const worlds::Circle& exit);

  // The ball's state after the last reset or step (maze units; Box2D's
  // single-precision state converted to double).
  const BallState& state() const { return ball_; }

  // Box2D metres per maze unit (kBox2dBallMeters / ball radius).
  double scale() const { return scale_; }

  // The broad-phase tree as its queries see it: the obstacle edges (polygon
  // index * 1000 + edge index) and the ball (-1) in the order in which a
  // query over the whole maze reports them (the order the tree would give
  // the ball's contacts), then the tree's height. Equal for two plants whose
  // trees are equal; for tests.
  std::vector<int> broad_phase_order() const;

 private:
  void read_state();

  struct Impl;
  std::unique_ptr<Impl> impl_;
  BallState ball_;
  double scale_ = 1.0;
};

}  // namespace pinball
