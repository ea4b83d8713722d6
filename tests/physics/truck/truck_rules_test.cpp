// tests/physics/truck/truck_rules_test.cpp: the truck rules
// (physics/truck/truck_rules.h) on hand-made states: wrapping, the end
// tests, both rewards with the theta-test parameter, the solved test.
#include "physics/truck/truck_rules.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "base/rng.h"

namespace truck {
namespace {

TEST(TruckRules, WrapIsHalfOpenAtMinusPi) {
  EXPECT_EQ(wrap_angle(0.0), 0.0);
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-15);
  EXPECT_NEAR(wrap_angle(-3 * kPi + 0.5), -kPi + 0.5, 1e-14);
  EXPECT_NEAR(wrap_angle(2 * kPi + 0.25), 0.25, 1e-15);
  EXPECT_NEAR(wrap_angle(-7.0), -7.0 + 2 * kPi, 1e-15);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2 * kPi), 0.0, 1e-12);
  }
}

// The one-turn shortcut gives remainder's bits: every angle near the
// shortcut's bounds (+-pi, +-3 pi, a few ULP either side) and random angles
// over +-5 turns.
TEST(TruckRules, WrapShortcutHasRemaindersBits) {
  std::vector<double> angles;
  for (double edge : {kPi, 3.0 * kPi, 2.0 * kPi}) {
    for (double sign : {1.0, -1.0}) {
      double up = sign * edge, down = sign * edge;
      for (int k = 0; k < 8; ++k) {
        angles.push_back(up);
        angles.push_back(down);
        up = std::nextafter(up, HUGE_VAL);
        down = std::nextafter(down, -HUGE_VAL);
      }
    }
  }
  sbb::Rng rng(7, 1);
  for (int k = 0; k < 200000; ++k) angles.push_back((rng.uniform() * 2.0 - 1.0) * 10.0 * kPi);
  int differ = 0;
  for (double a : angles) {
    const double w = wrap_angle(a);
    const double want = (a > -kPi && a <= kPi) ? a : wrap_angle_by_remainder(a);
    if (std::bit_cast<uint64_t>(w) != std::bit_cast<uint64_t>(want)) {
      if (++differ <= 5) ADD_FAILURE() << "wrap_angle(" << a << ") = " << w << ", remainder gives " << want;
    }
  }
  EXPECT_EQ(differ, 0);
}

TEST(TruckRules, JackknifeBeyondNinetyDegreesEitherWay) {
  EXPECT_FALSE(jackknifed({10, 0, 90 * kDegree, 0.0}));
  EXPECT_TRUE(jackknifed({10, 0, 90.001 * kDegree, 0.0}));
  EXPECT_TRUE(jackknifed({10, 0, 0.0, 90.001 * kDegree}));
  // Measured on the wrapped difference: 350 degrees apart is 10 degrees.
  EXPECT_FALSE(jackknifed({10, 0, 175 * kDegree, -175 * kDegree}));
  EXPECT_TRUE(jackknifed({10, 0, 2 * kPi + 1.6, 0.0}));
}

TEST(TruckRules, YAxisAtXZeroOrBelow) {
  EXPECT_FALSE(crossed_y_axis({1e-300, 5, 0, 0}));
  EXPECT_TRUE(crossed_y_axis({0.0, 5, 0, 0}));
  EXPECT_TRUE(crossed_y_axis({-0.3, 5, 0, 0}));
}

TEST(TruckRules, TimeRuleAddsTheStraightLineSteps) {
  // At (30, 40) the straight line home is 50 steps of 1 m.
  TruckState s{30, 40, 0, 0};
  EXPECT_FALSE(over_time(s, 550, 1.0, 600));  // 550 + 50 = 600, not > 600
  EXPECT_TRUE(over_time(s, 551, 1.0, 600));
  EXPECT_TRUE(over_time(s, 301, 0.5, 400));   // 301 + 100 > 400
  EXPECT_FALSE(over_time(s, 300, 0.5, 400));
}

TEST(TruckRules, TimeRuleShortcutGivesThePlainFormulasAnswer) {
  // over_time skips the square root far from the bound; it must answer as
  // the formula of footnote 2 everywhere, near the bound above all.
  sbb::Rng rng(3, 1);
  int near = 0;
  for (int i = 0; i < 200000; ++i) {
    const double r = 0.25 + rng.uniform() * 2.0;
    const int max_steps = 1 + static_cast<int>(rng.below(900));
    const int steps = static_cast<int>(rng.below(static_cast<uint32_t>(max_steps) + 2));
    // Distances spread around the bound (max_steps - steps) * r.
    // Every fourth case on the bound itself.
    const double f = i % 4 == 0 ? 1.0 : 0.99 + 0.02 * rng.uniform();
    const double d = std::max(0.0, (max_steps - steps) * r * f);
    const double a = rng.uniform() * 6.283185307179586;
    TruckState s{d * std::cos(a), d * std::sin(a), 0, 0};
    const bool plain = steps + std::sqrt(s.x * s.x + s.y * s.y) / r > max_steps;
    ASSERT_EQ(over_time(s, steps, r, max_steps), plain) << "steps " << steps << " of " << max_steps;
    near += std::abs(steps + d / r - max_steps) < 1e-9 * max_steps;
  }
  EXPECT_GT(near, 0);  // some cases sat on the bound itself
}

TEST(TruckRules, StandardRewardIsEquation42) {
  EXPECT_DOUBLE_EQ(standard_reward({3, 4, 0, 0}, kYAxis), 1 / std::sqrt(26.0));
  EXPECT_DOUBLE_EQ(standard_reward({0, 0, 0, 0}, kYAxis), 1.0);
  EXPECT_DOUBLE_EQ(standard_reward({1, 2, 0, 2.0}, kTime), 1 / std::sqrt(10.0));
  EXPECT_DOUBLE_EQ(standard_reward({1, 2, 0, 2.0}, kWall), 1 / std::sqrt(10.0));
  // theta_s is wrapped first: 2 pi + 0.5 counts as 0.5.
  EXPECT_DOUBLE_EQ(standard_reward({0, 0, 0, 2 * kPi + 0.5}, kYAxis), 1 / std::sqrt(1.25));
  // A jackknife gives nothing, even at the dock.
  EXPECT_EQ(standard_reward({0, 0, 0, 0}, kJackknife), 0.0);
}

TEST(TruckRules, SolvedNeedsTheDockAndFortyFiveDegrees) {
  EXPECT_TRUE(solved({-0.5, 0.9, 0.0, 44 * kDegree}, kYAxis));
  EXPECT_FALSE(solved({-0.5, 0.9, 0.0, 46 * kDegree}, kYAxis));
  EXPECT_FALSE(solved({-1.0, 0.0, 0.0, 0.0}, kYAxis));   // |x| < 1 is strict
  EXPECT_FALSE(solved({-0.5, 1.0, 0.0, 0.0}, kYAxis));
  EXPECT_TRUE(solved({0.5, 0.5, 0.0, 0.0}, kTime));      // at the dock when time ran out
  EXPECT_FALSE(solved({-0.5, 0.0, 0.0, 0.0}, kJackknife));
  EXPECT_FALSE(solved({-0.5, 0.0, 0.0, 0.0}, kWall));
}

TEST(TruckRules, SpatiotemporalAddsDmaxOverStepsOnSolutions) {
  TruckState home{-0.5, 0.5, 0.0, 0.1};
  double base = 1 / std::sqrt(0.25 + 0.25 + 0.01 + 1);
  EXPECT_DOUBLE_EQ(spatiotemporal_reward(home, kYAxis, 120, 600, 45 * kDegree), base + 5.0);
  // Away from the dock: Eq. 4.2 alone.
  TruckState far{-0.5, 3.0, 0.0, 0.1};
  EXPECT_DOUBLE_EQ(spatiotemporal_reward(far, kYAxis, 120, 600, 45 * kDegree),
                   standard_reward(far, kYAxis));
  // The theta test: 60 degrees fails the text's 45 but passes the printed pi.
  TruckState turned{-0.5, 0.5, 0.0, 60 * kDegree};
  double b2 = standard_reward(turned, kYAxis);
  EXPECT_DOUBLE_EQ(spatiotemporal_reward(turned, kYAxis, 200, 600, 45 * kDegree), b2);
  EXPECT_DOUBLE_EQ(spatiotemporal_reward(turned, kYAxis, 200, 600, kPi), b2 + 3.0);
  // Faults get no bonus; a jackknife gets nothing at all.
  EXPECT_EQ(spatiotemporal_reward(home, kJackknife, 120, 600, kPi), 0.0);
  EXPECT_DOUBLE_EQ(spatiotemporal_reward(home, kWall, 120, 600, kPi), base);
}

TEST(TruckRules, EndReasonNamesAreStable) {
  EXPECT_STREQ(kEndReasonNames[kJackknife], "jackknife");
  EXPECT_STREQ(kEndReasonNames[kWall], "wall");
  EXPECT_STREQ(kEndReasonNames[kYAxis], "y_axis");
  EXPECT_STREQ(kEndReasonNames[kTime], "time");
  EXPECT_STREQ(kEndReasonNames[kUnfinished], "unfinished");
}

}  // namespace
}  // namespace truck
