// worlds/truck_world.cpp: parsing and validating .truck files (TOML via
// toml++) into the immutable TruckWorld, and the wall geometry tests.
#include "worlds/truck_world.h"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <set>
#include <sstream>

#include "worlds/world_error.h"

namespace worlds {
namespace {

constexpr double kPi = std::numbers::pi;

// Formats a number for messages (shortest form that reads back).
std::string num(double v) {
  std::ostringstream s;
  s.precision(12);
  s << v;
  return s.str();
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::array: return "an array";
    case toml::node_type::table: return "a table";
    default: return "a date or time";
  }
}

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

// Reads one table of the file, remembering which keys were read so that
// finish() can reject the others (typos must not pass silently).
class Reader {
 public:
  Reader(const toml::table& t, std::string name, const std::string& file)
      : t_(t), name_(std::move(name)), file_(file) {}

  [[noreturn]] void fail(int line, const std::string& message) const {
    throw WorldError(where(file_, line, message));
  }
  [[noreturn]] void fail_key(const std::string& key, const std::string& message) const {
    const toml::node* n = t_.get(key);
    fail(n ? line_of(*n) : line(), qualified(key) + ": " + message);
  }
  int line() const { return line_of(t_); }
  std::string qualified(const std::string& key) const {
    return name_.empty() ? key : name_ + "." + key;
  }
  bool has(const std::string& key) {
    known_.insert(key);
    return t_.contains(key);
  }

  // A finite number (integers accepted) in [lo, hi]; `open_lo` excludes lo.
  double number(const std::string& key, double lo, double hi, bool open_lo,
                const double* def = nullptr) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (def) return *def;
      fail(line(), "missing key " + qualified(key) + " (expected a number in " +
                       (open_lo ? "(" : "[") + num(lo) + ", " + num(hi) + "])");
    }
    double v = as_number(*n, qualified(key));
    if (!(open_lo ? v > lo : v >= lo) || !(v <= hi))
      fail_key(key, "expected a number in " + std::string(open_lo ? "(" : "[") + num(lo) + ", " +
                        num(hi) + "], got " + num(v));
    return v;
  }

  int64_t integer(const std::string& key, int64_t lo, int64_t hi) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n)
      fail(line(), "missing key " + qualified(key) + " (expected an integer in [" +
                       std::to_string(lo) + ", " + std::to_string(hi) + "])");
    const auto* i = n->as_integer();
    if (!i) fail_key(key, "expected an integer, got " + type_name(*n));
    int64_t v = i->get();
    if (v < lo || v > hi)
      fail_key(key, "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) +
                        "], got " + std::to_string(v));
    return v;
  }

  // An array of finite numbers with `min_len`..`max_len` entries.
  std::vector<double> numbers(const std::string& key, size_t min_len, size_t max_len) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) fail(line(), "missing key " + qualified(key) + " (expected an array of numbers)");
    return numbers_of(*n, qualified(key), min_len, max_len);
  }

  std::string string(const std::string& key) {
    known_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) return "";
    const auto* s = n->as_string();
    if (!s) fail_key(key, "expected a string, got " + type_name(*n));
    return s->get();
  }

  const toml::node* node(const std::string& key) {
    known_.insert(key);
    return t_.get(key);
  }

  // Rejects keys nobody read.
  void finish() const {
    for (const auto& [k, v] : t_) {
      std::string key(k.str());
      if (known_.count(key)) continue;
      std::string expected;
      for (const std::string& s : known_) expected += (expected.empty() ? "" : ", ") + s;
      fail(line_of(v), "unknown key " + qualified(key) + " (expected one of: " + expected + ")");
    }
  }

  // `what` names the value in messages ("truck.cab_length").
  double as_number(const toml::node& n, const std::string& what) const {
    double v = 0.0;
    if (const auto* f = n.as_floating_point()) v = f->get();
    else if (const auto* i = n.as_integer()) v = static_cast<double>(i->get());
    else fail(line_of(n), what + ": expected a number, got " + type_name(n));
    if (!std::isfinite(v)) fail(line_of(n), what + ": expected a finite number");
    return v;
  }

  std::vector<double> numbers_of(const toml::node& n, const std::string& what, size_t min_len,
                                 size_t max_len) const {
    const auto* a = n.as_array();
    if (!a) fail(line_of(n), what + ": expected an array of numbers, got " + type_name(n));
    if (a->size() < min_len || a->size() > max_len) {
      std::string want = min_len == max_len ? std::to_string(min_len)
                                            : std::to_string(min_len) + " to " + std::to_string(max_len);
      fail(line_of(n), what + ": expected " + want + " numbers, got " + std::to_string(a->size()));
    }
    std::vector<double> out;
    for (const toml::node& e : *a) out.push_back(as_number(e, what));
    return out;
  }

 private:
  const toml::table& t_;
  std::string name_;
  const std::string& file_;
  std::set<std::string> known_;
};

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

TruckWall read_wall(const toml::table& t, int index, const std::string& file) {
  std::string name = "wall[" + std::to_string(index) + "]";
  Reader r(t, name, file);
  TruckWall w;
  w.line = r.line();
  bool has_x = r.has("x"), has_y = r.has("y"), has_poly = r.has("polygon");
  if (has_poly && (has_x || has_y))
    r.fail(w.line, name + ": expected either x and y (a rectangle) or polygon, not both");
  if (!has_poly && !(has_x && has_y))
    r.fail(w.line, name + ": expected x = [XMIN, XMAX] and y = [YMIN, YMAX] (a rectangle), or "
                          "polygon = [[X, Y], ...] (a convex polygon)");
  if (!has_poly) {
    std::vector<double> x = r.numbers("x", 2, 2), y = r.numbers("y", 2, 2);
    if (!(x[0] < x[1])) r.fail_key("x", "expected XMIN < XMAX, got [" + num(x[0]) + ", " + num(x[1]) + "]");
    if (!(y[0] < y[1])) r.fail_key("y", "expected YMIN < YMAX, got [" + num(y[0]) + ", " + num(y[1]) + "]");
    w.rectangle = true;
    w.vertices = {{x[0], y[0]}, {x[1], y[0]}, {x[1], y[1]}, {x[0], y[1]}};
  } else {
    const toml::node* n = r.node("polygon");
    const auto* a = n->as_array();
    if (!a) r.fail_key("polygon", "expected an array of [X, Y] pairs, got " + type_name(*n));
    if (a->size() < 3 || a->size() > 64)
      r.fail_key("polygon", "expected 3 to 64 vertices, got " + std::to_string(a->size()));
    for (size_t i = 0; i < a->size(); ++i) {
      std::vector<double> v =
          r.numbers_of((*a)[i], name + ".polygon[" + std::to_string(i) + "]", 2, 2);
      w.vertices.push_back({v[0], v[1]});
    }
    // Orientation: make it counter-clockwise.
    double area2 = 0.0;
    for (size_t i = 0; i < w.vertices.size(); ++i) {
      const TruckPoint& p = w.vertices[i];
      const TruckPoint& q = w.vertices[(i + 1) % w.vertices.size()];
      area2 += p.x * q.y - q.x * p.y;
    }
    if (!(std::abs(area2) > 0.0))
      r.fail_key("polygon", "expected a polygon with an area, got a degenerate one");
    if (area2 < 0.0) std::reverse(w.vertices.begin(), w.vertices.end());
    // Strict convexity: every turn to the left, and one turn in total (a
    // star drawn with five left turns winds twice).
    size_t n_v = w.vertices.size();
    double turning = 0.0;
    for (size_t i = 0; i < n_v; ++i) {
      TruckPoint a0 = w.vertices[i], b0 = w.vertices[(i + 1) % n_v], c0 = w.vertices[(i + 2) % n_v];
      if (!(cross(a0, b0, c0) > 0.0))
        r.fail_key("polygon", "expected a strictly convex polygon (split a concave wall into "
                              "convex ones), vertex " + std::to_string((i + 1) % n_v) + " at (" +
                              num(b0.x) + ", " + num(b0.y) + ") is not a strict left turn");
      double e1 = std::atan2(b0.y - a0.y, b0.x - a0.x), e2 = std::atan2(c0.y - b0.y, c0.x - b0.x);
      double d = e2 - e1;
      while (d <= -kPi) d += 2 * kPi;
      while (d > kPi) d -= 2 * kPi;
      turning += d;
    }
    if (std::abs(turning - 2 * kPi) > 1e-6)
      r.fail_key("polygon", "expected a simple convex polygon, got one that winds " +
                                num(std::round(turning / (2 * kPi))) + " times");
  }
  r.finish();
  set_bounds(w);
  return w;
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
  toml::table doc;
  try {
    doc = toml::parse(text, file_name);
  } catch (const toml::parse_error& e) {
    throw WorldError(where(file_name, static_cast<int>(e.source().begin.line),
                           "not valid TOML: " + std::string(e.description())));
  }

  auto world = std::make_shared<TruckWorld>();
  TruckWorld& w = *world;
  w.file_name = file_name;
  w.source_text = std::string(text);
  LoadedTruckWorld out;

  Reader root(doc, "", file_name);
  w.description = root.string("description");

  // [truck]
  const toml::node* tn = root.node("truck");
  if (!tn) root.fail(0, "missing table [truck] (the vehicle and the step, docs/truck.md)");
  if (!tn->as_table()) root.fail(line_of(*tn), "truck: expected a table [truck], got " + type_name(*tn));
  {
    Reader r(*tn->as_table(), "truck", file_name);
    w.truck_line = r.line();
    w.cab_length = r.number("cab_length", 0.0, 100.0, true);
    w.semi_length = r.number("semi_length", 0.0, 100.0, true);
    const double def_width = 2.5, def_overhang = 1.0;
    w.cab_width = r.number("cab_width", 0.0, 10.0, true, &def_width);
    w.semi_width = r.number("semi_width", 0.0, 10.0, true, &def_width);
    w.cab_front_overhang = r.number("cab_front_overhang", 0.0, 10.0, false, &def_overhang);
    w.step_distance =
        r.number("step_distance", 0.0, std::min(w.cab_length, w.semi_length), true);
    std::vector<double> deg = r.numbers("steering_deg", 2, 16);
    for (size_t i = 0; i < deg.size(); ++i) {
      if (!(deg[i] > -90.0 && deg[i] < 90.0))
        r.fail_key("steering_deg", "expected angles in (-90, 90) degrees, entry " +
                                       std::to_string(i) + " is " + num(deg[i]));
      for (size_t j = 0; j < i; ++j)
        if (deg[j] == deg[i])
          r.fail_key("steering_deg", "expected distinct angles, entries " + std::to_string(j) +
                                         " and " + std::to_string(i) + " are both " + num(deg[i]));
      w.steering.push_back(deg[i] * kPi / 180.0);
    }
    w.max_steps = static_cast<int>(r.integer("max_steps", 1, 1000000));
    r.finish();
  }

  // [field]
  const toml::node* fn = root.node("field");
  if (!fn) root.fail(0, "missing table [field] (x = [XMIN, XMAX], y = [YMIN, YMAX] of the starts)");
  if (!fn->as_table()) root.fail(line_of(*fn), "field: expected a table [field], got " + type_name(*fn));
  {
    Reader r(*fn->as_table(), "field", file_name);
    w.field_line = r.line();
    std::vector<double> x = r.numbers("x", 2, 2), y = r.numbers("y", 2, 2);
    if (!(x[0] >= 0.0))
      r.fail_key("x", "expected XMIN >= 0 (the truck must start on the +x side of the dock's "
                      "y-axis), got " + num(x[0]));
    if (!(x[0] < x[1])) r.fail_key("x", "expected XMIN < XMAX, got [" + num(x[0]) + ", " + num(x[1]) + "]");
    if (!(y[0] < y[1])) r.fail_key("y", "expected YMIN < YMAX, got [" + num(y[0]) + ", " + num(y[1]) + "]");
    w.field_x_min = x[0];
    w.field_x_max = x[1];
    w.field_y_min = y[0];
    w.field_y_max = y[1];
    r.finish();
  }

  // [[wall]]
  if (const toml::node* wn = root.node("wall")) {
    const auto* arr = wn->as_array();
    if (!arr || !arr->is_array_of_tables())
      root.fail(line_of(*wn), "wall: expected an array of tables [[wall]], got " + type_name(*wn));
    for (size_t i = 0; i < arr->size(); ++i)
      w.walls.push_back(read_wall(*(*arr)[i].as_table(), static_cast<int>(i), file_name));
  }
  root.finish();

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
    out.warnings.push_back(where(file_name, w.truck_line,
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
