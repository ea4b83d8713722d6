// physics/truck/kinematic_plant.h: the `kinematic` plant, the thesis's
// truck (Nguyen & Widrow's semi-cab as in Koza 1992, thesis Section 4.2):
// one step is KINEMATICS.md's map, term for term, on a small state given the
// immutable world. Contact with the walls is tested by truck_collision.h.
//
//   A  = r cos u,  B = A cos(theta_c - theta_s),  C = A sin(theta_c - theta_s)
//   x' = x - B cos theta_s          y' = y - B sin theta_s
//   theta_c' = theta_c - atan2(r sin u, dc)
//   theta_s' = theta_s - atan2(C, ds)
//
// All terms use the state at time t. The per-action terms (A, atan2(r sin u,
// dc)) are computed once per world, in exactly the form above.
#pragma once

#include <array>
#include <cmath>

#include "base/dmath.h"
#include "physics/truck/truck_rules.h"
#include "worlds/truck_world.h"

namespace truck {

// Largest steering set a world may have (worlds/truck_world.h).
inline constexpr int kMaxActions = 16;

// The kinematic plant's constants, derived once from a world.
struct KinematicModel {
  double r = 1.0;    // m per step
  double dc = 6.0;   // m, hitch to front axle
  double ds = 14.0;  // m, rear end to hitch
  int num_actions = 0;
  std::array<double, kMaxActions> a{};        // A = r cos u_i, m
  std::array<double, kMaxActions> dtheta_c{};  // atan2(r sin u_i, dc), rad

  KinematicModel() = default;
  explicit KinematicModel(const worlds::TruckWorld& w)
      : r(w.step_distance), dc(w.cab_length), ds(w.semi_length),
        num_actions(static_cast<int>(w.steering.size())) {
    for (int i = 0; i < num_actions; ++i) {
      double u = w.steering[static_cast<size_t>(i)];
      a[static_cast<size_t>(i)] = r * dmath::cos(u);
      dtheta_c[static_cast<size_t>(i)] = dmath::atan2(r * dmath::sin(u), dc);
    }
  }
};

// One step of the map under action `action` (0 <= action < num_actions).
// Allocation-free; the same inputs give the same output bit for bit.
// (The sines and cosines of phi and theta_s come from one 2-lane call, and
// atan2 is the 3.5-ULP form: base/dmath.h; the step's own error is many
// orders larger.)
inline TruckState kinematic_step(const KinematicModel& m, const TruckState& s, int action) {
  const double A = m.a[static_cast<size_t>(action)];
  const double phi = s.theta_c - s.theta_s;
  const dmath::SinCos2 t = dmath::sincos35(phi, s.theta_s);
  const double B = A * t.cos_a;
  const double C = A * t.sin_a;
  return {s.x - B * t.cos_b, s.y - B * t.sin_b,
          s.theta_c - m.dtheta_c[static_cast<size_t>(action)], s.theta_s - dmath::atan2_35(C, m.ds)};
}

// kinematic_step on n <= kMaxBatch states at once (actions[i] for in[i]):
// the same results bit for bit, the sines, cosines and atan2 of all of
// them in SIMD lanes (dmath::sincos35_n, atan2_35_n). Allocation-free.
inline constexpr int kMaxBatch = 32;

// kMaxBatch states on the stack, left uninitialised (each is written before
// it is read): TruckState's member defaults would zero 1 KB on every call.
struct StateBatch {
  StateBatch() {}
  union {
    TruckState at[kMaxBatch];
  };
};

inline void kinematic_step_many(const KinematicModel& m, const TruckState* in, const int* actions,
                                int n, TruckState* out) {
  double angles[2 * kMaxBatch], sines[2 * kMaxBatch], cosines[2 * kMaxBatch];
  double B[kMaxBatch], C[kMaxBatch], ds[kMaxBatch], turn[kMaxBatch];
  for (int i = 0; i < n; ++i) {
    angles[i] = in[i].theta_c - in[i].theta_s;  // phi
    angles[n + i] = in[i].theta_s;
  }
  dmath::sincos35_n(angles, 2 * n, sines, cosines);
  for (int i = 0; i < n; ++i) {
    const double A = m.a[static_cast<size_t>(actions[i])];
    B[i] = A * cosines[i];
    C[i] = A * sines[i];
    ds[i] = m.ds;
  }
  dmath::atan2_35_n(C, ds, n, turn);
  for (int i = 0; i < n; ++i) {
    const TruckState& s = in[i];
    out[i] = {s.x - B[i] * cosines[n + i], s.y - B[i] * sines[n + i],
              s.theta_c - m.dtheta_c[static_cast<size_t>(actions[i])], s.theta_s - turn[i]};
  }
}

// One step of the map under the steering angle `u` (rad, |u| < pi/2), the
// continuous action (thesis Appendix A): the same map with A = r cos u and
// atan2(r sin u, dc) computed for this u, in the same form as
// KinematicModel's, so a world angle gives the discrete step bit for bit.
inline TruckState kinematic_step_angle(const KinematicModel& m, const TruckState& s, double u) {
  const double A = m.r * dmath::cos(u);
  const double phi = s.theta_c - s.theta_s;
  const dmath::SinCos2 t = dmath::sincos35(phi, s.theta_s);
  const double B = A * t.cos_a;
  const double C = A * t.sin_a;
  return {s.x - B * t.cos_b, s.y - B * t.sin_b,
          s.theta_c - dmath::atan2(m.r * dmath::sin(u), m.dc), s.theta_s - dmath::atan2_35(C, m.ds)};
}

}  // namespace truck
