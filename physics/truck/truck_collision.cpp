// physics/truck/truck_collision.cpp: the kinematic plant's Bullet collision
// objects and its two wall tests.
#include "physics/truck/truck_collision.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "physics/truck/truck_bullet.h"
#include "base/dmath.h"

namespace truck {

Outline kinematic_outline(const worlds::TruckWorld& w, const TruckState& s) {
  auto rect = [](double x0, double y0, double heading, double length, double width) {
    double c = dmath::cos(heading), sn = dmath::sin(heading);
    double hx = -sn * width / 2, hy = c * width / 2;  // half-width, to the left
    double ex = c * length, ey = sn * length;
    return std::array<worlds::TruckPoint, 4>{worlds::TruckPoint{x0 - hx, y0 - hy},
                                             worlds::TruckPoint{x0 + ex - hx, y0 + ey - hy},
                                             worlds::TruckPoint{x0 + ex + hx, y0 + ey + hy},
                                             worlds::TruckPoint{x0 + hx, y0 + hy}};
  };
  Outline o;
  o.semi = rect(s.x, s.y, s.theta_s, w.semi_length, w.semi_width);
  double hitch_x = s.x + w.semi_length * dmath::cos(s.theta_s);
  double hitch_y = s.y + w.semi_length * dmath::sin(s.theta_s);
  o.cab = rect(hitch_x, hitch_y, s.theta_c, w.cab_length + w.cab_front_overhang, w.cab_width);
  return o;
}

struct TruckCollision::Impl {
  btDefaultCollisionConfiguration config{bullet::small_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};

  std::vector<std::unique_ptr<btCollisionShape>> wall_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> walls;
  std::unique_ptr<btBoxShape> semi_shape, cab_shape;
  btCollisionObject semi, cab;
  btSphereShape probe_shape{kRearProbeRadius};
  btCollisionObject probe;
};

TruckCollision::TruckCollision(std::shared_ptr<const worlds::TruckWorld> world)
    : world_(std::move(world)), impl_(std::make_unique<Impl>()) {
  const worlds::TruckWorld& w = *world_;
  for (const worlds::TruckWall& wall : w.walls) {
    btTransform pose;
    impl_->wall_shapes.push_back(bullet::make_wall_shape(wall, pose));
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(impl_->wall_shapes.back().get());
    obj->setWorldTransform(pose);
    impl_->walls.push_back(std::move(obj));
  }
  impl_->semi_shape = bullet::make_box_prism(w.semi_length, w.semi_width);
  impl_->cab_shape = bullet::make_box_prism(w.cab_length + w.cab_front_overhang, w.cab_width);
  impl_->semi.setCollisionShape(impl_->semi_shape.get());
  impl_->cab.setCollisionShape(impl_->cab_shape.get());
  impl_->probe.setCollisionShape(&impl_->probe_shape);
  if (!w.walls.empty()) bullet::warm_up_contacts(impl_->world, *impl_->walls[0], w.walls[0]);
}

TruckCollision::~TruckCollision() = default;

int TruckCollision::outline_touching(const TruckState& s) {
  const worlds::TruckWorld& w = *world_;
  if (w.walls.empty()) return -1;
  Outline o = kinematic_outline(w, s);
  // Bounding box of the whole vehicle: most steps stop here.
  worlds::TruckPoint lo = o.semi[0], hi = o.semi[0];
  for (const auto* poly : {&o.semi, &o.cab})
    for (const worlds::TruckPoint& p : *poly) {
      lo.x = std::min(lo.x, p.x);
      lo.y = std::min(lo.y, p.y);
      hi.x = std::max(hi.x, p.x);
      hi.y = std::max(hi.y, p.y);
    }
  bool posed = false;
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const worlds::TruckWall& wall = w.walls[i];
    if (hi.x < wall.lo.x || lo.x > wall.hi.x || hi.y < wall.lo.y || lo.y > wall.hi.y) continue;
    if (!posed) {
      double cs = dmath::cos(s.theta_s), ss = dmath::sin(s.theta_s);
      double cc = dmath::cos(s.theta_c), sc = dmath::sin(s.theta_c);
      double hx = s.x + w.semi_length * cs, hy = s.y + w.semi_length * ss;
      impl_->semi.setWorldTransform(bullet::planar_pose(
          s.x + w.semi_length / 2 * cs, s.y + w.semi_length / 2 * ss, s.theta_s));
      double half_cab = (w.cab_length + w.cab_front_overhang) / 2;
      impl_->cab.setWorldTransform(
          bullet::planar_pose(hx + half_cab * cc, hy + half_cab * sc, s.theta_c));
      posed = true;
    }
    if (bullet::touching(impl_->world, impl_->semi, *impl_->walls[i]) ||
        bullet::touching(impl_->world, impl_->cab, *impl_->walls[i]))
      return static_cast<int>(i);
  }
  return -1;
}

int TruckCollision::rear_probe_touching(double x, double y) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(x, y, 1.0));
  impl_->probe.setWorldTransform(t);
  for (size_t i = 0; i < impl_->walls.size(); ++i)
    if (bullet::touching(impl_->world, impl_->probe, *impl_->walls[i])) return static_cast<int>(i);
  return -1;
}

}  // namespace truck
