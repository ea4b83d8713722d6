// physics/truck/truck_rules.h: the truck task's rules as plain functions of
// the state, shared by both plants: angle wrapping, the episode ends of
// Section 4.2.3, the rewards (Eq. 4.2 and Eq. 5.1) and the solved test of
// Section 5.3.1. The precise statements are in docs/truck.md.
#pragma once

#include <cmath>

#include "physics/truck/truck_constants.h"

namespace truck {

// The truck's state, as both plants report it (KINEMATICS.md).
struct TruckState {
  double x = 0.0;        // m, centre of the rear end of the semi
  double y = 0.0;        // m
  double theta_c = 0.0;  // rad, cab heading (hitch to front axle) from +x,
                         // counter-clockwise; not wrapped (continuous)
  double theta_s = 0.0;  // rad, semi heading (rear end to hitch); not wrapped
  friend bool operator==(const TruckState&, const TruckState&) = default;
};

// Why an episode ended (index = Outcome::reason, names in kEndReasonNames).
// When several hold after one step, the first in this order is reported.
enum EndReason : int {
  kJackknife = 0,   // |wrap(theta_c - theta_s)| > 90 deg (terminated, G = 0)
  kWall = 1,        // the rear of the semi (or, optionally, any part of the
                    // outline) touches a wall (terminated)
  kYAxis = 2,       // x <= 0: the rear crossed the dock's y-axis (terminated)
  kTime = 3,        // t + sqrt(x^2 + y^2) / r > Dmax (truncated)
  kUnfinished = 4,  // finish() before any end (only `sbb step` when its
                    // action list runs out)
  kNumEndReasons = 5,
};
inline constexpr const char* kEndReasonNames[kNumEndReasons] = {"jackknife", "wall", "y_axis",
                                                                "time", "unfinished"};

// `a` wrapped to (-pi, pi] by remainder(a, 2 pi), the rule every result
// depends on. Within one turn either side, a -+ 2 pi is that remainder's
// exact value (Sterbenz: |a| in [pi, 4 pi] makes the subtraction exact, and
// the rounded quotient is +-1 strictly inside +-3 pi; a zero keeps a's
// sign, as remainder's does), so those angles skip glibc's remainder (4 %
// of a truck trial) with the same bits: tests/physics/truck/
// truck_rules_test.cpp checks it.
inline double wrap_angle_by_remainder(double a) {
  double w = std::remainder(a, 2.0 * kPi);  // in [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  if (w > kPi) w -= 2.0 * kPi;
  return w;
}
inline double wrap_angle(double a) {
  if (a > -kPi && a <= kPi) return a;
  if (a > kPi && a < 3.0 * kPi) return a - 2.0 * kPi;
  if (a < -kPi && a > -3.0 * kPi) return -(-a - 2.0 * kPi);  // -0 at -2 pi, as remainder
  return wrap_angle_by_remainder(a);
}

// Jackknife test of Section 4.2.3.
inline bool jackknifed(const TruckState& s) {
  return std::abs(wrap_angle(s.theta_c - s.theta_s)) > kJackknifeAngle;
}

// The y-axis rule: the rear of the semi is at x <= 0.
inline bool crossed_y_axis(const TruckState& s) { return s.x <= 0.0; }

// The Dmax rule (footnote 2 of Section 4.2.3): `steps` used so far plus the
// straight-line steps still needed exceed `max_steps`. r = step distance (m).
// The first test answers most steps without the square root and the
// division, and only where the formula's answer is certain: distance^2 below
// 0.999 of the straight line still allowed, squared, leaves a margin of
// 5e-4 of at least one step, far above the formula's rounding.
inline bool over_time(const TruckState& s, int steps, double r, int max_steps) {
  const double d2 = s.x * s.x + s.y * s.y;
  const double left = (max_steps - steps) * r;  // m
  if (steps < max_steps && r > 0.0 && d2 < 0.999 * left * left) return false;
  return steps + std::sqrt(d2) / r > max_steps;
}

// Eq. 4.2 on the final state: 1 / sqrt(x^2 + y^2 + theta_s^2 + 1), theta_s
// wrapped; 0 after a jackknife. In (0, 1].
inline double standard_reward(const TruckState& s, int reason) {
  if (reason == kJackknife) return 0.0;
  double th = wrap_angle(s.theta_s);
  return 1.0 / std::sqrt(s.x * s.x + s.y * s.y + th * th + 1.0);
}

// Section 5.3.1's solved test: |x| < 1 m, |y| < 1 m, |theta_s| < 45 deg at
// the end, and not a jackknife or a wall (faults never solve).
inline bool solved(const TruckState& s, int reason) {
  return reason != kJackknife && reason != kWall && std::abs(s.x) < kDockTolerance &&
         std::abs(s.y) < kDockTolerance && std::abs(wrap_angle(s.theta_s)) < kSolvedThetaMax;
}

// Eq. 5.1: Eq. 4.2 plus Dmax / t if |x| < 1, |y| < 1 and |theta_s| <
// `theta_test` (rad; the thesis's ambiguity, see truck_constants.h) and the
// episode did not end by a fault; else Eq. 4.2. `steps` = t_s >= 1 (with 0
// steps the bonus is not given).
inline double spatiotemporal_reward(const TruckState& s, int reason, int steps, int max_steps,
                                    double theta_test) {
  double g = standard_reward(s, reason);
  bool goal = reason != kJackknife && reason != kWall && std::abs(s.x) < kDockTolerance &&
              std::abs(s.y) < kDockTolerance && std::abs(wrap_angle(s.theta_s)) < theta_test;
  if (goal && steps > 0) g += static_cast<double>(max_steps) / steps;
  return g;
}

}  // namespace truck
