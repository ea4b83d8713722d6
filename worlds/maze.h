// worlds/maze.h: pinball mazes. Owns the maze file format (the original
// Pinball domain's configuration files, Konidaris & Barto 2009, as kept by
// its ports), its validation, and the immutable Maze every pinball plant
// reads. The format is described in docs/pinball.md:
//
//   # comment lines start with '#' (the original ignores them too)
//   ball R                       ball radius, 0 < R < 0.5
//   target X Y R                 the exit circle (the ball's centre must get
//                                strictly inside it)
//   start X1 Y1 [X2 Y2 ...]      start positions (velocity 0)
//   polygon X1 Y1 ... Xn Yn      an obstacle, closed implicitly, any winding,
//                                may be non-convex, n >= 3
//
// Whitespace-separated tokens, one item a line, coordinates in the unit
// square. Errors throw worlds::WorldError "FILE:LINE: what was expected";
// warnings (unknown keywords, repeated polygons, ...) come back in a list.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace worlds {

// A point or vector of the unit square (maze units: the square's side = 1).
struct Vec2 {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const Vec2&, const Vec2&) = default;
};

// One obstacle: a simple (non-self-intersecting) polygon.
struct Polygon {
  std::vector<Vec2> vertices;  // file order, closed implicitly; >= 3, no two
                               // consecutive vertices equal, all in [0,1]^2
  Vec2 lo;                     // bounding box, lower corner
  Vec2 hi;                     // bounding box, upper corner
  int line = 0;                // 1-based line of the file that defined it
};

// A circle in maze units.
struct Circle {
  Vec2 centre;
  double radius = 0.0;  // > 0
};

// A loaded, validated maze. Immutable once made (shared read-only by the
// plants and the task, which hold it through std::shared_ptr<const Maze>).
struct Maze {
  std::string file_name;          // as given to the loader, for messages
  std::string source_text;        // the file's bytes, for run files
  double ball_radius = 0.0;       // maze units, 0 < r < 0.5
  Circle target;                  // the exit (global goal), centre in [0,1]^2
  std::vector<Vec2> starts;       // the file's start positions, file order;
                                  // none is inside an obstacle or the target
  std::vector<Polygon> polygons;  // obstacles in file order (the first four
                                  // are the outer walls in the original files)
  int ball_line = 0;              // lines of the ball and target entries
  int target_line = 0;
  std::vector<int> start_lines;   // line of each start (same order as starts)
};

// A maze and the warnings its loading produced ("FILE:LINE: ...").
struct LoadedMaze {
  std::shared_ptr<const Maze> maze;
  std::vector<std::string> warnings;
};

// Parses maze text. `file_name` names it in messages. Throws WorldError
// ("FILE:LINE: expected ..., got ...") on the first error.
LoadedMaze parse_maze(std::string_view text, const std::string& file_name);

// Reads and parses a maze file. Throws WorldError if it cannot be read or is
// invalid.
LoadedMaze load_maze(const std::filesystem::path& file);

// --- Geometry of the unit square, shared by validation and the plants -----

// True if `p` is strictly inside `poly` (even-odd rule; points on the
// boundary count as outside; use distance_to_boundary for those).
bool inside_polygon(const Polygon& poly, Vec2 p);

// Euclidean distance from `p` to the nearest point of `poly`'s boundary.
double distance_to_boundary(const Polygon& poly, Vec2 p);

// True if a ball of radius `r` centred at `p` overlaps no obstacle: its
// centre is outside every polygon and at least `r` from every boundary.
bool ball_clear_of_obstacles(const Maze& maze, Vec2 p, double r);

// Index of the first polygon whose interior contains `p`, or -1.
int polygon_containing(const Maze& maze, Vec2 p);

// True if the segments [a, b] and [c, d] have a point in common.
bool segments_intersect(Vec2 a, Vec2 b, Vec2 c, Vec2 d);

// Twice the signed area of `poly` (> 0 for counter-clockwise winding in a
// y-up frame).
double twice_signed_area(const Polygon& poly);

}  // namespace worlds
