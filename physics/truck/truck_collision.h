// physics/truck/truck_collision.h: wall contact for the kinematic plant. The
// walls, the cab and the semi are Bullet collision objects (prisms with the
// vehicle's outline, docs/truck.md); two tests:
//
//   rear     (default, as in the thesis) the rear point (x, y) of the semi
//            inside or on a wall. Exact and cheap (worlds::wall_containing);
//            tests/physics/truck check it against Bullet's contact of a
//            point-sized sphere.
//   outline  ([domain] full_outline = true) any part of the cab's or the
//            semi's outline rectangle touching a wall, by Bullet's narrow
//            phase, after a bounding-box check.
//
// The outline (ours; the thesis gives lengths only): the semi is a rectangle
// from its rear end to the hitch (semi_length x semi_width); the cab a
// rectangle from the hitch to cab_front_overhang ahead of the front axle
// ((cab_length + cab_front_overhang) x cab_width). Bullet stays in the .cpp.
#pragma once

#include <array>
#include <memory>

#include "physics/truck/truck_rules.h"
#include "worlds/truck_world.h"

namespace truck {

// The vehicle's outline at a state: corner points, counter-clockwise.
struct Outline {
  std::array<worlds::TruckPoint, 4> semi;
  std::array<worlds::TruckPoint, 4> cab;
};

// The kinematic plant's outline at `s` (see above).
Outline kinematic_outline(const worlds::TruckWorld& world, const TruckState& s);

// Bullet collision objects for one world. Not thread-safe (queries move the
// outline objects); one per episode.
class TruckCollision {
 public:
  explicit TruckCollision(std::shared_ptr<const worlds::TruckWorld> world);
  ~TruckCollision();
  TruckCollision(const TruckCollision&) = delete;
  TruckCollision& operator=(const TruckCollision&) = delete;

  // The rear test: index of the first wall containing the rear point, or -1.
  int rear_touching(const TruckState& s) const {
    return worlds::wall_containing(*world_, {s.x, s.y});
  }

  // The outline test by Bullet: index of the first wall that the cab or the
  // semi outline at `s` touches, or -1. Allocation-free after construction.
  int outline_touching(const TruckState& s);

  // Bullet's verdict on the rear point: index of the first wall touched by a
  // sphere of radius kRearProbeRadius centred at (x, y, 1 m), or -1. For
  // checking rear_touching against Bullet; not used by the plant.
  int rear_probe_touching(double x, double y);

 private:
  struct Impl;
  std::shared_ptr<const worlds::TruckWorld> world_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace truck
