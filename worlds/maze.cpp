// worlds/maze.cpp: parsing and validating pinball maze files (see maze.h).
#include "worlds/maze.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <sstream>

#include "base/config.h"
#include "base/format.h"
#include "worlds/world_error.h"

namespace worlds {

using sbb::format_number;
namespace {

std::string format_point(Vec2 p) {
  std::string s = "(";
  s += format_number(p.x);
  s += ", ";
  s += format_number(p.y);
  s += ')';
  return s;
}

double cross(Vec2 o, Vec2 a, Vec2 b) {
  return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double point_segment_distance(Vec2 p, Vec2 a, Vec2 b) {
  double ex = b.x - a.x, ey = b.y - a.y;
  double len2 = ex * ex + ey * ey;
  double s = len2 > 0.0 ? ((p.x - a.x) * ex + (p.y - a.y) * ey) / len2 : 0.0;
  s = std::clamp(s, 0.0, 1.0);
  double dx = p.x - (a.x + s * ex), dy = p.y - (a.y + s * ey);
  return std::sqrt(dx * dx + dy * dy);
}

// One line split into whitespace-separated tokens.
std::vector<std::string_view> tokenize(std::string_view line) {
  std::vector<std::string_view> out;
  size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; };
  while (i < line.size()) {
    while (i < line.size() && space(line[i])) ++i;
    size_t j = i;
    while (j < line.size() && !space(line[j])) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
  return out;
}

// Parses one keyword line's numbers, reporting errors at `line`.
class LineReader {
 public:
  LineReader(const std::string& file, int line, std::string_view keyword)
      : file_(file), line_(line), keyword_(keyword) {}

  [[noreturn]] void fail(const std::string& message) const {
    throw WorldError(where(file_, line_, std::string(keyword_) + ": " + message));
  }

  // A finite number, as Java's Double.parseDouble or Python's float() would
  // read it (a leading '+' is allowed).
  double number(std::string_view token, size_t index) const {
    std::string_view t = token;
    if (!t.empty() && t.front() == '+') t.remove_prefix(1);
    double v = 0.0;
    auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
    if (t.empty() || ec == std::errc::invalid_argument || end != t.data() + t.size())
      fail("expected a number, got \"" + std::string(token) + "\" (value " +
           std::to_string(index + 1) + ")");
    if (ec == std::errc::result_out_of_range || !std::isfinite(v))
      fail("expected a finite number, got \"" + std::string(token) + "\" (value " +
           std::to_string(index + 1) + ")");
    return v;
  }

  std::vector<double> numbers(const std::vector<std::string_view>& tokens) const {
    std::vector<double> out;
    for (size_t i = 1; i < tokens.size(); ++i) out.push_back(number(tokens[i], i - 1));
    return out;
  }

  double coordinate(double v, size_t index) const {
    if (!(v >= 0.0 && v <= 1.0))
      fail("expected a coordinate in [0, 1], got " + format_number(v) + " (value " +
           std::to_string(index + 1) + ")");
    return v;
  }

  std::vector<Vec2> points(const std::vector<double>& v) const {
    if (v.size() % 2 != 0)
      fail("expected x y pairs, got an odd count of " + std::to_string(v.size()) + " numbers");
    std::vector<Vec2> out;
    for (size_t i = 0; i < v.size(); i += 2)
      out.push_back({coordinate(v[i], i), coordinate(v[i + 1], i + 1)});
    return out;
  }

 private:
  const std::string& file_;
  int line_;
  std::string_view keyword_;
};

// Rejects self-intersecting polygons: any two non-adjacent edges that touch,
// or two adjacent edges that fold back onto each other.
void check_simple(const LineReader& r, const std::vector<Vec2>& v) {
  const size_t n = v.size();
  auto edge_text = [&](size_t i) {
    return "edge " + std::to_string(i + 1) + " " + format_point(v[i]) + "-" +
           format_point(v[(i + 1) % n]);
  };
  for (size_t i = 0; i < n; ++i) {
    Vec2 a = v[i], b = v[(i + 1) % n], c = v[(i + 2) % n];
    // Adjacent edges a-b and b-c fold back if collinear and reversed.
    double ux = b.x - a.x, uy = b.y - a.y, wx = c.x - b.x, wy = c.y - b.y;
    if (ux * wy - uy * wx == 0.0 && ux * wx + uy * wy < 0.0)
      r.fail("expected a simple polygon, but " + edge_text((i + 1) % n) + " folds back onto " +
             edge_text(i));
    for (size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      if (segments_intersect(v[i], v[(i + 1) % n], v[j], v[(j + 1) % n]))
        r.fail("expected a simple polygon, but its edges " + std::to_string(i + 1) + " and " +
               std::to_string(j + 1) + " cross: " + edge_text(i) + ", " + edge_text(j));
    }
  }
}

// The polygon's vertices in a canonical order (rotation starting at the
// smallest vertex, and the smaller of the two directions), to spot repeats.
std::vector<Vec2> canonical(const std::vector<Vec2>& v) {
  auto less = [](Vec2 a, Vec2 b) { return a.x < b.x || (a.x == b.x && a.y < b.y); };
  const size_t n = v.size();
  size_t k = static_cast<size_t>(std::min_element(v.begin(), v.end(), less) - v.begin());
  std::vector<Vec2> fwd, bwd;
  for (size_t i = 0; i < n; ++i) {
    fwd.push_back(v[(k + i) % n]);
    bwd.push_back(v[(k + n - i) % n]);
  }
  return std::lexicographical_compare(bwd.begin(), bwd.end(), fwd.begin(), fwd.end(), less)
             ? bwd
             : fwd;
}

}  // namespace

// --- Geometry --------------------------------------------------------------

bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d) {
  double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on_segment = [](Vec2 p, Vec2 q, Vec2 x) {
    return std::min(p.x, q.x) <= x.x && x.x <= std::max(p.x, q.x) && std::min(p.y, q.y) <= x.y &&
           x.y <= std::max(p.y, q.y);
  };
  return (d1 == 0 && on_segment(c, d, a)) || (d2 == 0 && on_segment(c, d, b)) ||
         (d3 == 0 && on_segment(a, b, c)) || (d4 == 0 && on_segment(a, b, d));
}

double twice_signed_area(const Polygon& poly) {
  const auto& v = poly.vertices;
  double s = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const Vec2& p = v[i];
    const Vec2& q = v[(i + 1) % v.size()];
    s += p.x * q.y - q.x * p.y;
  }
  return s;
}

bool inside_polygon(const Polygon& poly, Vec2 p) {
  if (p.x <= poly.lo.x || p.x >= poly.hi.x || p.y <= poly.lo.y || p.y >= poly.hi.y) return false;
  if (distance_to_boundary(poly, p) == 0.0) return false;
  bool in = false;
  const auto& v = poly.vertices;
  for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
    if ((v[i].y > p.y) != (v[j].y > p.y)) {
      double x = v[j].x + (p.y - v[j].y) * (v[i].x - v[j].x) / (v[i].y - v[j].y);
      if (p.x < x) in = !in;
    }
  }
  return in;
}

double distance_to_boundary(const Polygon& poly, Vec2 p) {
  double best = INFINITY;
  const auto& v = poly.vertices;
  for (size_t i = 0; i < v.size(); ++i)
    best = std::min(best, point_segment_distance(p, v[i], v[(i + 1) % v.size()]));
  return best;
}

int polygon_containing(const Maze& maze, Vec2 p) {
  for (size_t i = 0; i < maze.polygons.size(); ++i)
    if (inside_polygon(maze.polygons[i], p)) return static_cast<int>(i);
  return -1;
}

bool ball_clear_of_obstacles(const Maze& maze, Vec2 p, double r) {
  for (const Polygon& poly : maze.polygons) {
    if (p.x + r <= poly.lo.x || p.x - r >= poly.hi.x || p.y + r <= poly.lo.y ||
        p.y - r >= poly.hi.y)
      continue;
    if (inside_polygon(poly, p) || distance_to_boundary(poly, p) < r) return false;
  }
  return true;
}

// --- Loading ---------------------------------------------------------------

namespace {

// The warnings of one maze file, each "FILE:LINE: warning: ...".
struct Warnings {
  const std::string& file_name;
  std::vector<std::string> list;
  void add(int line, const std::string& m) {
    list.push_back(where(file_name, line, "warning: " + m));
  }
};

// What the line readers below share while a maze file is read.
struct MazeReading {
  Maze& maze;
  Warnings& warn;
  int first_start_line = 0;
  std::vector<std::vector<Vec2>> canonical_polygons;  // of maze.polygons, to find repeats
};

void read_ball(const LineReader& r, const std::vector<std::string_view>& tokens, int line_no,
               MazeReading& m) {
  if (m.maze.ball_line)
    r.fail("expected one ball line, found a second one (the first is at line " +
           std::to_string(m.maze.ball_line) + ")");
  auto v = r.numbers(tokens);
  if (v.size() != 1) r.fail("expected one number, the radius, got " + std::to_string(v.size()));
  if (!(v[0] > 0.0 && v[0] < 0.5))
    r.fail("expected a radius in (0, 0.5), got " + format_number(v[0]));
  m.maze.ball_radius = v[0];
  m.maze.ball_line = line_no;
}

void read_target(const LineReader& r, const std::vector<std::string_view>& tokens, int line_no,
                 MazeReading& m) {
  if (m.maze.target_line)
    r.fail("expected one target line, found a second one (the first is at line " +
           std::to_string(m.maze.target_line) + ")");
  auto v = r.numbers(tokens);
  if (v.size() != 3) r.fail("expected three numbers, X Y RADIUS, got " + std::to_string(v.size()));
  m.maze.target.centre = {r.coordinate(v[0], 0), r.coordinate(v[1], 1)};
  if (!(v[2] > 0.0 && v[2] <= 1.0))
    r.fail("expected a radius in (0, 1], got " + format_number(v[2]));
  m.maze.target.radius = v[2];
  m.maze.target_line = line_no;
}

void read_start(const LineReader& r, const std::vector<std::string_view>& tokens, int line_no,
                MazeReading& m) {
  auto pts = r.points(r.numbers(tokens));
  if (pts.empty()) r.fail("expected at least one x y pair");
  if (m.first_start_line)
    m.warn.add(line_no, "a second start line (the first is at line " +
                            std::to_string(m.first_start_line) +
                            "); the starts of all start lines are kept, the original keeps the "
                            "last line's only");
  else
    m.first_start_line = line_no;
  for (Vec2 p : pts) {
    m.maze.starts.push_back(p);
    m.maze.start_lines.push_back(line_no);
  }
}

void read_polygon(const LineReader& r, const std::vector<std::string_view>& tokens, int line_no,
                  MazeReading& m) {
  auto pts = r.points(r.numbers(tokens));
  // Zero-length edges (a vertex repeated, or the first repeated at the
  // end) are dropped: the original's collision test ignores them too.
  std::vector<Vec2> v;
  for (Vec2 p : pts)
    if (v.empty() || !(v.back() == p)) v.push_back(p);
  while (v.size() > 1 && v.back() == v.front()) v.pop_back();
  if (v.size() != pts.size() && v.size() >= 3)
    m.warn.add(line_no, "polygon repeats a vertex consecutively (a zero-length edge); dropped");
  if (v.size() < 3)
    r.fail("expected at least 3 distinct vertices, got " + std::to_string(v.size()));
  Polygon poly;
  poly.vertices = v;
  poly.line = line_no;
  poly.lo = poly.hi = v[0];
  for (Vec2 p : v) {
    poly.lo = {std::min(poly.lo.x, p.x), std::min(poly.lo.y, p.y)};
    poly.hi = {std::max(poly.hi.x, p.x), std::max(poly.hi.y, p.y)};
  }
  // All on one line: collinear. Otherwise a zero area means edges that
  // cross (a bow tie's halves cancel), which check_simple names.
  bool collinear = true;
  for (size_t i = 2; i < v.size(); ++i) collinear = collinear && cross(v[0], v[1], v[i]) == 0.0;
  if (collinear) r.fail("expected a polygon with an area, but its vertices are collinear");
  check_simple(r, v);
  if (twice_signed_area(poly) == 0.0) r.fail("expected a polygon with an area, but it has none");
  auto c = canonical(v);
  for (size_t i = 0; i < m.canonical_polygons.size(); ++i)
    if (m.canonical_polygons[i] == c) {
      m.warn.add(line_no, "polygon repeats the polygon of line " +
                              std::to_string(m.maze.polygons[i].line) +
                              " (kept, as in the original: a hit on it is a two-polygon hit, "
                              "which reverses the ball)");
      break;
    }
  m.canonical_polygons.push_back(std::move(c));
  m.maze.polygons.push_back(std::move(poly));
}

// The outer wall: the shipped mazes close the unit square with border
// polygons. Where none covers its edge, nothing but the plants' bounds net
// (a ball past the edge is put back at 0.05 or 0.95, at rest) keeps the
// ball in: said once, at the first such place.
void warn_open_outer_wall(const Maze& maze, Warnings& warn) {
  const double inset = std::min(0.005, maze.ball_radius / 2);
  std::optional<Vec2> open;
  for (int k = 0; k <= 200 && !open; ++k) {
    const double t = inset + (1 - 2 * inset) * k / 200.0;
    for (Vec2 p : {Vec2{t, inset}, Vec2{t, 1 - inset}, Vec2{inset, t}, Vec2{1 - inset, t}})
      if (polygon_containing(maze, p) < 0) {
        open = p;
        break;
      }
  }
  if (open)
    warn.add(0, "the outer wall is open near " + format_point(*open) +
                    ": no polygon covers the unit square's edge there, so only the bounds net "
                    "(docs/pinball.md) keeps the ball in; the shipped mazes close the square with "
                    "four border polygons");
}

// Starts: not inside an obstacle or the target (errors); the ball clear of
// the obstacles and the target's centre outside them (warnings).
void check_starts(const Maze& maze, Warnings& warn) {
  const std::string& file_name = maze.file_name;
  const double r = maze.ball_radius;
  for (size_t i = 0; i < maze.starts.size(); ++i) {
    Vec2 p = maze.starts[i];
    int line = maze.start_lines[i];
    std::string name = "start " + format_point(p);
    int k = polygon_containing(maze, p);
    if (k >= 0)
      throw WorldError(where(file_name, line,
                             "start: expected a free position, but " + name +
                                 " is inside the polygon of line " +
                                 std::to_string(maze.polygons[static_cast<size_t>(k)].line)));
    double dx = p.x - maze.target.centre.x, dy = p.y - maze.target.centre.y;
    if (std::sqrt(dx * dx + dy * dy) < maze.target.radius)
      throw WorldError(where(file_name, line,
                             "start: expected a position outside the target, but " + name +
                                 " is inside the target of line " +
                                 std::to_string(maze.target_line)));
    if (!ball_clear_of_obstacles(maze, p, r))
      warn.add(line, name + ": the ball (radius " + format_number(r) + ") overlaps an obstacle");
  }
  if (polygon_containing(maze, maze.target.centre) >= 0)
    warn.add(maze.target_line,
             "the target's centre is inside an obstacle: the exit is unreachable");
}

// The maze parser proper; parse_maze adds the recognition of a truck world.
LoadedMaze parse_maze_text(std::string_view text, const std::string& file_name) {
  auto maze = std::make_shared<Maze>();
  maze->file_name = file_name;
  maze->source_text = std::string(text);
  Warnings warn{file_name, {}};
  MazeReading reading{*maze, warn, 0, {}};

  int line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t end = text.find('\n', pos);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (end == text.size() && line.empty()) break;

    auto tokens = tokenize(line);
    if (tokens.empty() || tokens[0].front() == '#') continue;
    const std::string_view key = tokens[0];
    LineReader r(file_name, line_no, key);
    if (key == "ball")
      read_ball(r, tokens, line_no, reading);
    else if (key == "target")
      read_target(r, tokens, line_no, reading);
    else if (key == "start")
      read_start(r, tokens, line_no, reading);
    else if (key == "polygon")
      read_polygon(r, tokens, line_no, reading);
    else
      warn.add(line_no, "unknown keyword \"" + std::string(key) +
                            "\" (line ignored; expected ball, target, start or polygon)");
  }

  if (!maze->ball_line) throw WorldError(where(file_name, 0, "no ball line; expected \"ball R\""));
  if (!maze->target_line)
    throw WorldError(where(file_name, 0, "no target line; expected \"target X Y RADIUS\""));
  if (maze->starts.empty())
    warn.add(0, "no start line (the original needs one; this tool samples starts itself)");
  warn_open_outer_wall(*maze, warn);
  check_starts(*maze, warn);
  return {std::move(maze), std::move(warn.list)};
}

// True if `text` reads as a truck world: TOML with a [truck] table (for the
// error of a truck world given where a maze is expected). Only the TOML is
// read, not the world's rules, so this never calls back into the truck
// loader (whose own recognition of a maze calls parse_maze).
bool looks_like_truck_world(std::string_view text) {
  try {
    return sbb::Config::from_string(std::string(text), "", sbb::Positions::line).root().has("truck");
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

LoadedMaze parse_maze(std::string_view text, const std::string& file_name) {
  try {
    return parse_maze_text(text, file_name);
  } catch (const WorldError&) {
    if (looks_like_truck_world(text))
      throw WorldError(file_name + ": this looks like a truck world, not a pinball maze (a maze "
                                   "has ball, target, start and polygon lines, docs/pinball.md): "
                                   "give it to the truck domain");
    throw;
  }
}

LoadedMaze load_maze(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw WorldError(where(file.string(), 0, "cannot open the maze file"));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw WorldError(where(file.string(), 0, "cannot read the maze file"));
  return parse_maze(s.str(), file.string());
}

}  // namespace worlds
