// tests/physics/truck/kinematic_plant_test.cpp: the kinematic plant
// (physics/truck/kinematic_plant.h) against steps worked out by hand from
// KINEMATICS.md's equations: straight reversing, full lock each way, and
// the continuous (unwrapped) angles.
#include "physics/truck/kinematic_plant.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>

#include "base/rng.h"
#include "worlds/truck_world.h"

namespace truck {
namespace {

// The thesis world's numbers: r = 1, dc = 6, ds = 14, steering {0, +30, -30}.
std::shared_ptr<const worlds::TruckWorld> thesis() {
  static const char* text =
      "[truck]\ncab_length = 6.0\nsemi_length = 14.0\nstep_distance = 1.0\n"
      "steering_deg = [0.0, 30.0, -30.0]\nmax_steps = 600\n"
      "[field]\nx = [0.0, 100.0]\ny = [-100.0, 100.0]\n";
  return worlds::parse_truck_world(text, "thesis").world;
}

TEST(KinematicPlant, ModelHoldsThePerActionTerms) {
  KinematicModel m(*thesis());
  EXPECT_EQ(m.num_actions, 3);
  EXPECT_EQ(m.a[0], 1.0);
  EXPECT_DOUBLE_EQ(m.a[1], std::sqrt(3.0) / 2);
  EXPECT_DOUBLE_EQ(m.a[2], std::sqrt(3.0) / 2);
  EXPECT_EQ(m.dtheta_c[0], 0.0);
  EXPECT_DOUBLE_EQ(m.dtheta_c[1], std::atan(0.5 / 6.0));   // sin 30 = 1/2
  EXPECT_DOUBLE_EQ(m.dtheta_c[2], -std::atan(0.5 / 6.0));
}

TEST(KinematicPlant, StraightReversingMovesOneMetreBackAlongTheSemi) {
  KinematicModel m(*thesis());
  // Along the x-axis: exactly one metre per step, headings unchanged.
  TruckState s{50.0, 3.0, 0.0, 0.0};
  for (int k = 1; k <= 5; ++k) {
    s = kinematic_step(m, s, 0);
    EXPECT_EQ(s, (TruckState{50.0 - k, 3.0, 0.0, 0.0}));
  }
  // Heading 60 degrees: back by (cos 60, sin 60) = (1/2, sqrt(3)/2).
  double th = std::acos(0.5);
  TruckState t = kinematic_step(m, TruckState{20.0, 10.0, th, th}, 0);
  EXPECT_NEAR(t.x, 19.5, 1e-15);
  EXPECT_NEAR(t.y, 10.0 - std::sqrt(3.0) / 2, 1e-14);
  EXPECT_EQ(t.theta_c, th);
  EXPECT_EQ(t.theta_s, th);
}

TEST(KinematicPlant, FullLockLeftTwoSteps) {
  KinematicModel m(*thesis());
  const double A = std::sqrt(3.0) / 2;        // r cos 30
  const double dtc = std::atan(1.0 / 12.0);   // atan(r sin 30 / dc) = atan(0.5 / 6)
  // Step 1 from straight and aligned: phi = 0, so B = A, C = 0.
  TruckState s1 = kinematic_step(m, TruckState{50.0, 0.0, 0.0, 0.0}, 1);
  EXPECT_DOUBLE_EQ(s1.x, 50.0 - A);
  EXPECT_EQ(s1.y, 0.0);
  EXPECT_DOUBLE_EQ(s1.theta_c, -dtc);
  EXPECT_EQ(s1.theta_s, 0.0);
  // Step 2: phi = -dtc, cos phi = 12/sqrt(145), sin phi = -1/sqrt(145).
  TruckState s2 = kinematic_step(m, s1, 1);
  const double B = A * 12.0 / std::sqrt(145.0), C = -A / std::sqrt(145.0);
  EXPECT_DOUBLE_EQ(s2.x, 50.0 - A - B);   // theta_s = 0: all of B along -x
  EXPECT_NEAR(s2.y, 0.0, 1e-300);
  EXPECT_DOUBLE_EQ(s2.theta_c, -2 * dtc);
  EXPECT_DOUBLE_EQ(s2.theta_s, -std::atan2(C, 14.0));  // the semi swings to +theta
  EXPECT_GT(s2.theta_s, 0.0);
}

TEST(KinematicPlant, FullLockRightMirrorsLeft) {
  KinematicModel m(*thesis());
  TruckState l{50.0, 0.0, 0.0, 0.0}, r = l;
  for (int k = 0; k < 10; ++k) {
    l = kinematic_step(m, l, 1);
    r = kinematic_step(m, r, 2);
    EXPECT_EQ(r.x, l.x);
    EXPECT_EQ(r.y, -l.y);
    EXPECT_EQ(r.theta_c, -l.theta_c);
    EXPECT_EQ(r.theta_s, -l.theta_s);
  }
  EXPECT_NEAR(r.theta_c, 10 * std::atan(1.0 / 12.0), 1e-14);
}

TEST(KinematicPlant, ReversingIsUnstableWithStraightWheels) {
  // phi' = phi + atan(sin phi / ds) when u = 0 (theta_c is unchanged).
  KinematicModel m(*thesis());
  TruckState s{50.0, 0.0, 0.1, 0.0};
  double phi = 0.1;
  for (int k = 0; k < 5; ++k) {
    s = kinematic_step(m, s, 0);
    phi += std::atan(std::sin(phi) / 14.0);
    EXPECT_NEAR(s.theta_c - s.theta_s, phi, 1e-15);
  }
  EXPECT_GT(s.theta_c - s.theta_s, 0.1 * std::pow(1 + 1 / 14.0, 5) * 0.99);
}

TEST(KinematicPlant, AnglesAreContinuousAcrossPi) {
  // The map does not wrap: near pi a right-lock step turns theta_c past pi.
  KinematicModel m(*thesis());
  double th = kPi - 0.01;
  TruckState s = kinematic_step(m, TruckState{80.0, 0.0, th, th}, 2);
  EXPECT_DOUBLE_EQ(s.theta_c, th + std::atan(1.0 / 12.0));
  EXPECT_GT(s.theta_c, kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(s.theta_c), th + std::atan(1.0 / 12.0) - 2 * kPi);
  // Heading pi: the semi points at -x, so reversing moves it to +x.
  TruckState t = kinematic_step(m, TruckState{80.0, 0.0, kPi, kPi}, 0);
  EXPECT_DOUBLE_EQ(t.x, 81.0);
}

TEST(KinematicPlant, StepIsDeterministic) {
  KinematicModel m(*thesis());
  TruckState a{63.1, -17.2, 0.4, 0.3}, b = a;
  for (int k = 0; k < 50; ++k) {
    a = kinematic_step(m, a, k % 3);
    b = kinematic_step(m, b, k % 3);
  }
  EXPECT_EQ(a, b);
}

// Many states at once (the trigonometry in SIMD lanes): each the one-state
// step's bits, for every count up to kMaxBatch (every tail of a vector
// call), at states far from the origin and angles many turns around.
TEST(KinematicPlant, ManyStepsAtOnceGiveEachStepsBits) {
  KinematicModel m(*thesis());
  sbb::Rng rng(26, 3);
  for (int n = 1; n <= kMaxBatch; ++n) {
    TruckState in[kMaxBatch], out[kMaxBatch];
    int actions[kMaxBatch];
    for (int i = 0; i < n; ++i) {
      const double turns = rng.chance(0.2) ? 1e5 : 3.0;
      in[i] = {rng.uniform(-200.0, 200.0), rng.uniform(-200.0, 200.0), rng.uniform(-turns, turns),
               rng.uniform(-turns, turns)};
      actions[i] = static_cast<int>(rng.below(3));
    }
    kinematic_step_many(m, in, actions, n, out);
    for (int i = 0; i < n; ++i) {
      const TruckState one = kinematic_step(m, in[i], actions[i]);
      EXPECT_EQ(std::bit_cast<uint64_t>(out[i].x), std::bit_cast<uint64_t>(one.x)) << n << " " << i;
      EXPECT_EQ(std::bit_cast<uint64_t>(out[i].y), std::bit_cast<uint64_t>(one.y)) << n << " " << i;
      EXPECT_EQ(std::bit_cast<uint64_t>(out[i].theta_c), std::bit_cast<uint64_t>(one.theta_c));
      EXPECT_EQ(std::bit_cast<uint64_t>(out[i].theta_s), std::bit_cast<uint64_t>(one.theta_s))
          << n << " " << i;
    }
  }
}

}  // namespace
}  // namespace truck
