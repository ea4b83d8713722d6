// physics/truck/truck_bullet.h: Bullet helpers shared by the truck's
// collision tests (truck_collision.cpp) and the dynamic plant
// (dynamic_plant.cpp): wall and box prisms, small collision pools, and the
// "do these two objects touch" query. Internal to physics/truck/: the only
// truck header that includes Bullet (double precision, BT_USE_DOUBLE_PRECISION
// from the bullet-float64 pkg-config flags).
#pragma once

#include <btBulletCollisionCommon.h>

#include <memory>

#include "physics/truck/truck_constants.h"
#include "worlds/truck_world.h"

namespace truck::bullet {

static_assert(sizeof(btScalar) == sizeof(double),
              "the truck plants need Bullet's double-precision build (bullet-float64)");

// A wall as a prism from z = 0 to kPrismHeight, with zero collision margin so
// that its faces are exactly the wall's edges: a btBoxShape for rectangles, a
// btConvexHullShape (vertices relative to their centroid) for polygons.
// `pose` receives the shape's world transform.
inline std::unique_ptr<btCollisionShape> make_wall_shape(const worlds::TruckWall& w,
                                                         btTransform& pose) {
  pose.setIdentity();
  if (w.rectangle) {
    auto box = std::make_unique<btBoxShape>(btVector3((w.hi.x - w.lo.x) / 2, (w.hi.y - w.lo.y) / 2,
                                                      kPrismHeight / 2));
    box->setMargin(0.0);
    pose.setOrigin(btVector3((w.lo.x + w.hi.x) / 2, (w.lo.y + w.hi.y) / 2, kPrismHeight / 2));
    return box;
  }
  double cx = 0.0, cy = 0.0;
  for (const worlds::TruckPoint& p : w.vertices) {
    cx += p.x;
    cy += p.y;
  }
  cx /= static_cast<double>(w.vertices.size());
  cy /= static_cast<double>(w.vertices.size());
  auto hull = std::make_unique<btConvexHullShape>();
  for (const worlds::TruckPoint& p : w.vertices) {
    hull->addPoint(btVector3(p.x - cx, p.y - cy, 0.0), false);
    hull->addPoint(btVector3(p.x - cx, p.y - cy, kPrismHeight), false);
  }
  hull->recalcLocalAabb();
  hull->setMargin(0.0);
  pose.setOrigin(btVector3(cx, cy, 0.0));
  return hull;
}

// A box prism of the given length and width (z from 0 to kPrismHeight), zero
// margin, centred on its local origin.
inline std::unique_ptr<btBoxShape> make_box_prism(double length, double width) {
  auto box = std::make_unique<btBoxShape>(btVector3(length / 2, width / 2, kPrismHeight / 2));
  box->setMargin(0.0);
  return box;
}

// The pose of a box prism whose centre is at (x, y) and whose long axis
// points at `heading` (rad from +x).
inline btTransform planar_pose(double x, double y, double heading) {
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(x, y, kPrismHeight / 2));
  t.setRotation(btQuaternion(btVector3(0, 0, 1), heading));
  return t;
}

// Collision pools sized for a handful of objects (Bullet's defaults reserve
// thousands of manifolds and algorithms per world).
inline btDefaultCollisionConstructionInfo small_pools() {
  btDefaultCollisionConstructionInfo info;
  info.m_defaultMaxPersistentManifoldPoolSize = 32;
  info.m_defaultMaxCollisionAlgorithmPoolSize = 32;
  return info;
}

// True if Bullet's narrow phase finds `a` and `b` touching or overlapping
// (a contact point at distance <= 0). Neither needs to be in `world`; its
// dispatcher runs the pair's algorithm (box-box, GJK/EPA, sphere-box, ...).
inline bool touching(btCollisionWorld& world, btCollisionObject& a, btCollisionObject& b) {
  struct AnyContact : btCollisionWorld::ContactResultCallback {
    bool hit = false;
    btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper*, int, int,
                             const btCollisionObjectWrapper*, int, int) override {
      if (cp.getDistance() <= 0.0) hit = true;
      return 0.0;
    }
  } cb;
  world.contactPairTest(&a, &b, cb);
  return cb.hit;
}

// Grows `world`'s dispatcher arrays once (a touching query adds a manifold
// slot the first time), so that later queries allocate nothing: a tiny
// sphere on `wall`'s first vertex against `wall_object`.
inline void warm_up_contacts(btCollisionWorld& world, btCollisionObject& wall_object,
                             const worlds::TruckWall& wall) {
  btSphereShape probe_shape(kRearProbeRadius);
  btCollisionObject probe;
  probe.setCollisionShape(&probe_shape);
  btTransform t;
  t.setIdentity();
  t.setOrigin(btVector3(wall.vertices[0].x, wall.vertices[0].y, 1.0));
  probe.setWorldTransform(t);
  touching(world, probe, wall_object);
}

}  // namespace truck::bullet
