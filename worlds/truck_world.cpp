// worlds/truck_world.cpp: parsing and validating .truck files (TOML via
// the project's one TOML table reader, sbb::ConfigTable) into the immutable TruckWorld, and the wall geometry tests.
#include "worlds/truck_world.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include "base/config.h"
#include "base/format.h"
#include "worlds/maze.h"
#include "worlds/world_error.h"
#include "base/dmath.h"

namespace worlds {
namespace {

constexpr double kPi = std::numbers::pi;

using sbb::format_number;

double cross(TruckPoint o, TruckPoint a, TruckPoint b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

void set_bounds(TruckWall& w) {
  w.lo = w.hi = w.vertices.front();
  for (const TruckPoint& p : w.vertices) {
    w.lo.x = std::min(w.lo.x, p.x);
    w.lo.y = std::min(w.lo.y, p.y);
    w.hi.x = std::max(w.hi.x, p.x);
    w.hi.y = std::max(w.hi.y, p.y);
  }
}

// Edges that cross (a bow tie, a star), named as the file numbers the
// vertices: edge k joins polygon[k] and polygon[k + 1].
void check_simple_polygon(sbb::ConfigTable& r, const std::vector<TruckPoint>& v) {
  const size_t n = v.size();
  auto vec = [](const TruckPoint& p) { return Vec2{p.x, p.y}; };
  auto point_text = [](const TruckPoint& p) {
    std::string t = "(";  // appended piece by piece: GCC 12 misreads "(" + string (-Wrestrict)
    t += format_number(p.x);
    t += ", ";
    t += format_number(p.y);
    t += ')';
    return t;
  };
  for (size_t i = 0; i < n; ++i)
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      const TruckPoint &a = v[i], &b = v[(i + 1) % n];
      const TruckPoint &c = v[j], &d = v[(j + 1) % n];
      if (segments_intersect(vec(a), vec(b), vec(c), vec(d)))
        r.fail("polygon", "expected a simple polygon, but its edges " + std::to_string(i) + " and " +
                              std::to_string(j) + " cross: " + point_text(a) + "-" + point_text(b) +
                              " and " + point_text(c) + "-" + point_text(d) +
                              " (edge k joins polygon[k] and polygon[k + 1])");
    }
}

// Strict convexity of the counter-clockwise `v`: every turn to the left,
// and one turn in total (a star drawn with five left turns winds twice).
void check_convex_polygon(sbb::ConfigTable& r, const std::vector<TruckPoint>& v) {
  size_t n_v = v.size();
  double turning = 0.0;
  for (size_t i = 0; i < n_v; ++i) {
    TruckPoint a0 = v[i], b0 = v[(i + 1) % n_v], c0 = v[(i + 2) % n_v];
    if (!(cross(a0, b0, c0) > 0.0))
      r.fail("polygon", "expected a strictly convex polygon (split a concave wall into "
                        "convex ones), vertex " + std::to_string((i + 1) % n_v) + " at (" +
                        format_number(b0.x) + ", " + format_number(b0.y) + ") is not a strict left turn");
    double e1 = dmath::atan2(b0.y - a0.y, b0.x - a0.x), e2 = dmath::atan2(c0.y - b0.y, c0.x - b0.x);
    double d = e2 - e1;
    while (d <= -kPi) d += 2 * kPi;
    while (d > kPi) d -= 2 * kPi;
    turning += d;
  }
  if (std::abs(turning - 2 * kPi) > 1e-6)
    r.fail("polygon", "expected a simple convex polygon, got one that winds " +
                          format_number(std::round(turning / (2 * kPi))) + " times");
}

TruckWall read_wall(sbb::ConfigTable& r) {
  TruckWall w;
  w.line = r.line();
  bool has_x = r.has_known("x"), has_y = r.has_known("y"), has_poly = r.has_known("polygon");
  if (has_poly && (has_x || has_y))
    r.fail_table(r.path() + ": expected either x and y (a rectangle) or polygon, not both");
  if (!has_poly && !(has_x && has_y))
    r.fail_table(r.path() + ": expected x = [XMIN, XMAX] and y = [YMIN, YMAX] (a rectangle), or "
                            "polygon = [[X, Y], ...] (a convex polygon)");
  if (!has_poly) {
    std::vector<double> x = r.required_numbers("x", 2, 2), y = r.required_numbers("y", 2, 2);
    if (!(x[0] < x[1]))
      r.fail("x", "expected XMIN < XMAX, got [" + format_number(x[0]) + ", " + format_number(x[1]) + "]");
    if (!(y[0] < y[1]))
      r.fail("y", "expected YMIN < YMAX, got [" + format_number(y[0]) + ", " + format_number(y[1]) + "]");
    w.rectangle = true;
    w.vertices = {{x[0], y[0]}, {x[1], y[0]}, {x[1], y[1]}, {x[0], y[1]}};
  } else {
    for (const std::vector<double>& v : r.required_number_rows("polygon", 3, 64, 2))
      w.vertices.push_back({v[0], v[1]});
    // Orientation: make it counter-clockwise.
    double area2 = 0.0;
    for (size_t i = 0; i < w.vertices.size(); ++i) {
      const TruckPoint& p = w.vertices[i];
      const TruckPoint& q = w.vertices[(i + 1) % w.vertices.size()];
      area2 += p.x * q.y - q.x * p.y;
    }
    const size_t n = w.vertices.size();
    bool collinear = true;
    for (size_t i = 2; i < n; ++i)
      collinear = collinear && cross(w.vertices[0], w.vertices[1], w.vertices[i]) == 0.0;
    if (collinear) r.fail("polygon", "expected a polygon with an area, got one whose vertices are collinear");
    check_simple_polygon(r, w.vertices);
    if (!(std::abs(area2) > 0.0))
      r.fail("polygon", "expected a polygon with an area, got a degenerate one");
    if (area2 < 0.0) std::reverse(w.vertices.begin(), w.vertices.end());
    check_convex_polygon(r, w.vertices);
  }
  r.finish();
  set_bounds(w);
  return w;
}

// True if `text` reads as a pinball maze (for the error of a maze given
// where a truck world is expected).
bool looks_like_maze(std::string_view text) {
  try {
    parse_maze(text, "");
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// The world from its parsed document; errors are sbb::ConfigError.
void read_world(sbb::Config& doc, TruckWorld& w) {
  const std::string& file_name = w.file_name;
  sbb::ConfigTable root = doc.root();
  w.description = root.string("description", "");

  // [truck]
  if (!root.has("truck"))
    throw WorldError(where(file_name, 0, "missing table [truck] (the vehicle and the step, docs/truck.md)"));
  {
    sbb::ConfigTable r = root.table("truck");
    const TruckWorld def;
    w.truck_line = r.line();
    w.cab_length = r.required_number("cab_length", 0.0, 100.0, true);
    w.semi_length = r.required_number("semi_length", 0.0, 100.0, true);
    w.cab_width = r.number("cab_width", def.cab_width, 0.0, 10.0, true);
    w.semi_width = r.number("semi_width", def.semi_width, 0.0, 10.0, true);
    w.cab_front_overhang = r.number("cab_front_overhang", def.cab_front_overhang, 0.0, 10.0);
    w.step_distance =
        r.required_number("step_distance", 0.0, std::min(w.cab_length, w.semi_length), true);
    std::vector<double> deg = r.required_numbers("steering_deg", 2, 16);
    for (size_t i = 0; i < deg.size(); ++i) {
      if (!(deg[i] > -90.0 && deg[i] < 90.0))
        r.fail("steering_deg", "expected angles in (-90, 90) degrees, entry " +
                                   std::to_string(i) + " is " + format_number(deg[i]));
      for (size_t j = 0; j < i; ++j)
        if (deg[j] == deg[i])
          r.fail("steering_deg", "expected distinct angles, entries " + std::to_string(j) +
                                     " and " + std::to_string(i) + " are both " + format_number(deg[i]));
      w.steering.push_back(deg[i] * kPi / 180.0);
    }
    w.max_steps = static_cast<int>(r.required_integer("max_steps", 1, 1000000));
    w.max_steps_line = r.line("max_steps");
    r.finish();
  }

  // [field]
  if (!root.has("field"))
    throw WorldError(where(file_name, 0, "missing table [field] (x = [XMIN, XMAX], y = [YMIN, YMAX] of the starts)"));
  {
    sbb::ConfigTable r = root.table("field");
    w.field_line = r.line();
    std::vector<double> x = r.required_numbers("x", 2, 2), y = r.required_numbers("y", 2, 2);
    if (!(x[0] >= 0.0))
      r.fail("x", "expected XMIN >= 0 (the truck must start on the +x side of the dock's "
                  "y-axis), got " + format_number(x[0]));
    if (!(x[0] < x[1]))
      r.fail("x", "expected XMIN < XMAX, got [" + format_number(x[0]) + ", " + format_number(x[1]) + "]");
    if (!(y[0] < y[1]))
      r.fail("y", "expected YMIN < YMAX, got [" + format_number(y[0]) + ", " + format_number(y[1]) + "]");
    w.field_x_min = x[0];
    w.field_x_max = x[1];
    w.field_y_min = y[0];
    w.field_y_max = y[1];
    r.finish();
  }

  // [[wall]]
  for (sbb::ConfigTable& t : root.tables("wall")) w.walls.push_back(read_wall(t));
  root.finish();
}

}  // namespace

bool is_truck_world_file(const std::filesystem::path& file) {
  return file.extension() == ".truck";
}

bool wall_contains(const TruckWall& w, TruckPoint p) {
  if (p.x < w.lo.x || p.x > w.hi.x || p.y < w.lo.y || p.y > w.hi.y) return false;
  if (w.rectangle) return true;
  size_t n = w.vertices.size();
  for (size_t i = 0; i < n; ++i)
    if (cross(w.vertices[i], w.vertices[(i + 1) % n], p) < 0.0) return false;
  return true;
}

int wall_containing(const TruckWorld& world, TruckPoint p) {
  for (size_t i = 0; i < world.walls.size(); ++i)
    if (wall_contains(world.walls[i], p)) return static_cast<int>(i);
  return -1;
}

bool segment_meets_wall(const TruckWall& w, TruckPoint a, TruckPoint b) {
  // Cyrus-Beck clipping of a + t (b - a), t in [0, 1], against the convex
  // polygon's half-planes (inside: cross(v_i, v_i+1, p) >= 0).
  if (std::max(a.x, b.x) < w.lo.x || std::min(a.x, b.x) > w.hi.x ||
      std::max(a.y, b.y) < w.lo.y || std::min(a.y, b.y) > w.hi.y)
    return false;
  double t0 = 0.0, t1 = 1.0;
  size_t n = w.vertices.size();
  for (size_t i = 0; i < n; ++i) {
    TruckPoint v = w.vertices[i], u = w.vertices[(i + 1) % n];
    // f(t) = cross(v, u, a + t d) = f0 + t * df, inside when f >= 0.
    double f0 = cross(v, u, a);
    double f1 = cross(v, u, b);
    double df = f1 - f0;
    if (df == 0.0) {
      if (f0 < 0.0) return false;
      continue;
    }
    double t = -f0 / df;
    if (df > 0.0) t0 = std::max(t0, t);  // entering
    else t1 = std::min(t1, t);           // leaving
    if (t0 > t1) return false;
  }
  return true;
}

LoadedTruckWorld parse_truck_world(std::string_view text, const std::string& file_name) {
  auto world = std::make_shared<TruckWorld>();
  TruckWorld& w = *world;
  w.file_name = file_name;
  w.source_text = std::string(text);
  LoadedTruckWorld out;
  std::optional<sbb::Config> doc;
  try {
    doc.emplace(sbb::Config::from_string(w.source_text, file_name, sbb::Positions::line));
  } catch (const sbb::ConfigError& e) {
    // Not TOML: perhaps the other domain's world.
    if (looks_like_maze(text))
      throw WorldError(file_name + ": this is a pinball maze, not a truck world (a .truck file "
                                   "is TOML, docs/truck.md): give it to the pinball domain");
    throw WorldError(e.what());
  }
  try {
    read_world(*doc, w);
  } catch (const sbb::ConfigError& e) {
    throw WorldError(e.what());
  }

  // Whole-world checks.
  for (size_t i = 0; i < w.walls.size(); ++i)
    if (wall_contains(w.walls[i], {0.0, 0.0}))
      throw WorldError(where(file_name, w.walls[i].line,
                             "wall[" + std::to_string(i) + "] covers the dock (0, 0): expected "
                             "the origin to be free"));
  // The field must leave room for starts: sample a 100 x 100 grid.
  int free_cells = 0;
  const int grid = 100;
  for (int i = 0; i < grid; ++i)
    for (int j = 0; j < grid; ++j) {
      TruckPoint p{w.field_x_min + (i + 0.5) * (w.field_x_max - w.field_x_min) / grid,
                   w.field_y_min + (j + 0.5) * (w.field_y_max - w.field_y_min) / grid};
      if (wall_containing(w, p) < 0) ++free_cells;
    }
  if (free_cells == 0)
    throw WorldError(where(file_name, w.field_line,
                           "the walls cover the whole start field: expected room for starts"));
  if (free_cells < grid * grid / 20)
    out.warnings.push_back(where(file_name, w.field_line,
                                 "the walls cover more than 95% of the start field; drawing "
                                 "starts will be slow"));
  double far_x = std::max(std::abs(w.field_x_min), std::abs(w.field_x_max));
  double far_y = std::max(std::abs(w.field_y_min), std::abs(w.field_y_max));
  if (std::hypot(far_x, far_y) / w.step_distance >= w.max_steps)
    out.warnings.push_back(where(file_name, w.max_steps_line,
                                 "max_steps = " + std::to_string(w.max_steps) +
                                     " is below the straight-line distance of the field's far "
                                     "corner: such starts end at once by the time rule"));
  for (size_t i = 0; i < w.walls.size(); ++i) {
    const TruckWall& wl = w.walls[i];
    if (wl.hi.x < w.field_x_min - 200 || wl.lo.x > w.field_x_max + 200 ||
        wl.hi.y < w.field_y_min - 200 || wl.lo.y > w.field_y_max + 200)
      out.warnings.push_back(where(file_name, wl.line,
                                   "wall[" + std::to_string(i) +
                                       "] lies more than 200 m outside the start field"));
  }

  out.world = std::move(world);
  return out;
}

LoadedTruckWorld load_truck_world(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw WorldError(where(file.string(), 0, "cannot open the file"));
  std::ostringstream s;
  s << in.rdbuf();
  return parse_truck_world(s.str(), file.string());
}

}  // namespace worlds
