// tests/physics/truck/dynamic_plant_test.cpp: the Bullet vehicle
// (physics/truck/dynamic_plant.h). It must track the kinematic plant for the
// same steering sequence at the reference speed: the rear of the semi within
// 0.5 m and both headings within 3 degrees over 100 m or until the kinematic
// episode ends (jackknife or y-axis), for straight, constant full lock each
// way and alternating sequences. And it must be deterministic: an episode
// replays bit for bit after other episodes and on a fresh plant.
#include "physics/truck/dynamic_plant.h"

#include <gtest/gtest.h>

#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "physics/truck/kinematic_plant.h"
#include "worlds/truck_world.h"

namespace truck {
namespace {

std::shared_ptr<const worlds::TruckWorld> thesis() {
  static auto w =
      worlds::load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/thesis.truck").world;
  return w;
}

// `pattern` repeated to 100 actions.
std::vector<int> repeat(const std::vector<int>& pattern) {
  std::vector<int> s;
  while (s.size() < 100) s.insert(s.end(), pattern.begin(), pattern.end());
  s.resize(100);
  return s;
}

struct Tracking {
  int steps = 0;          // steps compared
  double position = 0.0;  // largest rear-point distance, m
  double angle = 0.0;     // largest heading difference (either body), rad
};

Tracking track(DynamicPlant& d, const TruckState& start, const std::vector<int>& seq) {
  KinematicModel km(*thesis());
  TruckState k = start;
  d.reset(start);
  Tracking t;
  for (int a : seq) {
    k = kinematic_step(km, k, a);
    d.step(a);
    ++t.steps;
    const TruckState& s = d.state();
    t.position = std::max(t.position, std::hypot(k.x - s.x, k.y - s.y));
    t.angle = std::max({t.angle, std::abs(wrap_angle(k.theta_c - s.theta_c)),
                        std::abs(wrap_angle(k.theta_s - s.theta_s))});
    if (jackknifed(k) || crossed_y_axis(k)) break;  // the kinematic episode ends
  }
  return t;
}

struct Case {
  std::string name;
  std::vector<int> actions;
  int min_steps;  // the kinematic episode lasts at least this long
};

// Test names and failure messages show the case's name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

class DynamicTracksKinematic : public ::testing::TestWithParam<Case> {};

TEST_P(DynamicTracksKinematic, WithinHalfAMetreAndThreeDegrees) {
  const Case& c = GetParam();
  DynamicPlant d(thesis(), DynamicParams{});
  // Two starts far from the dock and the wall, heading two ways.
  for (TruckState start : {TruckState{95.0, -60.0, -2.5, -2.5}, TruckState{130.0, 80.0, 0.3, 0.3}}) {
    Tracking t = track(d, start, c.actions);
    EXPECT_GE(t.steps, c.min_steps);
    EXPECT_LT(t.position, 0.5) << c.name << " from x " << start.x;
    EXPECT_LT(t.angle, 3.0 * kDegree) << c.name << " from x " << start.x;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Sequences, DynamicTracksKinematic,
    ::testing::Values(Case{"straight", repeat({0}), 100},
                      Case{"full_lock_left", repeat({1}), 13},
                      Case{"full_lock_right", repeat({2}), 13},
                      Case{"alternate_every_step", repeat({1, 2}), 60},
                      Case{"alternate_every_step_right_first", repeat({2, 1}), 60},
                      Case{"alternate_in_fives", repeat({1, 1, 1, 1, 1, 2, 2, 2, 2, 2}), 30},
                      Case{"alternate_balanced", repeat({1, 2, 2, 1}), 70},
                      Case{"straight_then_left", repeat({0, 0, 0, 0, 0, 1}), 30}),
    [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

TEST(DynamicPlant, TracksAtOtherSubsteps) {
  // The matched geometry corrects for the substeps, so finer steps track too.
  for (int n : {8, 16}) {
    DynamicParams p;
    p.substeps = n;
    DynamicPlant d(thesis(), p);
    for (const std::vector<int>& seq : {repeat({1}), repeat({1, 2}), repeat({1, 1, 1, 1, 1, 2, 2, 2, 2, 2})}) {
      Tracking t = track(d, TruckState{95.0, -60.0, -2.5, -2.5}, seq);
      EXPECT_LT(t.position, 0.5) << n << " substeps";
      EXPECT_LT(t.angle, 3.0 * kDegree) << n << " substeps";
    }
  }
}

TEST(DynamicPlant, StraightReversingStaysStraight) {
  DynamicPlant d(thesis(), DynamicParams{});
  d.reset(TruckState{80.0, 10.0, 0.0, 0.0});
  for (int k = 0; k < 50; ++k) d.step(0);
  EXPECT_NEAR(d.state().x, 30.0, 1e-6);
  EXPECT_NEAR(d.state().y, 10.0, 1e-9);
  EXPECT_NEAR(d.state().theta_c, 0.0, 1e-9);
  EXPECT_NEAR(d.state().theta_s, 0.0, 1e-9);
}

TEST(DynamicPlant, HingeHoldsTheFifthWheel) {
  DynamicPlant d(thesis(), DynamicParams{});
  d.reset(TruckState{80.0, 10.0, 0.0, 0.0});
  double worst = 0.0;
  for (int a : repeat({1, 2})) {
    d.step(a);
    worst = std::max(worst, d.last_max_hinge_gap());
    if (jackknifed(d.state())) break;
  }
  EXPECT_LT(worst, 0.02);  // m
}

TEST(DynamicPlant, MatchedGeometryFollowsItsFormulas) {
  const worlds::TruckWorld& w = *thesis();
  DynamicParams p;
  DynamicGeometry g = dynamic_geometry(w, p);
  double u = 30 * kDegree;
  EXPECT_DOUBLE_EQ(g.wheelbase, std::sin(u) / std::atan(std::sin(u) / 6.0));
  EXPECT_DOUBLE_EQ(g.hitch_lead, p.hitch_lead_factor * std::cos(u));
  double lag = p.substep_lag_factor / p.substeps;
  EXPECT_DOUBLE_EQ(g.semi_wheelbase, 14.0 + p.semi_axle_extra_factor - lag);
  EXPECT_DOUBLE_EQ(g.rear_lead, p.rear_lead_factor - lag);
  // The reference setting: the semi axle 14.3 m behind the hitch, the rear
  // point 0.2 m ahead of it.
  EXPECT_NEAR(g.semi_wheelbase, 14.3, 1e-12);
  EXPECT_NEAR(g.rear_lead, 0.2, 1e-12);
  p.matched_geometry = false;
  DynamicGeometry lit = dynamic_geometry(w, p);
  EXPECT_EQ(lit.wheelbase, 6.0);
  EXPECT_EQ(lit.hitch_lead, 0.0);
  EXPECT_EQ(lit.semi_wheelbase, 14.0);
  EXPECT_EQ(lit.rear_lead, 0.0);
}

TEST(DynamicPlant, FullLockTurnsTheCabAsTheMapDoes) {
  // The matched wheelbase makes one full-lock step from rest-aligned turn the
  // cab by atan(r sin u / dc), the map's amount, up to integration error.
  DynamicPlant d(thesis(), DynamicParams{});
  d.reset(TruckState{80.0, 0.0, 0.0, 0.0});
  d.step(1);
  EXPECT_NEAR(d.state().theta_c, -std::atan(0.5 / 6.0), 0.05 * std::atan(0.5 / 6.0));
}

std::vector<TruckState> play(DynamicPlant& d, const TruckState& start, const std::vector<int>& seq) {
  std::vector<TruckState> out;
  d.reset(start);
  for (int a : seq) {
    d.step(a);
    out.push_back(d.state());
  }
  return out;
}

TEST(DynamicPlant, EpisodesReplayBitForBit) {
  const std::vector<int> seq = repeat({1, 1, 0, 2, 2, 2, 0, 1});
  const TruckState start{90.0, 30.0, 2.8, 2.8};
  DynamicPlant d(thesis(), DynamicParams{});
  std::vector<TruckState> first = play(d, start, seq);
  // Another episode in between, then the first again.
  play(d, TruckState{40.0, -70.0, -0.4, -0.2}, repeat({2}));
  std::vector<TruckState> again = play(d, start, seq);
  // And on a fresh plant.
  DynamicPlant fresh(thesis(), DynamicParams{});
  std::vector<TruckState> other = play(fresh, start, seq);
  ASSERT_EQ(first.size(), again.size());
  for (size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k], again[k]) << "step " << k + 1;
    EXPECT_EQ(first[k], other[k]) << "step " << k + 1;
  }
}

TEST(DynamicPlant, OutlineTouchesTheWall) {
  DynamicPlant d(thesis(), DynamicParams{});
  d.reset(TruckState{70.0, 0.0, 0.0, 0.0});  // rear 15 m right of the wall, heading +x
  EXPECT_EQ(d.outline_touching(), -1);
  d.reset(TruckState{56.0, 30.0, -kPi / 2, -kPi / 2});  // alongside the wall's right edge
  EXPECT_EQ(d.outline_touching(), 0);
}

// Bullet allocates through btAlignedAlloc; a counting allocator (set for
// this test only) shows that steps and contact queries allocate nothing
// (the constructor grows Bullet's arrays).
long g_bullet_allocations = 0;
void* counting_alloc(size_t n) {
  ++g_bullet_allocations;
  return std::malloc(n);
}
void counting_free(void* p) { std::free(p); }

TEST(DynamicPlant, StepsAllocateNothing) {
  DynamicParams p;
  DynamicPlant d(thesis(), p);
  btAlignedAllocSetCustom(counting_alloc, counting_free);
  g_bullet_allocations = 0;
  for (int k = 0; k < 3; ++k) {
    d.reset(TruckState{56.0, 80.0 - 10 * k, -kPi / 2, -kPi / 2});
    for (int a : repeat({1, 2, 0})) {
      d.step(a);
      d.outline_touching();
      if (jackknifed(d.state())) break;
    }
  }
  btAlignedAllocSetCustom(nullptr, nullptr);  // back to Bullet's default
  EXPECT_EQ(g_bullet_allocations, 0);
}

TEST(DynamicPlant, RejectsBadParameters) {
  DynamicParams p;
  p.speed = 0.0;
  EXPECT_THROW(DynamicPlant(thesis(), p), std::invalid_argument);
  p = DynamicParams{};
  p.substeps = 0;
  EXPECT_THROW(DynamicPlant(thesis(), p), std::invalid_argument);
}

}  // namespace
}  // namespace truck
