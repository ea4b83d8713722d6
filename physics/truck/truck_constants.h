// physics/truck/truck_constants.h: every tunable constant of the truck
// domain in one place, with its unit and its source (thesis section, or
// "ours" with the reason). The world file (worlds/truck_world.h) holds the
// geometry a user may change (lengths, walls, field, steering, Dmax); this
// file holds the task's criteria and the dynamic plant's physics.
#pragma once

#include <numbers>

namespace truck {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kDegree = kPi / 180.0;  // rad per degree

// --- Task criteria (thesis 4.2.3, 5.3.1, Eq. 5.1) ---------------------------

// Jackknife: |wrap(theta_c - theta_s)| > this ends the episode with G = 0
// (Section 4.2.3; the angle of the reference plant, KINEMATICS.md).
inline constexpr double kJackknifeAngle = 90.0 * kDegree;  // rad

// Solved (Section 5.3.1): |x| < kDockTolerance, |y| < kDockTolerance and
// |theta_s| < kSolvedThetaMax at the end of the episode.
inline constexpr double kDockTolerance = 1.0;             // m
inline constexpr double kSolvedThetaMax = 45.0 * kDegree;  // rad

// The theta test of the spatiotemporal reward (Eq. 5.1). The equation prints
// |theta_s| < pi while the text says the test is the solution criterion of
// 5.3.1 (45 deg); the default follows the text. [domain] key
// spatiotemporal_theta_deg overrides it (docs/truck.md).
inline constexpr double kSpatiotemporalThetaDefault = 45.0 * kDegree;  // rad

// Start draws (Section 4.2.4) redraw a start that lies in a wall (and, for
// the evaluation sets, one whose straight reversing path meets a wall). A
// world whose field is almost all wall would loop: after this many rejected
// draws sample_point throws instead (ours).
inline constexpr int kMaxStartDraws = 1000000;

// Validation and test points (thesis 5.1: "500 validation points for
// Pinball and 1000 for the Truck reversal task"; 5.3.1: 1,000 of each).
inline constexpr int kEvaluationPoints = 1000;

// Streams of the evaluation sets' generators (ours): the same seed gives
// different validation and test sets.
inline constexpr unsigned long long kValidationStream = 0x7472756b76616cULL;  // "trukval"
inline constexpr unsigned long long kTestStream = 0x7472756b746573ULL;        // "truktes"

// The continuous action (Episode::step_continuous, thesis Appendix A): the
// front wheels' angle, clamped to +-this. The kinematic map and the dynamic
// plant are defined for |u| < 90 deg; 85 deg keeps cos u away from 0 (a truck
// that no longer moves). Tree GP saturates its output at 1 rad itself (ours).
inline constexpr double kMaxContinuousSteering = 85.0 * kDegree;  // rad

// --- Collision geometry (ours, docs/truck.md) -------------------------------

// Walls and vehicle outlines are prisms from z = 0 to this height, so that
// Bullet's 3-D shapes meet exactly where their 2-D outlines meet.
inline constexpr double kPrismHeight = 4.0;  // m

// Radius of the sphere that stands for the rear point of the semi when the
// rear test is asked of Bullet (only for checking the exact test against
// Bullet's contact; the plant uses the exact point-in-wall test).
inline constexpr double kRearProbeRadius = 1e-6;  // m

// --- The dynamic plant (ours; docs/truck.md explains every value) -----------

// Masses: a 2-axle tractor and a part-laden semi-trailer.
inline constexpr double kCabMass = 8000.0;    // kg
inline constexpr double kSemiMass = 20000.0;  // kg
inline constexpr double kGravity = 9.81;      // m/s^2

// Tyres: lateral force of an axle = -C * slip angle with C = k * Fz (linear
// cornering stiffness proportional to the axle's static load Fz), clamped
// at mu * Fz (Coulomb). k = 6 /rad is typical of truck tyres.
inline constexpr double kCorneringCoefficient = 6.0;  // 1/rad
inline constexpr double kTyreFriction = 0.8;          // mu, dry asphalt

// The reference speed: the front wheels reverse at this speed, so a step
// lasts step_distance / speed seconds (4 s). Tyre slip grows with speed^2
// and the reversing instability amplifies it: at docking speed the slip
// angles stay below 1e-3 rad and the plant tracks the kinematic one
// (docs/truck.md has the error against speed).
inline constexpr double kReferenceSpeed = 0.25;  // m/s

// Bullet steps per 1-m step (the time step is step time / substeps = 1 s)
// and the sequential-impulse solver's iterations per Bullet step: the
// cheapest setting that meets the tracking tolerance with a margin of about
// a third (2 substeps do not: 0.55 m of 0.5 m). With the rows warm-started
// from the previous Bullet step, the pin's rows along and across the semi
// and the cab's rows solved first (dynamic_plant.cpp), 8 iterations are
// within 3 cm and 0.2 degree of the converged answer (200 iterations) on the
// tracking sequences; before those changes it took 20 to 40.
inline constexpr int kDynamicSubsteps = 4;
inline constexpr int kSolverIterations = 8;

// The matched geometry (docs/truck.md). The kinematic plant is a first-order
// (Euler) map with step r of the continuous tractor-semitrailer. Its
// modified equation is, to second order in r, a continuous vehicle whose
// fifth wheel leads the drive axle by r/2 cos(u), whose semi axle lies about
// r/2 behind the map's rear point and whose reported rear point leads that
// axle by about r/2. The factors below are, in units of r, the best of a
// grid search against the exactly integrated continuous vehicle (48
// steering sequences). Bullet's own first-order step (h = r / substeps)
// lags the same way, so the semi-axle and rear-point factors are lowered by
// kSubstepLagFactor / substeps (fitted at 4 substeps, checked at 8, 16 and
// 32): see dynamic_geometry() in dynamic_plant.h.
inline constexpr double kHitchLeadFactor = 0.5;       // of r cos(u_max)
inline constexpr double kSemiAxleExtraFactor = 0.45;  // of r
inline constexpr double kRearPointLeadFactor = 0.35;  // of r
inline constexpr double kSubstepLagFactor = 0.6;      // of r, divided by the substeps

// The mean steps of a training episode in a thesis-scale trial, which `sbb
// run` assumes for its estimate on the dynamic plant: 1,777.6 M steps in
// 16.812 M episodes of the Layered trial (experiments/truck/layered.toml,
// kinematic plant, seed 1; docs/performance.md "Expected trial time"); 61
// in the first level's 1000 generations, 150 in the second's.
inline constexpr double kTypicalEpisodeSteps = 106.0;

}  // namespace truck
