// physics/truck/truck_domain.cpp: the truck domain's registry functions.
#include "physics/truck/truck_domain.h"

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <stdexcept>
#include <string>

#include "physics/truck/truck_draw.h"
#include "physics/truck/truck_task.h"
#include "base/format.h"
#include "worlds/truck_world.h"

namespace truck {
namespace {

bool recognizes(const std::filesystem::path& world) { return worlds::is_truck_world_file(world); }

worlds::LoadedTruckWorld load(const std::filesystem::path& file, std::ostream* err) {
  worlds::LoadedTruckWorld l = worlds::load_truck_world(file);
  if (err)
    for (const std::string& w : l.warnings) *err << "warning: " << w << "\n";
  return l;
}

Plant plant_by_name(const std::string& name) {
  if (name.empty() || name == "kinematic") return Plant::kinematic;
  if (name == "dynamic") return Plant::dynamic;
  throw std::runtime_error("unknown truck plant \"" + name + "\" (expected kinematic or dynamic)");
}

std::unique_ptr<sbb::Task> make_task(sbb::ConfigTable& t, const sbb::Config&) {
  std::string world = t.existing_file("world", "the truck world file", "data/worlds/thesis.truck");
  TaskOptions o;
  o.plant = plant_by_name(t.choice("plant", "kinematic", {"kinematic", "dynamic"}));
  o.full_outline = t.boolean("full_outline", false);
  o.spatiotemporal_theta =
      t.number("spatiotemporal_theta_deg", kSpatiotemporalThetaDefault / kDegree, 1e-6, 180.0) *
      kDegree;
  DynamicParams& d = o.dynamic;
  d.speed = t.number("dynamic_speed", d.speed, 1e-3, 20.0);
  d.substeps = static_cast<int>(t.integer("dynamic_substeps", d.substeps, 1, 10000));
  d.solver_iterations =
      static_cast<int>(t.integer("dynamic_solver_iterations", d.solver_iterations, 1, 1000));
  d.cornering = t.number("dynamic_cornering", d.cornering, 1e-3, 1e6);
  d.friction = t.number("dynamic_friction", d.friction, 1e-3, 10.0);
  d.cab_mass = t.number("dynamic_cab_mass", d.cab_mass, 1.0, 1e6);
  d.semi_mass = t.number("dynamic_semi_mass", d.semi_mass, 1.0, 1e6);
  d.matched_geometry = t.choice("dynamic_geometry", "matched", {"matched", "literal"}) == "matched";
  return make_truck_task(load(world, nullptr).world, o);
}

std::string g(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

void check_world(const std::filesystem::path& file, std::ostream& out, std::ostream& err) {
  worlds::LoadedTruckWorld l = load(file, &err);
  const worlds::TruckWorld& w = *l.world;
  out << w.file_name << ": truck world";
  if (!w.description.empty()) out << " \"" << w.description << "\"";
  out << "\n";
  out << "  vehicle: cab " << g(w.cab_length) << " m (hitch to front axle), semi "
      << g(w.semi_length) << " m (rear to hitch); outline widths " << g(w.cab_width) << " / "
      << g(w.semi_width) << " m, cab front overhang " << g(w.cab_front_overhang) << " m\n";
  out << "  step: " << g(w.step_distance) << " m, steering";
  for (size_t i = 0; i < w.steering.size(); ++i)
    out << (i ? ", " : " ") << "[" << i << "] " << g(w.steering[i] / kDegree) << " deg";
  out << "; Dmax " << w.max_steps << "\n";
  out << "  field: x in (" << g(w.field_x_min) << ", " << g(w.field_x_max) << "), y in ("
      << g(w.field_y_min) << ", " << g(w.field_y_max) << ") m\n";
  out << "  walls: " << w.walls.size() << "\n";
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const worlds::TruckWall& wall = w.walls[i];
    out << "    wall[" << i << "] (line " << wall.line << "): ";
    if (wall.rectangle) {
      out << "rectangle x [" << g(wall.lo.x) << ", " << g(wall.hi.x) << "], y [" << g(wall.lo.y)
          << ", " << g(wall.hi.y) << "]\n";
    } else {
      out << "polygon";
      for (const worlds::TruckPoint& p : wall.vertices) out << " (" << g(p.x) << ", " << g(p.y) << ")";
      out << "\n";
    }
  }
  out << "  dock: the origin; solved when |x|, |y| < " << g(kDockTolerance) << " m and |theta_s| < "
      << g(kSolvedThetaMax / kDegree) << " deg at the end\n";
  // How often the straight-line rule of the evaluation sets rejects a start.
  sbb::Rng rng(1, 1);
  int clear = 0;
  const int n = 10000;
  for (int i = 0; i < n; ++i) clear += straight_path_clear(w, sample_start(w, rng)) ? 1 : 0;
  out << "  starts: " << g(100.0 * clear / n)
      << "% of drawn starts keep a straight reversing path clear of the walls (the "
         "evaluation sets' rule)\n";
}

void draw_world(const std::filesystem::path& file, const std::filesystem::path& out,
                const physics::Trajectory* trajectory) {
  worlds::LoadedTruckWorld l = load(file, nullptr);
  draw_truck_world(*l.world, out, trajectory);
}

// One CSV number that parses back to the same double.
std::string csv(double v) { return sbb::format_number(v); }

void step(const physics::StepOptions& o, std::ostream& out, std::ostream& err) {
  worlds::LoadedTruckWorld l = load(o.world, &err);
  const worlds::TruckWorld& w = *l.world;
  if (o.start.size() != 3 && o.start.size() != 4)
    throw std::runtime_error("--start: expected X,Y,THETA_S[,THETA_C] (metres, radians), got " +
                             std::to_string(o.start.size()) + " values");
  for (double v : o.start)
    if (!std::isfinite(v)) throw std::runtime_error("--start: expected finite numbers");
  TruckState s{o.start[0], o.start[1], o.start.size() == 4 ? o.start[3] : o.start[2], o.start[2]};
  if (!(s.x > 0.0))
    throw std::runtime_error("--start: expected X > 0 (the truck starts on the +x side of the dock)");
  int inside = worlds::wall_containing(w, {s.x, s.y});
  if (inside >= 0)
    throw std::runtime_error("--start: (" + g(s.x) + ", " + g(s.y) + ") is inside wall[" +
                             std::to_string(inside) + "] (" + w.file_name + ":" +
                             std::to_string(w.walls[static_cast<size_t>(inside)].line) + ")");
  if (jackknifed(s))
    throw std::runtime_error("--start: THETA_C - THETA_S is beyond 90 degrees (a jackknife)");
  std::string meanings;
  for (size_t a = 0; a < w.steering.size(); ++a)
    meanings += (a ? ", " : "") + std::to_string(a) + " steers " +
                sbb::format_number(std::round(w.steering[a] * 180.0 / kPi * 1e9) / 1e9) +
                " degrees";
  physics::check_step_actions(o, static_cast<int>(w.steering.size()), meanings);

  TaskOptions opt;
  opt.plant = plant_by_name(o.plant);
  std::unique_ptr<sbb::Task> task = make_truck_task(l.world, opt);
  std::unique_ptr<sbb::Episode> ep = task->make_episode();
  ep->reset(make_point(s), task->evaluation_mode(), nullptr);

  out << "step,action,x,y,theta_c,theta_s,reward,terminal,reason\n";
  auto row = [&](size_t k, int action, double reward, bool terminal, const char* reason) {
    std::span<const double> v = ep->observation();
    out << k << "," << action << "," << csv(v[0]) << "," << csv(v[1]) << "," << csv(v[2]) << ","
        << csv(v[3]) << "," << csv(reward) << "," << (terminal ? 1 : 0) << "," << reason << "\n";
  };
  if (o.actions.empty()) {
    sbb::Outcome res = ep->finish(nullptr);
    row(0, -1, res.G, false, kEndReasonNames[res.reason]);
    return;
  }
  row(0, -1, 0.0, false, "");
  for (size_t i = 0; i < o.actions.size(); ++i) {
    sbb::Step st = ep->step(o.actions[i]);
    bool ended = st.terminated || st.truncated;
    bool last = ended || i + 1 == o.actions.size();
    if (!last) {
      row(i + 1, o.actions[i], 0.0, false, "");
      continue;
    }
    sbb::Outcome res = ep->finish(nullptr);
    row(i + 1, o.actions[i], res.G, ended, kEndReasonNames[res.reason]);
    if (ended && i + 1 < o.actions.size())
      err << "note: the episode ended (" << kEndReasonNames[res.reason] << ") after " << i + 1
          << " steps; " << o.actions.size() - i - 1 << " remaining actions were not played\n";
    return;
  }
}

}  // namespace

physics::Domain domain() {
  return {"truck",
          "truck reversal with a wall (thesis 4.2, 5.3): kinematic or Bullet dynamic plant",
          recognizes,
          make_task,
          check_world,
          draw_world,
          step};
}

}  // namespace truck
