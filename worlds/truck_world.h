// worlds/truck_world.h: truck reversal worlds. Owns the .truck file format
// (TOML), its validation, and the immutable TruckWorld that every truck plant
// and the truck task read. The format is described, with an example, in
// docs/truck.md; data/worlds/thesis.truck holds the thesis's values:
//
//   [truck]                     the vehicle and the step (thesis Table 4.1)
//   cab_length = 6.0            m, fifth wheel (hitch) to front axle, dc
//   semi_length = 14.0          m, rear end of the semi to the hitch, ds
//   cab_width = 2.5             m, outline width of the cab (optional)
//   semi_width = 2.5            m, outline width of the semi (optional)
//   cab_front_overhang = 1.0    m, outline ahead of the front axle (optional)
//   step_distance = 1.0         m reversed per step, r
//   steering_deg = [0, 30, -30] front-wheel angle of action i, degrees
//   max_steps = 600             Dmax of the time rule (Section 4.2.3)
//   [field]                     where starts are drawn (Section 4.2.4)
//   x = [0.0, 100.0]            m, open range of the rear's x
//   y = [-100.0, 100.0]         m, open range of the rear's y
//   [[wall]]                    an axis-aligned rectangle (closed set) ...
//   x = [45.0, 55.0]
//   y = [-50.0, 50.0]
//   [[wall]]                    ... or a convex polygon, vertices in order
//   polygon = [[60, 0], [70, 10], [60, 20]]
//
// Errors throw worlds::WorldError "FILE:LINE: what was expected".
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace worlds {

// A point of the truck world's plane, metres. The dock is the origin; the
// truck starts at x > 0 and reverses towards -x.
struct TruckPoint {
  double x = 0.0;
  double y = 0.0;
  friend bool operator==(const TruckPoint&, const TruckPoint&) = default;
};

// One wall: a convex polygon (a rectangle is stored as its four corners).
// The wall is a closed set: its boundary counts as touching it.
struct TruckWall {
  std::vector<TruckPoint> vertices;  // counter-clockwise, >= 3, strictly convex
                                     // (no three consecutive collinear)
  TruckPoint lo;                     // bounding box, lower corner
  TruckPoint hi;                     // bounding box, upper corner
  bool rectangle = false;            // given as x = [..], y = [..]
  int line = 0;                      // 1-based line of its [[wall]] header
};

// A loaded, validated truck world. Immutable once made; shared read-only by
// the plants and the task through std::shared_ptr<const TruckWorld>.
struct TruckWorld {
  std::string file_name;    // as given to the loader, for messages
  std::string source_text;  // the file's bytes, for run files

  // The vehicle (Table 4.1 and our outline choices, docs/truck.md).
  double cab_length = 6.0;           // m, hitch to front axle (dc), (0, 100]
  double semi_length = 14.0;         // m, rear end to hitch (ds), (0, 100]
  double cab_width = 2.5;            // m, (0, 10]
  double semi_width = 2.5;           // m, (0, 10]
  double cab_front_overhang = 1.0;   // m, [0, 10]

  // The step.
  double step_distance = 1.0;        // m per step (r), (0, min(dc, ds)]
  std::vector<double> steering;      // rad, action i -> steering[i]; 2..16
                                     // distinct values in (-pi/2, pi/2)
  int max_steps = 600;               // Dmax, [1, 1000000]

  // The start field: open ranges of the rear of the semi.
  double field_x_min = 0.0;          // m, >= 0 (the dock is the y-axis)
  double field_x_max = 100.0;        // m, > field_x_min
  double field_y_min = -100.0;       // m
  double field_y_max = 100.0;        // m, > field_y_min

  std::vector<TruckWall> walls;      // file order; may be empty
  std::string description;           // optional free text ("" if absent)

  // Lines of the [truck] and [field] headers and of max_steps (0 if
  // absent), for messages.
  int truck_line = 0;
  int field_line = 0;
  int max_steps_line = 0;
};

// A world and the warnings its loading produced ("FILE:LINE: ...").
struct LoadedTruckWorld {
  std::shared_ptr<const TruckWorld> world;
  std::vector<std::string> warnings;
};

// Parses truck-world text. `file_name` names it in messages. Throws
// WorldError ("FILE:LINE: expected ..., got ...") on the first error.
LoadedTruckWorld parse_truck_world(std::string_view text, const std::string& file_name);

// Reads and parses a .truck file. Throws WorldError if it cannot be read or
// is invalid.
LoadedTruckWorld load_truck_world(const std::filesystem::path& file);

// True if `file` names a truck world (extension ".truck").
bool is_truck_world_file(const std::filesystem::path& file);

// --- Geometry shared by validation, the plants and the task ---------------

// True if `p` is inside or on the boundary of `wall`. Exact for rectangles
// (coordinate comparisons); for polygons one cross product per edge, so a
// point within ~1e-12 m of an edge may fall either way.
bool wall_contains(const TruckWall& wall, TruckPoint p);

// Index of the first wall containing `p` (wall_contains), or -1.
int wall_containing(const TruckWorld& world, TruckPoint p);

// True if the closed segment a-b meets `wall` (touching counts).
bool segment_meets_wall(const TruckWall& wall, TruckPoint a, TruckPoint b);

}  // namespace worlds
