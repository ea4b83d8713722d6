// physics/pinball/pinball_constants.h: every constant of the pinball domain,
// with its unit and source (the thesis section, or the original Java domain
// as ../shared/reference/pinball/DYNAMICS.md states it). Maze units: the
// unit square; velocity unit: one "velocity" moves the ball by one ball
// radius per action step (DYNAMICS.md: x += xdot * r / 20, 20 times).
#pragma once

namespace pinball {

// --- Actions (thesis Table 4.1; the original numbering) --------------------
enum Action : int {
  kAccX = 0,     // +x: xdot += kImpulse
  kAccY = 1,     // +y: ydot += kImpulse
  kDecX = 2,     // -x: xdot -= kImpulse
  kDecY = 3,     // -y: ydot -= kImpulse
  kNone = 4,     // no change
};
inline constexpr int kNumActions = 5;

// --- Dynamics (DYNAMICS.md, the original's numbers) ------------------------
inline constexpr double kImpulse = 1.0 / 5.0;   // velocity units added by a thrust
inline constexpr double kVelocityClip = 1.0;    // |component| after the impulse
inline constexpr int kSubSteps = 20;            // moves per action step
inline constexpr double kDrag = 0.995;          // velocity factor per step (thesis 4.1.1)
// Collision "heading towards" test: the angle between the velocity and the
// direction to the closest point must be at most pi / kHeadingDivisor
// (~90.45 degrees). Changing it changes which grazing contacts bounce.
inline constexpr double kHeadingDivisor = 1.99;
// Bounds safety net: a centre beyond [0, 1] is put back here, velocity 0.
inline constexpr double kBoundsLow = 0.05;
inline constexpr double kBoundsHigh = 0.95;

// --- Rewards (thesis 4.1.5; Konidaris & Barto 2009) -------------------------
inline constexpr double kRewardNone = -1.0;     // per step of action kNone
inline constexpr double kRewardThrust = -5.0;   // per step of any other action
inline constexpr double kRewardGoal = 10000.0;  // the step reaching the exit

// --- Evaluation budget, Eq. 4.1 (thesis 4.1.5) ------------------------------
inline constexpr double kTau = 10000.0;         // tau, the host budget scale
inline constexpr double kFirstBudget = 500.0;   // tau-hat(h, 0), first episode

// --- Point sampling ----------------------------------------------------------
// (The evaluation sets' size is the learner's default, 500: sbb/run.h.)
// Rejection sampling gives up after this many candidates for one point (a
// maze with (almost) no free space is reported instead of hanging).
inline constexpr int kMaxSamplingAttempts = 1000000;

// --- Box2D plant scaling (DEVELOPERS.md: Box2D 2.4 is tuned for 0.1-10 m) --
// The maze is scaled so that the ball's radius is kBox2dBallMeters (1 m):
// the 0.015 ball of the thesis maze would sit below Box2D's linear slop
// (0.005 m) and polygon skin (0.01 m) otherwise. With 1 m the skin error
// is 1% of the radius (and is subtracted from the circle, see box2d_plant).
inline constexpr double kBox2dBallMeters = 1.0;
// Simulated seconds per action step. Box2D has no gravity or damping here,
// so only Box2D's per-step translation limit (2 m) depends on it: the ball
// moves at most |v| * 1 m <= 1.42 m per action step (|v| <= sqrt(2) after
// the clip, kept by elastic bounces).
inline constexpr double kBox2dStepSeconds = 1.0 / 60.0;
// Box2D world steps per action step (more: finer bounce timing, slower).
inline constexpr int kBox2dDefaultWorldSteps = 1;
// A world step that leaves the ball deeper than this (fraction of the ball
// radius) inside an obstacle is redone as kBox2dRefineSteps shorter steps
// (box2d_plant.cpp explains when Box2D does that). Box2D's own slop keeps
// ordinary contacts within 1.6% of the radius.
inline constexpr double kBox2dMaxOverlap = 0.05;
inline constexpr int kBox2dRefineSteps = 4;
// Box2D solver iterations per world step (Box2D's recommended defaults).
inline constexpr int kBox2dVelocityIterations = 8;
inline constexpr int kBox2dPositionIterations = 3;

// The mean steps of a training episode to assume for `sbb run`'s estimate
// on the box2d plant: 1,439 in the first 2 generations of the thesis's
// Layered run (experiments/pinball/layered.toml, seed 1; docs/performance.md
// "Expected trial time"). Budgets are up to tau = 10,000 steps and hosts
// that fail run them out, so the figure falls as hosts learn.
inline constexpr double kTypicalEpisodeSteps = 1400.0;

}  // namespace pinball
