// tests/worlds/truck_world_test.cpp: the .truck loader (worlds/truck_world.h):
// the shipped worlds read back with the thesis's values, every kind of
// invalid file gives its "FILE:LINE: what was expected" error, and the wall
// geometry tests on hand-made cases.
#include "worlds/truck_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "worlds/world_error.h"

namespace worlds {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// A valid world; tests replace one line of it to make it invalid.
const char* kValid =
    "[truck]\n"                                  // line 1
    "cab_length = 6.0\n"                         // 2
    "semi_length = 14.0\n"                       // 3
    "step_distance = 1.0\n"                      // 4
    "steering_deg = [0.0, 30.0, -30.0]\n"        // 5
    "max_steps = 600\n"                          // 6
    "[field]\n"                                  // 7
    "x = [0.0, 100.0]\n"                         // 8
    "y = [-100.0, 100.0]\n"                      // 9
    "[[wall]]\n"                                 // 10
    "x = [45.0, 55.0]\n"                         // 11
    "y = [-50.0, 50.0]\n";                       // 12

// kValid with `count` lines from line `line` (1-based) replaced by `text`
// (which may hold several lines, or be empty to delete them).
std::string with_line(int line, const std::string& text, int count = 1) {
  std::string s = kValid, out;
  int n = 1;
  size_t pos = 0;
  while (pos < s.size()) {
    size_t end = s.find('\n', pos);
    std::string l = s.substr(pos, end - pos);
    if (n == line && !text.empty()) out += text + "\n";
    if (n < line || n >= line + count) out += l + "\n";
    pos = end + 1;
    ++n;
  }
  return out;
}

// The 1-based line of the first occurrence of `needle` in `text`.
int line_of(const std::string& text, const std::string& needle) {
  size_t at = text.find(needle);
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
}

// The error message of parsing `text` as "t.truck" ("" if it parses).
std::string error_of(const std::string& text) {
  try {
    parse_truck_world(text, "t.truck");
  } catch (const WorldError& e) {
    return e.what();
  }
  return "";
}

TEST(TruckWorld, ThesisFileHasTheThesisValues) {
  LoadedTruckWorld l = load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/thesis.truck");
  const TruckWorld& w = *l.world;
  EXPECT_TRUE(l.warnings.empty());
  EXPECT_EQ(w.cab_length, 6.0);
  EXPECT_EQ(w.semi_length, 14.0);
  EXPECT_EQ(w.step_distance, 1.0);
  EXPECT_EQ(w.max_steps, 600);
  ASSERT_EQ(w.steering.size(), 3u);
  EXPECT_EQ(w.steering[0], 0.0);
  EXPECT_DOUBLE_EQ(w.steering[1], 30 * kDeg);
  EXPECT_DOUBLE_EQ(w.steering[2], -30 * kDeg);
  EXPECT_EQ(w.field_x_min, 0.0);
  EXPECT_EQ(w.field_x_max, 100.0);
  EXPECT_EQ(w.field_y_min, -100.0);
  EXPECT_EQ(w.field_y_max, 100.0);
  ASSERT_EQ(w.walls.size(), 1u);
  EXPECT_TRUE(w.walls[0].rectangle);
  EXPECT_EQ(w.walls[0].lo, (TruckPoint{45.0, -50.0}));
  EXPECT_EQ(w.walls[0].hi, (TruckPoint{55.0, 50.0}));
  EXPECT_NE(w.source_text.find("Section 4.2"), std::string::npos);
  EXPECT_EQ(w.walls[0].line, line_of(w.source_text, "[[wall]]"));
  EXPECT_EQ(w.truck_line, line_of(w.source_text, "[truck]"));
}

TEST(TruckWorld, TwoWallsFileHasACounterClockwisePolygon) {
  LoadedTruckWorld l =
      load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/two_walls.truck");
  const TruckWorld& w = *l.world;
  ASSERT_EQ(w.walls.size(), 2u);
  const TruckWall& p = w.walls[1];
  EXPECT_FALSE(p.rectangle);
  ASSERT_EQ(p.vertices.size(), 4u);
  double area2 = 0.0;
  for (size_t i = 0; i < 4; ++i) {
    const TruckPoint& a = p.vertices[i];
    const TruckPoint& b = p.vertices[(i + 1) % 4];
    area2 += a.x * b.y - b.x * a.y;
  }
  EXPECT_GT(area2, 0.0);
  EXPECT_EQ(p.lo, (TruckPoint{30.0, -65.0}));
  EXPECT_EQ(p.hi, (TruckPoint{70.0, -30.0}));
}

TEST(TruckWorld, DefaultsForOptionalKeys) {
  LoadedTruckWorld l = parse_truck_world(kValid, "t.truck");
  const TruckWorld& w = *l.world;
  EXPECT_EQ(w.cab_width, 2.5);
  EXPECT_EQ(w.semi_width, 2.5);
  EXPECT_EQ(w.cab_front_overhang, 1.0);
  EXPECT_EQ(w.description, "");
  EXPECT_EQ(w.truck_line, 1);
  EXPECT_EQ(w.field_line, 7);
  EXPECT_EQ(w.walls[0].line, 10);
}

TEST(TruckWorld, NoWallsIsAllowed) {
  std::string text = with_line(10, "");
  text = text.substr(0, text.find("x = [45.0"));
  LoadedTruckWorld l = parse_truck_world(text, "t.truck");
  const TruckWorld& w = *l.world;
  EXPECT_TRUE(w.walls.empty());
}

struct BadCase {
  int line;             // first line to replace in kValid
  std::string text;     // its replacement
  std::string message;  // expected start of the error message
  int count = 1;        // lines replaced
};

class TruckWorldErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(TruckWorldErrors, GiveFileLineAndWhatWasExpected) {
  const BadCase& c = GetParam();
  std::string e = error_of(with_line(c.line, c.text, c.count));
  EXPECT_EQ(e.substr(0, c.message.size()), c.message) << "full message: " << e;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, TruckWorldErrors,
    ::testing::Values(
        BadCase{2, "cab_length = = 6", "t.truck:2: not valid TOML"},
        BadCase{2, "", "t.truck:1: missing key truck.cab_length (expected a number in (0, 100])"},
        BadCase{3, "semi_length = -14", "t.truck:3: truck.semi_length: expected a number in (0, 100], got -14"},
        BadCase{3, "semi_length = \"long\"", "t.truck:3: truck.semi_length: expected a number, got \"long\""},
        BadCase{4, "step_distance = 7", "t.truck:4: truck.step_distance: expected a number in (0, 6], got 7"},
        BadCase{5, "steering_deg = [0, 95]", "t.truck:5: truck.steering_deg: expected angles in (-90, 90) degrees, entry 1 is 95"},
        BadCase{5, "steering_deg = [30, 0, 30]", "t.truck:5: truck.steering_deg: expected distinct angles, entries 0 and 2 are both 30"},
        BadCase{5, "steering_deg = [0]", "t.truck:5: truck.steering_deg: expected 2 to 16 numbers, got 1"},
        BadCase{6, "max_steps = 600.5", "t.truck:6: truck.max_steps: expected an integer, got 600.5"},
        BadCase{6, "max_steps = 0", "t.truck:6: truck.max_steps: expected an integer in [1, 1000000], got 0"},
        BadCase{6, "max_steps = 600\nwheels = 6", "t.truck:7: truck.wheels: unknown key (expected one of: cab_front_overhang, cab_length,"},
        BadCase{8, "x = [-10.0, 100.0]", "t.truck:8: field.x: expected XMIN >= 0"},
        BadCase{8, "x = [50.0, 50.0]", "t.truck:8: field.x: expected XMIN < XMAX, got [50, 50]"},
        BadCase{9, "y = [0.0]", "t.truck:9: field.y: expected 2 numbers, got 1"},
        BadCase{9, "", "t.truck:7: missing key field.y (expected an array of numbers)"},
        BadCase{11, "x = [55.0, 45.0]", "t.truck:11: wall[0].x: expected XMIN < XMAX, got [55, 45]"},
        BadCase{11, "polygon = [[0,0],[1,0],[0,1]]", "t.truck:10: wall[0]: expected either x and y (a rectangle) or polygon, not both"},
        BadCase{11, "", "t.truck:10: wall[0]: expected x = [XMIN, XMAX] and y = [YMIN, YMAX]"},
        BadCase{11, "polygon = [[60,0],[70,0],[65,2],[70,10],[60,10]]",
                "t.truck:11: wall[0].polygon: expected a strictly convex polygon (split a concave "
                "wall into convex ones), vertex 2 at (65, 2) is not a strict left turn", 2},
        BadCase{11, "polygon = [[60,0],[70,0],[80,0]]", "t.truck:11: wall[0].polygon: expected a polygon with an area", 2},
        BadCase{11, "polygon = [[60,0],[70,0]]", "t.truck:11: wall[0].polygon: expected 3 to 64 entries, got 2", 2},
        BadCase{11, "polygon = [[60,0],[70,0],[70,10,3]]", "t.truck:11: wall[0].polygon[2]: expected 2 numbers, got 3", 2},
        BadCase{11, "polygon = [[60,0],[70,0],[70,\"10\"]]", "t.truck:11: wall[0].polygon[2]: expected a number, got \"10\"", 2},
        BadCase{12, "y = [-50.0, 50.0]\ncolour = \"red\"", "t.truck:13: wall[0].colour: unknown key (expected one of: polygon, x, y)"},
        BadCase{11, "x = [-5.0, 5.0]", "t.truck:10: wall[0] covers the dock (0, 0)"},
        BadCase{1, "[truk]", "t.truck: missing table [truck]"},
        BadCase{7, "", "t.truck:7: truck.x: unknown key"}));

TEST(TruckWorld, StarPolygonIsRejected) {
  // A pentagram: five left turns that wind twice around its centre.
  std::string star = "polygon = [";
  for (int k = 0; k < 5; ++k) {
    double a = std::numbers::pi / 2 + k * 4 * std::numbers::pi / 5;
    star += (k ? ", [" : "[") + std::to_string(70 + 5 * std::cos(a)) + ", " +
            std::to_string(5 * std::sin(a)) + "]";
  }
  star += "]";
  std::string e = error_of(with_line(11, star, 2));
  // Its edges cross: edge 0 (vertex 0 to 1) and edge 2 (vertex 2 to 3).
  EXPECT_NE(e.find("t.truck:11: wall[0].polygon: expected a simple polygon, but its edges 0 and 2 cross"),
            std::string::npos) << e;
}

// Issue 20 bug 8: a bow tie (its halves' areas cancel) was "degenerate".
TEST(TruckWorld, BowTieIsSaidToCross) {
  std::string e = error_of(with_line(11, "polygon = [[60,0],[70,10],[70,0],[60,10]]", 2));
  EXPECT_NE(e.find("t.truck:11: wall[0].polygon: expected a simple polygon, but its edges 0 and 2 "
                   "cross: (60, 0)-(70, 10) and (70, 0)-(60, 10)"),
            std::string::npos) << e;
}

// Issue 14: the Dmax warning pointed at the [truck] header, not max_steps.
TEST(TruckWorld, DmaxWarningNamesTheMaxStepsLine) {
  LoadedTruckWorld l = parse_truck_world(with_line(6, "max_steps = 100"), "t.truck");
  ASSERT_EQ(l.warnings.size(), 1u);
  EXPECT_EQ(l.warnings[0].rfind("t.truck:6: max_steps = 100 is below", 0), 0u) << l.warnings[0];
}

// Issue 14: a maze given as a truck world said "not valid TOML: expected
// '=', saw '0'".
TEST(TruckWorld, AMazeIsRecognised) {
  const std::string maze = std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze";
  std::string e;
  try {
    load_truck_world(maze);
  } catch (const WorldError& err) {
    e = err.what();
  }
  EXPECT_NE(e.find("this is a pinball maze, not a truck world"), std::string::npos) << e;
  // Text that is neither stays a TOML error with its line.
  EXPECT_EQ(error_of("[truck]\n0 0 0\n").rfind("t.truck:2: not valid TOML", 0), 0u);
}

TEST(TruckWorld, WallsCoveringTheWholeFieldAreRejected) {
  // Three rectangles that leave only the dock's neighbourhood x < 0.5 free,
  // which no grid cell of the field samples.
  std::string e = error_of(with_line(11,
                                     "x = [-1.0, 101.0]\ny = [1.0, 101.0]\n"
                                     "[[wall]]\nx = [-1.0, 101.0]\ny = [-101.0, -1.0]\n"
                                     "[[wall]]\nx = [0.4, 101.0]\ny = [-2.0, 2.0]",
                                     2));
  EXPECT_NE(e.find("t.truck:7: the walls cover the whole start field"), std::string::npos) << e;
}

TEST(TruckWorld, MissingFileIsAnError) {
  try {
    load_truck_world("no/such/file.truck");
    FAIL() << "expected WorldError";
  } catch (const WorldError& e) {
    EXPECT_EQ(std::string(e.what()), "no/such/file.truck: cannot open the file");
  }
}

TEST(TruckWorld, RecognisesTheExtension) {
  EXPECT_TRUE(is_truck_world_file("a/b/thesis.truck"));
  EXPECT_FALSE(is_truck_world_file("a/b/maze.cfg"));
  EXPECT_FALSE(is_truck_world_file("truck"));
}

TEST(TruckWorldGeometry, RectangleIsClosed) {
  LoadedTruckWorld l = parse_truck_world(kValid, "t.truck");
  const TruckWorld& w = *l.world;
  const TruckWall& r = w.walls[0];
  EXPECT_TRUE(wall_contains(r, {45.0, 0.0}));    // on the edge
  EXPECT_TRUE(wall_contains(r, {55.0, 50.0}));   // a corner
  EXPECT_TRUE(wall_contains(r, {50.0, 0.0}));    // inside
  EXPECT_FALSE(wall_contains(r, {std::nextafter(45.0, 0.0), 0.0}));
  EXPECT_FALSE(wall_contains(r, {50.0, std::nextafter(50.0, 99.0)}));
  EXPECT_EQ(wall_containing(w, {50.0, 10.0}), 0);
  EXPECT_EQ(wall_containing(w, {10.0, 10.0}), -1);
}

TEST(TruckWorldGeometry, PolygonContainment) {
  TruckWall t;  // triangle (60,0) (70,0) (60,10), counter-clockwise
  t.vertices = {{60, 0}, {70, 0}, {60, 10}};
  t.lo = {60, 0};
  t.hi = {70, 10};
  EXPECT_TRUE(wall_contains(t, {61, 1}));
  EXPECT_TRUE(wall_contains(t, {65, 5}));    // on the hypotenuse x + y = 70
  EXPECT_FALSE(wall_contains(t, {66, 5}));
  EXPECT_FALSE(wall_contains(t, {59, 1}));
}

TEST(TruckWorldGeometry, SegmentsAgainstARectangle) {
  LoadedTruckWorld l = parse_truck_world(kValid, "t.truck");
  const TruckWall& r = l.world->walls[0];
  EXPECT_TRUE(segment_meets_wall(r, {80, 0}, {0, 0}));       // straight through
  EXPECT_TRUE(segment_meets_wall(r, {80, 50}, {0, 50}));     // along the top edge
  EXPECT_FALSE(segment_meets_wall(r, {80, 51}, {0, 51}));    // just above
  EXPECT_TRUE(segment_meets_wall(r, {60, 55}, {50, 45}));    // cuts the corner (55, 50)
  EXPECT_TRUE(segment_meets_wall(r, {60, 55}, {55, 50}));    // ends on the corner
  EXPECT_FALSE(segment_meets_wall(r, {60, 55}, {56, 51}));   // stops short
  EXPECT_FALSE(segment_meets_wall(r, {80, 0}, {56, 0}));     // stops short
  EXPECT_TRUE(segment_meets_wall(r, {50, 0}, {51, 1}));      // inside
  EXPECT_TRUE(segment_meets_wall(r, {50, 0}, {50, 0}));      // a point inside
  EXPECT_FALSE(segment_meets_wall(r, {60, -80}, {100, 0}));  // elsewhere
}

}  // namespace
}  // namespace worlds
