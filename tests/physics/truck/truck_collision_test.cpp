// tests/physics/truck/truck_collision_test.cpp: the kinematic plant's wall
// tests (physics/truck/truck_collision.h). The exact rear test must agree
// with Bullet's contact of a point-sized sphere everywhere except within the
// sphere's radius of an edge; Bullet's outline test must agree with an
// independent separating-axis test of the two outline rectangles; and both
// on hand-made poses.
#include "physics/truck/truck_collision.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "base/rng.h"
#include "worlds/truck_world.h"

namespace truck {
namespace {

std::shared_ptr<const worlds::TruckWorld> two_walls() {
  return worlds::load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/two_walls.truck")
      .world;
}

// Distance from p to the boundary of a convex polygon (unsigned).
double boundary_distance(const worlds::TruckWall& w, worlds::TruckPoint p) {
  double best = std::numeric_limits<double>::infinity();
  size_t n = w.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    worlds::TruckPoint a = w.vertices[i], b = w.vertices[(i + 1) % n];
    double dx = b.x - a.x, dy = b.y - a.y;
    double t = std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / (dx * dx + dy * dy), 0.0, 1.0);
    best = std::min(best, std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy));
  }
  return best;
}

TEST(TruckCollision, RearTestAgreesWithBulletContact) {
  auto world = two_walls();
  TruckCollision c(world);
  sbb::Rng rng(42, 1);
  int inside = 0, outside = 0;
  for (int i = 0; i < 20000; ++i) {
    // Half the points uniform round the walls, half within 2 m of an edge.
    worlds::TruckPoint p{rng.uniform(20.0, 80.0), rng.uniform(-80.0, 60.0)};
    if (i % 2) {
      const worlds::TruckWall& w = world->walls[static_cast<size_t>(i / 2) % 2];
      size_t k = rng.below(static_cast<uint32_t>(w.vertices.size()));
      worlds::TruckPoint a = w.vertices[k], b = w.vertices[(k + 1) % w.vertices.size()];
      double t = rng.uniform();
      p = {a.x + t * (b.x - a.x) + rng.uniform(-2.0, 2.0), a.y + t * (b.y - a.y) + rng.uniform(-2.0, 2.0)};
    }
    bool near = false;
    for (const worlds::TruckWall& w : world->walls) near |= boundary_distance(w, p) < 1e-5;
    if (near) continue;  // within Bullet's probe radius (1e-6 m) of an edge
    int exact = c.rear_touching(TruckState{p.x, p.y, 0, 0});
    EXPECT_EQ(exact, c.rear_probe_touching(p.x, p.y)) << "at (" << p.x << ", " << p.y << ")";
    (exact >= 0 ? inside : outside)++;
  }
  EXPECT_GT(inside, 2000);
  EXPECT_GT(outside, 2000);
}

TEST(TruckCollision, RearTestOnTheEdgesCountsAsTouching) {
  auto world = two_walls();
  TruckCollision c(world);
  // Rectangle wall x [45, 55], y [-20, 50]: its edges and corners touch.
  for (worlds::TruckPoint p : {worlds::TruckPoint{45, 0}, {55, 50}, {50, -20}, {45, -20}}) {
    EXPECT_EQ(c.rear_touching(TruckState{p.x, p.y, 0, 0}), 0);
    EXPECT_EQ(c.rear_probe_touching(p.x, p.y), 0);
  }
  EXPECT_EQ(c.rear_touching(TruckState{44.99, 0, 0, 0}), -1);
  EXPECT_EQ(c.rear_probe_touching(44.99, 0), -1);
  // The slanted wall: its centre, and a point just outside its long side.
  EXPECT_EQ(c.rear_touching(TruckState{50, -47.5, 0, 0}), 1);
  EXPECT_EQ(c.rear_probe_touching(50, -47.5), 1);
}

TEST(TruckCollision, OutlineOfAStraightTruck) {
  auto world = two_walls();
  Outline o = kinematic_outline(*world, TruckState{10, 0, 0, 0});
  // Semi: x from 10 to 24 (14 m), y +-1.25; cab: x from 24 to 31 (6 + 1 m).
  EXPECT_EQ(o.semi[0], (worlds::TruckPoint{10, -1.25}));
  EXPECT_EQ(o.semi[2], (worlds::TruckPoint{24, 1.25}));
  EXPECT_EQ(o.cab[0], (worlds::TruckPoint{24, -1.25}));
  EXPECT_EQ(o.cab[2], (worlds::TruckPoint{31, 1.25}));
}

TEST(TruckCollision, OutlineTouchesWhereTheRearDoesNot) {
  auto world = two_walls();
  TruckCollision c(world);
  // Parallel to the rectangle's right edge (x = 55), heading -y, the rear at
  // x = 56: the 2.5 m wide outline spans x in [54.75, 57.25].
  TruckState beside{56.0, 60.0, -kPi / 2, -kPi / 2};
  EXPECT_EQ(c.rear_touching(beside), -1);
  EXPECT_EQ(c.outline_touching(beside), 0);
  // Moved 1 m to the right: clear.
  TruckState clear{57.0, 60.0, -kPi / 2, -kPi / 2};
  EXPECT_EQ(c.outline_touching(clear), -1);
  // Only the cab touches: semi along +y from (57.5, 20) with the cab bent
  // 80 degrees to the left, reaching over the wall's edge at x = 55.
  TruckState cab_only{57.5, 20.0, kPi / 2 + 80 * kDegree, kPi / 2};
  Outline o = kinematic_outline(*world, cab_only);
  EXPECT_GT(std::min({o.semi[0].x, o.semi[1].x, o.semi[2].x, o.semi[3].x}), 55.0);
  EXPECT_LT(std::min({o.cab[0].x, o.cab[1].x, o.cab[2].x, o.cab[3].x}), 55.0);
  EXPECT_EQ(c.outline_touching(cab_only), 0);
}

// Signed separation of two convex polygons by the separating-axis theorem:
// > 0 if apart (the largest gap along an edge normal), <= 0 if they meet.
double sat_separation(const worlds::TruckPoint* a, size_t na, const worlds::TruckPoint* b, size_t nb) {
  double best = -std::numeric_limits<double>::infinity();
  for (int pass = 0; pass < 2; ++pass) {
    const worlds::TruckPoint* p = pass ? b : a;
    size_t np = pass ? nb : na;
    for (size_t i = 0; i < np; ++i) {
      worlds::TruckPoint e0 = p[i], e1 = p[(i + 1) % np];
      double nx = e1.y - e0.y, ny = -(e1.x - e0.x), len = std::hypot(nx, ny);
      nx /= len;
      ny /= len;
      auto range = [&](const worlds::TruckPoint* q, size_t n, double& lo, double& hi) {
        lo = std::numeric_limits<double>::infinity();
        hi = -lo;
        for (size_t k = 0; k < n; ++k) {
          double d = q[k].x * nx + q[k].y * ny;
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
      };
      double alo, ahi, blo, bhi;
      range(a, na, alo, ahi);
      range(b, nb, blo, bhi);
      best = std::max(best, std::max(blo - ahi, alo - bhi));
    }
  }
  return best;
}

TEST(TruckCollision, OutlineTestAgreesWithSeparatingAxes) {
  auto world = two_walls();
  TruckCollision c(world);
  sbb::Rng rng(7, 2);
  int touching = 0, apart = 0;
  for (int i = 0; i < 5000; ++i) {
    double th = rng.uniform(-kPi, kPi);
    TruckState s{rng.uniform(15.0, 90.0), rng.uniform(-90.0, 75.0), th + rng.uniform(-1.5, 1.5), th};
    Outline o = kinematic_outline(*world, s);
    int expected = -1;
    double closest = std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < world->walls.size() && expected < 0; ++k) {
      const worlds::TruckWall& w = world->walls[k];
      double d = std::min(sat_separation(o.semi.data(), 4, w.vertices.data(), w.vertices.size()),
                          sat_separation(o.cab.data(), 4, w.vertices.data(), w.vertices.size()));
      closest = std::min(closest, std::abs(d));
      if (d <= 0) expected = static_cast<int>(k);
    }
    if (closest < 1e-6) continue;  // grazing: either answer is fair
    EXPECT_EQ(c.outline_touching(s), expected) << "pose " << s.x << " " << s.y << " " << s.theta_c
                                               << " " << s.theta_s;
    (expected >= 0 ? touching : apart)++;
  }
  EXPECT_GT(touching, 300);
  EXPECT_GT(apart, 300);
}

TEST(TruckCollision, NoWallsNeverTouch) {
  auto world = worlds::parse_truck_world(
                   "[truck]\ncab_length = 6.0\nsemi_length = 14.0\nstep_distance = 1.0\n"
                   "steering_deg = [0.0, 30.0, -30.0]\nmax_steps = 600\n"
                   "[field]\nx = [0.0, 100.0]\ny = [-100.0, 100.0]\n",
                   "empty")
                   .world;
  TruckCollision c(world);
  EXPECT_EQ(c.outline_touching(TruckState{50, 0, 0, 0}), -1);
  EXPECT_EQ(c.rear_touching(TruckState{50, 0, 0, 0}), -1);
}

}  // namespace
}  // namespace truck
