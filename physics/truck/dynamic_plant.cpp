// physics/truck/dynamic_plant.cpp: the Bullet articulated vehicle of the
// dynamic plant: bodies, fifth-wheel pin, tyre and drive constraint rows, and
// the warm-started solver that steps them.
#include "physics/truck/dynamic_plant.h"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "physics/truck/truck_bullet.h"
#include "base/dmath.h"

namespace truck {

std::string bullet_version() {
  const int v = btGetVersion();
  return "Bullet " + std::to_string(v / 100) + "." + std::to_string(v % 100) +
         (sizeof(btScalar) == 8 ? " (double precision)" : " (single precision)");
}


DynamicGeometry dynamic_geometry(const worlds::TruckWorld& w, const DynamicParams& p) {
  DynamicGeometry g;
  g.cab_front_overhang = w.cab_front_overhang;
  if (!p.matched_geometry) {
    g.wheelbase = w.cab_length;
    g.semi_wheelbase = w.semi_length;
    return g;
  }
  double u = 0.0;
  for (double s : w.steering) u = std::max(u, std::abs(s));
  double r = w.step_distance;
  g.wheelbase = u > 0.0 ? r * dmath::sin(u) / dmath::atan(r * dmath::sin(u) / w.cab_length) : w.cab_length;
  const double lag = p.substep_lag_factor / std::max(p.substeps, 1);
  g.hitch_lead = p.hitch_lead_factor * r * dmath::cos(u);
  g.semi_wheelbase = w.semi_length + (p.semi_axle_extra_factor - lag) * r;
  g.rear_lead = (p.rear_lead_factor - lag) * r;
  return g;
}

namespace {

// The tyres of one body as constraint rows against the ground (see the
// header). Row kinds: a lateral tyre row (linear tyre, implicit) or the drive
// row (the axle's speed along the body axis held at a target).
class TyreConstraint final : public btTypedConstraint {
 public:
  struct Row {
    double local_x = 0.0;  // m, axle position on the body's axis (body frame)
    double fz = 0.0;       // N, static load of the axle
    bool steered = false;  // lateral row of the steered axle
    bool drive = false;    // the drive row (longitudinal)
  };

  TyreConstraint(btRigidBody& body, btRigidBody& ground, std::vector<Row> rows, double k,
                 double mu)
      : btTypedConstraint(D6_CONSTRAINT_TYPE, body, ground), rows_(std::move(rows)), k_(k),
        mu_(mu) {}

  void set_controls(double steer, double drive_speed) {
    cos_steer_ = dmath::cos(steer);
    sin_steer_ = dmath::sin(steer);
    drive_speed_ = drive_speed;
  }
  void getInfo1(btConstraintInfo1* info) override {
    info->m_numConstraintRows = static_cast<int>(rows_.size());
    info->nub = 0;
  }

  void getInfo2(btConstraintInfo2* info) override {
    const btRigidBody& b = getRigidBodyA();
    const btTransform& t = b.getCenterOfMassTransform();
    const btVector3 ex = t.getBasis().getColumn(0);  // body axis (forward)
    const btVector3 ey = t.getBasis().getColumn(1);  // body left
    const double dt = 1.0 / info->fps;
    const double cu = cos_steer_, su = sin_steer_;
    for (size_t i = 0; i < rows_.size(); ++i) {
      const Row& row = rows_[i];
      const int s = static_cast<int>(i) * info->rowskip;
      const btVector3 rel = ex * row.local_x;  // axle point - centre of mass
      const btVector3 roll = row.steered ? ex * cu + ey * su : ex;
      const btVector3 n = row.drive ? ex : (row.steered ? ey * cu - ex * su : ey);
      const btVector3 rxn = rel.cross(n);
      for (int k = 0; k < 3; ++k) {
        info->m_J1linearAxis[s + k] = n[k];
        info->m_J1angularAxis[s + k] = rxn[k];
      }
      const btVector3 v = b.getVelocityInLocalPoint(rel);
      const double limit = mu_ * row.fz * dt;
      info->m_lowerLimit[s] = -limit;
      info->m_upperLimit[s] = limit;
      if (row.drive) {
        info->m_constraintError[s] = drive_speed_;
        info->cfm[s] = 0.0;
        continue;
      }
      // Linear tyre F = -C v_lat / |v_long| as an implicit damper: for this
      // row alone the solver then gives the impulse -v_lat / (sum (1 + cfm))
      // with cfm = |v_long| / (C dt sum), sum = the row's inverse mass.
      const double v_long = roll.dot(v);
      const btVector3 ang = b.getInvInertiaTensorWorld() * rxn * b.getAngularFactor();
      const double sum = b.getInvMass() + rxn.dot(ang);
      const double stiffness = k_ * row.fz;  // C, N/rad
      info->m_constraintError[s] = 0.0;
      info->cfm[s] = std::min(0.5, std::abs(v_long) / (stiffness * dt * sum));
    }
  }

  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0.0; }

 private:
  std::vector<Row> rows_;
  double k_, mu_;
  double cos_steer_ = 1.0, sin_steer_ = 0.0, drive_speed_ = 0.0;
};

// The fifth wheel: the cab's and the semi's hitch points held together in
// the ground plane, two rows. The bodies' plane restriction (linear factor
// (1, 1, 0), angular factor (0, 0, 1)) already removes the other four degrees
// of freedom, so the three further rows of the btHingeConstraint this
// replaces (z and the two axis alignments) solved for nothing and cost a
// third of the solver's time. The rows point along and across the semi: the
// across row then works against the semi's tyre row in the same direction,
// and Gauss-Seidel reaches the converged answer in about 10 iterations
// instead of 40 with world x / y rows (docs/performance.md, "Truck").
// Position drift is corrected with Bullet's ERP, as the hinge's was.
class PlanarPin final : public btTypedConstraint {
 public:
  PlanarPin(btRigidBody& a, btRigidBody& b, double local_a, double local_b)
      : btTypedConstraint(POINT2POINT_CONSTRAINT_TYPE, a, b), local_a_(local_a), local_b_(local_b) {}

  void getInfo1(btConstraintInfo1* info) override {
    info->m_numConstraintRows = 2;
    info->nub = 0;
  }

  void getInfo2(btConstraintInfo2* info) override {
    const btTransform& ta = getRigidBodyA().getCenterOfMassTransform();
    const btTransform& tb = getRigidBodyB().getCenterOfMassTransform();
    const btVector3 ra = ta.getBasis().getColumn(0) * local_a_;  // hitch - centre of mass
    const btVector3 rb = tb.getBasis().getColumn(0) * local_b_;
    const btVector3 gap = (tb.getOrigin() + rb) - (ta.getOrigin() + ra);
    const double k = info->fps * info->erp;
    for (int r = 0; r < 2; ++r) {
      const int s = r * info->rowskip;
      const btVector3 n = tb.getBasis().getColumn(r);  // along, then across the semi
      const btVector3 ca = ra.cross(n), cb = rb.cross(n);
      for (int c = 0; c < 3; ++c) {
        info->m_J1linearAxis[s + c] = n[c];
        info->m_J1angularAxis[s + c] = ca[c];
        info->m_J2linearAxis[s + c] = -n[c];
        info->m_J2angularAxis[s + c] = -cb[c];
      }
      info->m_constraintError[s] = k * gap.dot(n);
    }
  }

  void setParam(int, btScalar, int) override {}
  btScalar getParam(int, int) const override { return 0.0; }

 private:
  double local_a_, local_b_;
};

// Bullet's sequential-impulse solver with warm-started constraint rows. Bullet
// warm-starts contacts but starts every joint row from a zero impulse, so
// the vehicle's rows (pin, tyres, drive), which change little from one
// Bullet step to the next, needed 20 iterations from scratch every step. This
// solver starts each row from its impulse at the end of the previous step
// (clamped to the row's current limits) and applies it to the bodies before
// the first iteration, exactly as Bullet's contact warm start does; the
// iterations then only correct it. The fixed point is the same projected
// Gauss-Seidel solution; only the start differs. (An early exit on Bullet's
// residual threshold, m_leastSquaresResidualThreshold, gained nothing over
// a fixed 8 iterations: docs/performance.md.) clear() forgets the impulses
// (reset).
class WarmStartSolver final : public btSequentialImpulseConstraintSolver {
 public:
  static constexpr int kMaxRows = 12;
  void clear() { impulses_.fill(0.0); }

 protected:
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                        btPersistentManifold** manifolds, int num_manifolds,
                                        btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info,
                                        btIDebugDraw* draw) override {
    btScalar r = btSequentialImpulseConstraintSolver::solveGroupCacheFriendlySetup(
        bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, draw);
    const int n = std::min(m_tmpSolverNonContactConstraintPool.size(), kMaxRows);
    for (int j = 0; j < n; ++j) {
      btSolverConstraint& c = m_tmpSolverNonContactConstraintPool[j];
      const double impulse = std::clamp(impulses_[static_cast<size_t>(j)],
                                        static_cast<double>(c.m_lowerLimit),
                                        static_cast<double>(c.m_upperLimit));
      c.m_appliedImpulse = impulse;
      btSolverBody& a = m_tmpSolverBodyPool[c.m_solverBodyIdA];
      btSolverBody& b = m_tmpSolverBodyPool[c.m_solverBodyIdB];
      a.internalApplyImpulse(c.m_contactNormal1 * a.internalGetInvMass(), c.m_angularComponentA,
                             impulse);
      b.internalApplyImpulse(c.m_contactNormal2 * b.internalGetInvMass(), c.m_angularComponentB,
                             impulse);
    }
    return r;
  }

  btScalar solveGroupCacheFriendlyFinish(btCollisionObject** bodies, int num_bodies,
                                         const btContactSolverInfo& info) override {
    const int n = std::min(m_tmpSolverNonContactConstraintPool.size(), kMaxRows);
    for (int j = 0; j < n; ++j)
      impulses_[static_cast<size_t>(j)] = m_tmpSolverNonContactConstraintPool[j].m_appliedImpulse;
    return btSequentialImpulseConstraintSolver::solveGroupCacheFriendlyFinish(bodies, num_bodies,
                                                                              info);
  }

 private:
  std::array<double, kMaxRows> impulses_{};
};

btRigidBody::btRigidBodyConstructionInfo body_info(double mass, btCollisionShape* shape,
                                                   double length, double width) {
  // Yaw inertia of a uniform box; roll and pitch are locked (angular factor).
  btVector3 inertia(1.0, 1.0, mass * (length * length + width * width) / 12.0);
  btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape, inertia);
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_friction = 0.0;
  info.m_restitution = 0.0;
  return info;
}

}  // namespace

struct DynamicPlant::Impl {
  std::shared_ptr<const worlds::TruckWorld> world;
  DynamicParams params;
  DynamicGeometry geom;

  // Body frames: origin at the centre of mass (the box centre), +x along the
  // body towards the cab's front. Positions on the axes (m):
  double cab_length = 0, semi_length = 0;          // box lengths
  double cab_rear_axle = 0, cab_front_axle = 0, cab_hitch = 0;
  double semi_hitch = 0, semi_axle = 0, semi_rear_point = 0;

  // Collision objects for the outline test only (contactPairTest runs the
  // pair's algorithm directly; nothing is in the broadphase). The vehicle is
  // stepped by calling the solver on its two bodies and three constraints
  // (substep()), not by a btDiscreteDynamicsWorld: a world step would also
  // update AABBs and the broadphase, build islands and sort the constraints
  // for a vehicle that has no contacts (~12% of a step, perf).
  btDefaultCollisionConfiguration config{bullet::small_pools()};
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld collision{&dispatcher, &broadphase, &config};
  WarmStartSolver solver;
  btContactSolverInfo solver_info;

  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0.0};
  std::unique_ptr<btRigidBody> ground;
  std::unique_ptr<btBoxShape> cab_shape, semi_shape;
  std::unique_ptr<btRigidBody> cab, semi;
  std::unique_ptr<PlanarPin> pin;
  std::unique_ptr<TyreConstraint> cab_tyres, semi_tyres;
  std::vector<std::unique_ptr<btCollisionShape>> wall_shapes;
  std::vector<std::unique_ptr<btRigidBody>> walls;
  std::array<btCollisionObject*, 2> bodies{};
  std::array<btTypedConstraint*, 3> constraints{};

  TruckState state;
  double max_gap = 0.0;  // largest pin gap during the last step, m

  // The bodies' headings (rad, continuous), integrated here with their
  // positions (move()).
  double cab_yaw = 0.0, semi_yaw = 0.0;

  btVector3 world_point(const btRigidBody& b, double local_x) const {
    return b.getCenterOfMassTransform()(btVector3(local_x, 0, 0));
  }
  // A body's pose: centre of mass at (x, y) at the prism's mid-height, long
  // axis at `yaw`.
  static void set_pose(btRigidBody& b, const btVector3& com, double yaw) {
    const double c = dmath::cos(yaw), s = dmath::sin(yaw);
    btTransform t;
    t.getBasis().setValue(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    t.setOrigin(btVector3(com.x(), com.y(), kPrismHeight / 2));
    b.setWorldTransform(t);
  }
  // Explicit (symplectic) Euler of a planar body over dt with the velocities
  // the solver left: what Bullet's integrateTransform does, in the plane
  // (its quaternion exponential map reduces to yaw += w dt about z).
  static void move(btRigidBody& b, double& yaw, double dt) {
    yaw += b.getAngularVelocity().z() * dt;
    set_pose(b, b.getCenterOfMassTransform().getOrigin() + b.getLinearVelocity() * dt, yaw);
  }
  // One Bullet step of `dt` seconds: Bullet's sequential-impulse solver on
  // the constraint rows, then the bodies moved with the new velocities. (No
  // gravity, forces or damping act, so btDiscreteDynamicsWorld's velocity
  // prediction would be the identity; its collision and island work is for
  // contacts the vehicle never has.)
  void substep(double dt) {
    solver_info.m_timeStep = dt;
    solver.solveGroup(bodies.data(), static_cast<int>(bodies.size()), nullptr, 0,
                      constraints.data(), static_cast<int>(constraints.size()), solver_info,
                      nullptr, &dispatcher);
    move(*cab, cab_yaw, dt);
    move(*semi, semi_yaw, dt);
  }
  void read_state() {
    btVector3 p = world_point(*semi, semi_rear_point);
    state.x = p.x();
    state.y = p.y();
    state.theta_c = cab_yaw;
    state.theta_s = semi_yaw;
  }

  // ---- construction, step by step (DynamicPlant's constructor) ----

  // Body layout along each axis, from the geometry.
  void lay_out() {
    const DynamicGeometry& g = geom;
    cab_length = g.cab_rear_overhang + g.wheelbase + g.cab_front_overhang;
    cab_rear_axle = -cab_length / 2 + g.cab_rear_overhang;
    cab_front_axle = cab_rear_axle + g.wheelbase;
    cab_hitch = cab_rear_axle + g.hitch_lead;
    semi_length = g.semi_rear_overhang + g.semi_wheelbase;
    semi_hitch = semi_length / 2;
    semi_axle = semi_hitch - g.semi_wheelbase;
    semi_rear_point = semi_axle + g.rear_lead;
  }

  // Static axle loads (N): the semi rests on its axle and the fifth wheel,
  // the cab on its two axles, carrying the fifth-wheel load at the hitch.
  struct AxleLoads {
    double semi = 0, kingpin = 0, front = 0, rear = 0;
  };
  AxleLoads axle_loads() const {
    const DynamicGeometry& g = geom;
    const double weight_s = params.semi_mass * kGravity, weight_c = params.cab_mass * kGravity;
    AxleLoads a;
    a.semi = weight_s * (semi_hitch - 0.0) / g.semi_wheelbase;
    a.kingpin = weight_s - a.semi;
    a.front = (weight_c * (0.0 - cab_rear_axle) + a.kingpin * g.hitch_lead) / g.wheelbase;
    a.rear = weight_c + a.kingpin - a.front;
    if (!(a.semi > 0 && a.kingpin > 0 && a.front > 0 && a.rear > 0))
      throw std::invalid_argument("truck dynamic plant: an axle carries no load (check the lengths)");
    return a;
  }

  // The ground plane and the walls: static, colliding with nothing (the tyre
  // rows meet the ground; a wall touch ends the episode).
  void add_ground_and_walls(const worlds::TruckWorld& w) {
    ground = std::make_unique<btRigidBody>(
        btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, &ground_shape));
    for (const worlds::TruckWall& wall : w.walls) {
      btTransform pose;
      wall_shapes.push_back(bullet::make_wall_shape(wall, pose));
      auto body = std::make_unique<btRigidBody>(
          btRigidBody::btRigidBodyConstructionInfo(0.0, nullptr, wall_shapes.back().get()));
      body->setWorldTransform(pose);
      body->setCollisionFlags(body->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
      walls.push_back(std::move(body));
    }
  }

  // The two bodies, planar: x, y and yaw only.
  void add_bodies(const worlds::TruckWorld& w) {
    cab_shape = bullet::make_box_prism(cab_length, w.cab_width);
    semi_shape = bullet::make_box_prism(semi_length, w.semi_width);
    cab = std::make_unique<btRigidBody>(
        body_info(params.cab_mass, cab_shape.get(), cab_length, w.cab_width));
    semi = std::make_unique<btRigidBody>(
        body_info(params.semi_mass, semi_shape.get(), semi_length, w.semi_width));
    for (btRigidBody* b : {cab.get(), semi.get()}) {
      b->setLinearFactor(btVector3(1, 1, 0));
      b->setAngularFactor(btVector3(0, 0, 1));
      b->setActivationState(DISABLE_DEACTIVATION);
      b->setFlags(b->getFlags() & ~BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
    }
    bodies = {cab.get(), semi.get()};
  }

  // The fifth wheel (a pin about the vertical axis) and the tyres: cab
  // front (steered), cab rear (lateral + drive), semi axle.
  void add_constraints(const AxleLoads& loads) {
    pin = std::make_unique<PlanarPin>(*cab, *semi, cab_hitch, semi_hitch);
    cab_tyres = std::make_unique<TyreConstraint>(
        *cab, *ground,
        std::vector<TyreConstraint::Row>{{cab_front_axle, loads.front, true, false},
                                         {cab_rear_axle, loads.rear, false, false},
                                         {cab_rear_axle, loads.rear, false, true}},
        params.cornering, params.friction);
    semi_tyres = std::make_unique<TyreConstraint>(
        *semi, *ground, std::vector<TyreConstraint::Row>{{semi_axle, loads.semi, false, false}},
        params.cornering, params.friction);
    // Solved in this order (Gauss-Seidel): the cab's rows, the pin, the
    // semi's row; with 6 iterations it is within 6 cm of the converged answer
    // where pin-first is 20 cm off.
    constraints = {cab_tyres.get(), pin.get(), semi_tyres.get()};
  }
};

DynamicPlant::DynamicPlant(std::shared_ptr<const worlds::TruckWorld> world,
                           const DynamicParams& params)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.world = std::move(world);
  m.params = params;
  const worlds::TruckWorld& w = *m.world;
  if (!(params.speed > 0.0) || params.substeps < 1 || params.solver_iterations < 1 ||
      !(params.cornering > 0.0) || !(params.friction > 0.0) || !(params.cab_mass > 0.0) ||
      !(params.semi_mass > 0.0))
    throw std::invalid_argument("truck dynamic plant: speed, substeps, solver iterations, "
                                "cornering, friction and masses must be positive");
  m.geom = dynamic_geometry(w, params);
  m.lay_out();
  const Impl::AxleLoads loads = m.axle_loads();

  // No gravity (the weight enters through the axle loads) and no forces.
  btContactSolverInfo& si = m.solver_info;
  si.m_numIterations = params.solver_iterations;
  si.m_solverMode = SOLVER_USE_WARMSTARTING | SOLVER_SIMD;  // fixed order (no randomising)

  m.add_ground_and_walls(w);
  m.add_bodies(w);
  m.add_constraints(loads);

  // One step and one touching contact query grow Bullet's arrays now, so
  // that step() and outline_touching() allocate nothing later.
  reset(TruckState{w.field_x_max / 2, 0.0, 0.0, 0.0});
  step(0);
  if (!m.walls.empty()) bullet::warm_up_contacts(m.collision, *m.walls[0], w.walls[0]);
  reset(TruckState{w.field_x_max / 2, 0.0, 0.0, 0.0});
}

DynamicPlant::~DynamicPlant() = default;

void DynamicPlant::reset(const TruckState& s) {
  Impl& m = *impl_;
  const DynamicGeometry& g = m.geom;
  auto e = [](double a) { return btVector3(dmath::cos(a), dmath::sin(a), 0.0); };
  auto perp = [](double a) { return btVector3(-dmath::sin(a), dmath::cos(a), 0.0); };

  // Positions from the reported rear point.
  btVector3 rear(s.x, s.y, 0.0);
  btVector3 axle = rear - e(s.theta_s) * g.rear_lead;
  btVector3 hitch = axle + e(s.theta_s) * g.semi_wheelbase;
  btVector3 semi_com = hitch - e(s.theta_s) * m.semi_hitch;
  btVector3 cab_rear = hitch - e(s.theta_c) * g.hitch_lead;
  btVector3 cab_com = cab_rear - e(s.theta_c) * m.cab_rear_axle;

  // Velocities: reversing straight at the commanded speed, no slip.
  const double v = m.params.speed;
  btVector3 v_cab = -e(s.theta_c) * v;
  btVector3 v_hitch = v_cab;
  double w_semi = v_hitch.dot(perp(s.theta_s)) / g.semi_wheelbase;
  btVector3 v_axle = e(s.theta_s) * v_hitch.dot(e(s.theta_s));
  btVector3 v_semi = v_axle + btVector3(0, 0, w_semi).cross(semi_com - axle);

  auto place = [&](btRigidBody& b, const btVector3& com, double heading, const btVector3& lin,
                   double ang) {
    Impl::set_pose(b, com, heading);
    b.setLinearVelocity(lin);
    b.setAngularVelocity(btVector3(0, 0, ang));
    b.clearForces();
    // The world inertia stays this one: rotations about z keep it (the
    // x and y inertias are equal).
    b.updateInertiaTensor();
  };
  place(*m.cab, cab_com, s.theta_c, v_cab, 0.0);
  place(*m.semi, semi_com, s.theta_s, v_semi, w_semi);
  m.cab_yaw = s.theta_c;
  m.semi_yaw = s.theta_s;

  m.solver.reset();
  m.solver.clear();
  m.cab_tyres->set_controls(0.0, -v);
  m.semi_tyres->set_controls(0.0, 0.0);
  m.max_gap = 0.0;
  m.state = s;
}

void DynamicPlant::step(int action) {
  step_angle(impl_->world->steering[static_cast<size_t>(action)]);
}

void DynamicPlant::step_angle(double u) {
  Impl& m = *impl_;
  const double v = m.params.speed;
  m.cab_tyres->set_controls(u, -v * dmath::cos(u));
  m.max_gap = 0.0;
  const double dt = m.world->step_distance / v / m.params.substeps;
  for (int i = 0; i < m.params.substeps; ++i) {
    m.substep(dt);
    double gap = (m.world_point(*m.cab, m.cab_hitch) - m.world_point(*m.semi, m.semi_hitch)).length();
    m.max_gap = std::max(m.max_gap, gap);
  }
  m.read_state();
}

const TruckState& DynamicPlant::state() const { return impl_->state; }
const DynamicGeometry& DynamicPlant::geometry() const { return impl_->geom; }
const DynamicParams& DynamicPlant::params() const { return impl_->params; }
double DynamicPlant::last_max_hinge_gap() const { return impl_->max_gap; }

int DynamicPlant::outline_touching() {
  Impl& m = *impl_;
  for (size_t i = 0; i < m.walls.size(); ++i) {
    btVector3 wlo, whi;
    m.walls[i]->getAabb(wlo, whi);
    for (btRigidBody* b : {m.semi.get(), m.cab.get()}) {
      btVector3 lo, hi;
      b->getAabb(lo, hi);
      if (hi.x() < wlo.x() || lo.x() > whi.x() || hi.y() < wlo.y() || lo.y() > whi.y()) continue;
      if (bullet::touching(m.collision, *b, *m.walls[i])) return static_cast<int>(i);
    }
  }
  return -1;
}

}  // namespace truck
