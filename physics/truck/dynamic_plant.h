// physics/truck/dynamic_plant.h: the `dynamic` plant, a Bullet articulated
// tractor-semitrailer reversing at a constant commanded speed.
//
//   bodies   the cab and the semi, rigid boxes (btRigidBody) restricted to the
//            ground plane (x, y, yaw), joined at the fifth wheel by a pin
//            about the vertical axis (PlanarPin in the .cpp: two rows);
//   tyres    our own constraint rows (TyreConstraint in the .cpp), solved by
//            Bullet's sequential-impulse solver with the pin, every row
//            warm-started from the previous Bullet step: per axle a
//            lateral row that gives a linear tyre (force = -C * slip angle,
//            C = k * Fz), implicit so that it is stable at any time step,
//            clamped at mu * Fz; the cab's front axle is steered;
//   drive    a velocity row at the cab's rear (driven) axle that holds the
//            front wheels' speed at the commanded speed (traction-limited);
//   ground   a static btStaticPlaneShape body, the other side of every tyre row;
//   stepping solveGroup on the 2 bodies and 3 constraints and an explicit
//            Euler move per Bullet step (no btDiscreteDynamicsWorld: the
//            vehicle has no contacts);
//   walls    static bodies (no contact response: a touch ends the episode);
//            the full-outline test asks Bullet's narrow phase about the cab
//            and semi bodies, the rear test tests the reported rear point.
//
// Values (masses, tyres, speed, substeps) are in truck_constants.h and
// docs/truck.md, which also derives the "matched" geometry: the offsets that
// make this continuous vehicle follow the kinematic plant's first-order map.
// reset() restores every piece of simulator state, so the same episode
// gives the same result bit for bit whatever ran before.
#pragma once

#include <memory>

#include "physics/truck/truck_constants.h"
#include "physics/truck/truck_rules.h"
#include "worlds/truck_world.h"

namespace truck {

// The physical vehicle's geometry, derived from the world's lengths (m).
// Lengths along each body's axis; "ahead" means towards the cab's front.
struct DynamicGeometry {
  double wheelbase = 6.0;         // L, cab rear axle to front axle
  double hitch_lead = 0.0;        // e, hitch ahead of the cab's rear axle
  double semi_wheelbase = 14.0;   // Ls, hitch to the semi's axle
  double rear_lead = 0.0;         // f, reported rear point ahead of the semi axle
  double cab_rear_overhang = 0.5;   // cab body behind its rear axle
  double cab_front_overhang = 1.0;  // cab body ahead of its front axle
  double semi_rear_overhang = 0.5;  // semi body behind its axle
};

// Settings of the dynamic plant ([domain] keys dynamic_*, docs/truck.md).
struct DynamicParams {
  double speed = kReferenceSpeed;              // m/s of the front wheels, (0, 20]
  int substeps = kDynamicSubsteps;             // Bullet steps per 1-m step, [1, 10000]
  int solver_iterations = kSolverIterations;   // sequential-impulse iterations, [1, 1000]
  double cornering = kCorneringCoefficient;    // k, 1/rad, (0, 1e6]
  double friction = kTyreFriction;             // mu, (0, 10]
  double cab_mass = kCabMass;                  // kg, > 0
  double semi_mass = kSemiMass;                // kg, > 0
  bool matched_geometry = true;                // see dynamic_geometry()
  // The matched geometry's offsets, in units of the step distance r (see
  // dynamic_geometry()); each in [-2, 2].
  double hitch_lead_factor = kHitchLeadFactor;
  double semi_axle_extra_factor = kSemiAxleExtraFactor;
  double rear_lead_factor = kRearPointLeadFactor;
  double substep_lag_factor = kSubstepLagFactor;
};

// The vehicle's geometry for `params`. With params.matched_geometry (the
// default), the geometry that tracks the kinematic plant (docs/truck.md),
// with u the largest steering angle, n = substeps and lag =
// substep_lag_factor / n:
//   L  = r sin u / atan(r sin u / dc)   (a full-lock step turns the cab
//                                        exactly as the map does)
//   e  = hitch_lead_factor r cos u
//   Ls = ds + (semi_axle_extra_factor - lag) r
//   f  = (rear_lead_factor - lag) r
// Without: the thesis's lengths taken literally (L = dc, e = 0, Ls = ds,
// f = 0).
DynamicGeometry dynamic_geometry(const worlds::TruckWorld& world, const DynamicParams& params);

// The Bullet library this build links, "Bullet 3.24 (double precision)"
// (run files' provenance).
std::string bullet_version();

// One Bullet world with the vehicle. Not thread-safe; one per episode.
class DynamicPlant {
 public:
  DynamicPlant(std::shared_ptr<const worlds::TruckWorld> world, const DynamicParams& params);
  ~DynamicPlant();
  DynamicPlant(const DynamicPlant&) = delete;
  DynamicPlant& operator=(const DynamicPlant&) = delete;

  // Places the vehicle at `s` (reported rear point, headings) moving
  // backwards at the commanded speed with its wheels straight and no slip,
  // and clears all solver and collision state.
  void reset(const TruckState& s);

  // Steers the front wheels to the world's steering[action] and simulates one
  // step (step_distance of front-wheel travel at the commanded speed:
  // `substeps` Bullet steps of step_distance / speed / substeps seconds).
  // Allocation-free.
  void step(int action);

  // The same step with the front wheels at angle `u` (rad, |u| < pi/2), the
  // continuous action. The matched geometry stays the one derived from the
  // world's largest steering angle. Allocation-free.
  void step_angle(double u);

  // The reported state: the rear point (semi axle + rear_lead) and both
  // headings, continuous (unwrapped) across steps.
  const TruckState& state() const;

  // Bullet's narrow phase on the cab and semi bodies against every wall:
  // index of the first wall touched, or -1.
  int outline_touching();

  const DynamicGeometry& geometry() const;
  const DynamicParams& params() const;

  // Largest gap (m) between the cab's and the semi's hitch points seen
  // during the last step (the pin's drift), for tests and docs.
  double last_max_hinge_gap() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace truck
