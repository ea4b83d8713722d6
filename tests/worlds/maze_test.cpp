// tests/worlds/maze_test.cpp: the maze loader (worlds/maze.h): every error
// names the file, the line and what was expected; warnings for what the
// original tolerates; every shipped maze loads; the geometry helpers.
#include "worlds/maze.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "worlds/world_error.h"

namespace worlds {
namespace {

const std::string kHead = "ball 0.015\ntarget 0.5 0.06 0.04\nstart 0.2 0.9\n";

// The message of the WorldError that parsing `text` throws ("" if none).
std::string error_of(const std::string& text) {
  try {
    parse_maze(text, "bad.maze");
  } catch (const WorldError& e) {
    return e.what();
  }
  return "";
}

struct BadCase {
  const char* name;
  std::string text;
  const char* expected;  // the whole "FILE:LINE: ..." prefix or a substring
};

TEST(Maze, EveryInvalidMazeGivesItsError) {
  const BadCase cases[] = {
      {"odd coordinate count", kHead + "polygon 0.1 0.1 0.2 0.1 0.2\n",
       "bad.maze:4: polygon: expected x y pairs, got an odd count of 5 numbers"},
      {"odd start count", "ball 0.015\ntarget 0.5 0.06 0.04\nstart 0.2 0.9 0.3\n",
       "bad.maze:3: start: expected x y pairs, got an odd count of 3 numbers"},
      {"fewer than 3 vertices", kHead + "polygon 0.1 0.1 0.2 0.1\n",
       "bad.maze:4: polygon: expected at least 3 distinct vertices, got 2"},
      {"repeated vertices leave 2", kHead + "polygon 0.1 0.1 0.2 0.1 0.2 0.1 0.1 0.1\n",
       "bad.maze:4: polygon: expected at least 3 distinct vertices, got 2"},
      {"not a number", kHead + "polygon 0.1 0.1 0.2 abc 0.2 0.2\n",
       "bad.maze:4: polygon: expected a number, got \"abc\" (value 4)"},
      {"trailing junk", kHead + "polygon 0.1 0.1 0.2 0.1x 0.2 0.2\n",
       "bad.maze:4: polygon: expected a number, got \"0.1x\" (value 4)"},
      {"NaN", kHead + "polygon 0.1 0.1 0.2 nan 0.2 0.2\n",
       "bad.maze:4: polygon: expected a finite number, got \"nan\" (value 4)"},
      {"inf", "ball inf\ntarget 0.5 0.06 0.04\n",
       "bad.maze:1: ball: expected a finite number, got \"inf\" (value 1)"},
      {"huge", "ball 1e999\ntarget 0.5 0.06 0.04\n",
       "bad.maze:1: ball: expected a finite number, got \"1e999\" (value 1)"},
      {"vertex outside the square", kHead + "polygon 0.1 0.1 1.2 0.1 0.2 0.2\n",
       "bad.maze:4: polygon: expected a coordinate in [0, 1], got 1.2 (value 3)"},
      {"start outside the square", "ball 0.015\ntarget 0.5 0.06 0.04\nstart 0.2 -0.1\n",
       "bad.maze:3: start: expected a coordinate in [0, 1], got -0.1 (value 2)"},
      {"target outside the square", "ball 0.015\ntarget 0.5 1.06 0.04\n",
       "bad.maze:2: target: expected a coordinate in [0, 1], got 1.06 (value 2)"},
      {"missing ball", "target 0.5 0.06 0.04\nstart 0.2 0.9\n",
       "bad.maze: no ball line; expected \"ball R\""},
      {"missing target", "ball 0.015\nstart 0.2 0.9\n",
       "bad.maze: no target line; expected \"target X Y RADIUS\""},
      {"start inside an obstacle",
       "ball 0.015\ntarget 0.5 0.06 0.04\n\nstart 0.2 0.9 0.45 0.45\npolygon 0.4 0.4 0.6 0.4 0.6 0.6 0.4 0.6\n",
       "bad.maze:4: start: expected a free position, but start (0.45, 0.45) is inside the "
       "polygon of line 5"},
      {"start inside the target", "ball 0.015\ntarget 0.5 0.06 0.04\nstart 0.51 0.07\n",
       "bad.maze:3: start: expected a position outside the target, but start"},
      {"self-intersecting (bow tie)", kHead + "polygon 0.1 0.1 0.3 0.3 0.3 0.1 0.1 0.3\n",
       "bad.maze:4: polygon: expected a simple polygon, but its edges 1 and 3 cross: edge 1 "
       "(0.1, 0.1)-(0.3, 0.3), edge 3 (0.3, 0.1)-(0.1, 0.3)"},
      // Issue 20 bug 8: a bow tie's zero area was called "collinear".
      {"bow tie of zero area", kHead + "polygon 0.25 0.25 0.75 0.75 0.75 0.25 0.25 0.75\n",
       "bad.maze:4: polygon: expected a simple polygon, but its edges 1 and 3 cross"},
      {"self-touching", kHead + "polygon 0.1 0.1 0.5 0.1 0.5 0.5 0.3 0.1 0.1 0.5\n",
       "expected a simple polygon"},
      {"folding back", kHead + "polygon 0.1 0.1 0.5 0.1 0.3 0.1 0.3 0.4\n",
       "expected a simple polygon, but edge 2"},
      {"collinear", kHead + "polygon 0.1 0.1 0.2 0.2 0.3 0.3\n",
       "bad.maze:4: polygon: expected a polygon with an area, but its vertices are collinear"},
      {"second ball line", "ball 0.015\ntarget 0.5 0.06 0.04\nball 0.02\n",
       "bad.maze:3: ball: expected one ball line, found a second one (the first is at line 1)"},
      {"second target line", "ball 0.015\ntarget 0.5 0.06 0.04\ntarget 0.5 0.5 0.04\n",
       "bad.maze:3: target: expected one target line"},
      {"ball radius zero", "ball 0\ntarget 0.5 0.06 0.04\n",
       "bad.maze:1: ball: expected a radius in (0, 0.5), got 0"},
      {"ball line count", "ball 0.01 0.02\ntarget 0.5 0.06 0.04\n",
       "bad.maze:1: ball: expected one number, the radius, got 2"},
      {"target line count", "ball 0.01\ntarget 0.5 0.06\n",
       "bad.maze:2: target: expected three numbers, X Y RADIUS, got 2"},
      {"empty start", "ball 0.01\ntarget 0.5 0.06 0.04\nstart\n",
       "bad.maze:3: start: expected at least one x y pair"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.name);
    std::string e = error_of(c.text);
    ASSERT_FALSE(e.empty()) << "no error";
    EXPECT_NE(e.find(c.expected), std::string::npos) << e;
  }
}

TEST(Maze, ReadsTheFormat) {
  auto m = parse_maze(
               "# a comment line\n"
               "   # an indented comment\n"
               "ball 0.02\r\n"
               "target\t0.9 0.2 0.04\n"
               "\n"
               "start 0.2 0.9 +0.3 0.8\n"
               "polygon 0.35 0.4 0.45 0.55 0.43 0.65 0.3 0.7 0.45 0.7 0.5 0.6 0.45 0.35\n"
               "polygon 0.6 0.6 0.7 0.6 0.7 0.7",  // no final newline
               "ok.maze")
               .maze;
  EXPECT_EQ(m->file_name, "ok.maze");
  EXPECT_EQ(m->ball_radius, 0.02);
  EXPECT_EQ(m->target.centre, (Vec2{0.9, 0.2}));
  EXPECT_EQ(m->target.radius, 0.04);
  ASSERT_EQ(m->starts.size(), 2u);
  EXPECT_EQ(m->starts[1], (Vec2{0.3, 0.8}));
  EXPECT_EQ(m->start_lines, (std::vector<int>{6, 6}));
  ASSERT_EQ(m->polygons.size(), 2u);
  EXPECT_EQ(m->polygons[0].vertices.size(), 7u);
  EXPECT_EQ(m->polygons[0].line, 7);
  EXPECT_EQ(m->polygons[0].lo, (Vec2{0.3, 0.35}));
  EXPECT_EQ(m->polygons[0].hi, (Vec2{0.5, 0.7}));
  EXPECT_EQ(m->polygons[1].line, 8);
  EXPECT_EQ(m->ball_line, 3);
  EXPECT_EQ(m->target_line, 4);
  EXPECT_NE(m->source_text.find("# a comment line"), std::string::npos);
}

TEST(Maze, WarnsAboutWhatTheOriginalTolerates) {
  auto loaded = parse_maze(kHead +
                               "polygon 0.1 0.1 0.2 0.1 0.2 0.2\n"
                               "drag 0.99\n"
                               "polygon 0.2 0.1 0.2 0.2 0.1 0.1\n"   // the same, rotated
                               "polygon 0.6 0.6 0.7 0.6 0.7 0.6 0.7 0.7 0.6 0.6\n"
                               "start 0.8 0.8\n",
                           "w.maze");
  const auto& w = loaded.warnings;
  ASSERT_EQ(w.size(), 5u);  // the fifth: its outer wall is open (below)
  EXPECT_EQ(w[0], "w.maze:5: warning: unknown keyword \"drag\" (line ignored; expected ball, "
                  "target, start or polygon)");
  EXPECT_NE(w[1].find("w.maze:6: warning: polygon repeats the polygon of line 4"),
            std::string::npos);
  EXPECT_NE(w[2].find("w.maze:7: warning: polygon repeats a vertex"), std::string::npos);
  EXPECT_NE(w[3].find("w.maze:8: warning: a second start line (the first is at line 3)"),
            std::string::npos);
  EXPECT_EQ(loaded.maze->polygons.size(), 3u);  // the repeat is kept
  EXPECT_EQ(loaded.maze->polygons[2].vertices.size(), 3u);
  EXPECT_EQ(loaded.maze->starts.size(), 2u);

  auto overlap = parse_maze("ball 0.05\ntarget 0.5 0.06 0.04\nstart 0.22 0.15\n"
                            "polygon 0.1 0.1 0.2 0.1 0.2 0.2\n",
                            "o.maze");
  ASSERT_EQ(overlap.warnings.size(), 2u);  // and the open outer wall
  EXPECT_EQ(overlap.warnings[1],
            "o.maze:3: warning: start (0.22, 0.15): the ball (radius 0.05) overlaps an obstacle");

  auto nostart = parse_maze("ball 0.05\ntarget 0.5 0.06 0.04\n", "n.maze");
  ASSERT_EQ(nostart.warnings.size(), 2u);  // and the open outer wall
  EXPECT_NE(nostart.warnings[0].find("n.maze: warning: no start line"), std::string::npos);
}

// Issue 20: a maze whose outer wall is open is warned about, at the first
// place found; four border polygons close it (the shipped mazes' are tested
// to load without a warning below).
TEST(Maze, AnOpenOuterWallIsWarnedAbout) {
  const std::string head = "ball 0.015\ntarget 0.5 0.5 0.04\nstart 0.2 0.2\n";
  const std::string border = "polygon 0 0 1 0 1 0.01 0 0.01\n"     // bottom (y = 0)
                             "polygon 0 0.99 1 0.99 1 1 0 1\n"     // top
                             "polygon 0 0 0.01 0 0.01 1 0 1\n"     // left
                             "polygon 0.99 0 1 0 1 1 0.99 1\n";    // right
  EXPECT_TRUE(parse_maze(head + border, "closed.maze").warnings.empty());
  // Without the right-hand wall: open where x = 1.
  std::string open = border.substr(0, border.rfind("polygon 0.99"));
  auto loaded = parse_maze(head + open, "open.maze");
  ASSERT_EQ(loaded.warnings.size(), 1u);
  EXPECT_NE(loaded.warnings[0].find("open.maze: warning: the outer wall is open near (0.995, "),
            std::string::npos) << loaded.warnings[0];
  // A gap of 0.1 in the bottom wall.
  std::string gap = "polygon 0 0 0.4 0 0.4 0.01 0 0.01\npolygon 0.5 0 1 0 1 0.01 0.5 0.01\n" +
                    border.substr(border.find("polygon 0 0.99"));
  auto gapped = parse_maze(head + gap, "gap.maze");
  ASSERT_EQ(gapped.warnings.size(), 1u);
  EXPECT_NE(gapped.warnings[0].find("the outer wall is open near (0.4"), std::string::npos)
      << gapped.warnings[0];
}

TEST(Maze, EveryShippedMazeLoadsCleanly) {
  namespace fs = std::filesystem;
  int count = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(SBB_SOURCE_DIR) / "data" / "worlds")) {
    if (entry.path().extension() != ".maze") continue;
    SCOPED_TRACE(entry.path().string());
    LoadedMaze m = load_maze(entry.path());
    EXPECT_TRUE(m.warnings.empty()) << m.warnings.front();
    EXPECT_GE(m.maze->polygons.size(), 4u);
    EXPECT_FALSE(m.maze->starts.empty());
    // Each file begins with comment lines naming its source.
    EXPECT_EQ(m.maze->source_text.rfind("# ", 0), 0u);
    ++count;
  }
  EXPECT_GE(count, 3);
}

TEST(Maze, TheThesisMazeIsTheOriginalHardMap) {
  auto m = load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze").maze;
  EXPECT_EQ(m->ball_radius, 0.015);
  EXPECT_EQ(m->target.centre, (Vec2{0.5, 0.06}));
  EXPECT_EQ(m->target.radius, 0.04);
  ASSERT_EQ(m->starts.size(), 1u);
  EXPECT_EQ(m->starts[0], (Vec2{0.055, 0.95}));
  ASSERT_EQ(m->polygons.size(), 18u);
  // A long decimal of the original kept exactly.
  EXPECT_EQ(m->polygons[4].vertices[2].x, 0.33199999999999996);
  auto s = load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_simple.maze").maze;
  EXPECT_EQ(s->ball_radius, 0.02);
  EXPECT_EQ(s->target.centre, (Vec2{0.9, 0.2}));
  EXPECT_EQ(s->polygons.size(), 10u);
}

TEST(Maze, MissingFileIsAnError) {
  try {
    load_maze("no/such/file.maze");
    FAIL();
  } catch (const WorldError& e) {
    EXPECT_EQ(std::string(e.what()), "no/such/file.maze: cannot open the maze file");
  }
}

TEST(MazeGeometry, InsideAndDistanceForANonConvexPolygon) {
  // An L: the notch (0.3, 0.3) is outside, the arms inside.
  auto m = parse_maze("ball 0.01\ntarget 0.9 0.9 0.01\n"
                      "polygon 0.1 0.1 0.5 0.1 0.5 0.2 0.2 0.2 0.2 0.5 0.1 0.5\n",
                      "l.maze")
               .maze;
  const Polygon& l = m->polygons[0];
  EXPECT_TRUE(inside_polygon(l, {0.15, 0.4}));
  EXPECT_TRUE(inside_polygon(l, {0.4, 0.15}));
  EXPECT_FALSE(inside_polygon(l, {0.3, 0.3}));
  EXPECT_FALSE(inside_polygon(l, {0.5, 0.15}));  // on the boundary
  EXPECT_NEAR(distance_to_boundary(l, {0.3, 0.3}), 0.1, 1e-15);
  EXPECT_NEAR(distance_to_boundary(l, {0.6, 0.1}), 0.1, 1e-15);
  EXPECT_NEAR(distance_to_boundary(l, {0.25, 0.25}), 0.05, 1e-15);
  EXPECT_NEAR(distance_to_boundary(l, {0.6, 0.3}), std::hypot(0.1, 0.1), 1e-15);  // a vertex
  EXPECT_EQ(polygon_containing(*m, {0.15, 0.4}), 0);
  EXPECT_EQ(polygon_containing(*m, {0.3, 0.3}), -1);
  EXPECT_TRUE(ball_clear_of_obstacles(*m, {0.3, 0.3}, 0.099));
  EXPECT_FALSE(ball_clear_of_obstacles(*m, {0.3, 0.3}, 0.101));
  EXPECT_FALSE(ball_clear_of_obstacles(*m, {0.15, 0.4}, 0.001));
  EXPECT_GT(twice_signed_area(l), 0.0);  // counter-clockwise
  EXPECT_NEAR(twice_signed_area(l), 2 * (0.4 * 0.1 + 0.1 * 0.3), 1e-15);
}

TEST(MazeGeometry, SegmentsIntersect) {
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 1}, {0, 1}, {1, 0}));
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {0, 1}, {1, 1}));
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 0}, {0.5, 0}, {0.5, 1}));  // touching
  EXPECT_TRUE(segments_intersect({0, 0}, {1, 0}, {0.5, 0}, {2, 0}));    // collinear overlap
  EXPECT_FALSE(segments_intersect({0, 0}, {1, 0}, {1.5, 0}, {2, 0}));   // collinear apart
}

// Issue 14: a truck world given where a maze is expected said only "no ball
// line" (or failed on its "polygon = [...]" line); say what the file is.
TEST(Maze, ATruckWorldIsRecognised) {
  for (const char* name : {"thesis.truck", "two_walls.truck"}) {
    std::string e;
    try {
      load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/" + name);
    } catch (const WorldError& err) {
      e = err.what();
    }
    EXPECT_NE(e.find("this looks like a truck world, not a pinball maze"), std::string::npos)
        << name << ": " << e;
  }
  // A [truck] table with a maze-looking line is still recognised.
  EXPECT_NE(error_of("[truck]\npolygon = [[0, 0], [1, 0], [1, 1]]\n").find("looks like a truck world"),
            std::string::npos);
  // TOML without [truck], and text that is neither, keep their own errors.
  EXPECT_EQ(error_of("a = 1\n").rfind("bad.maze: no ball line", 0), 0u) << error_of("a = 1\n");
  EXPECT_EQ(error_of("ball x\n").rfind("bad.maze:1: ball: expected a number", 0), 0u)
      << error_of("ball x\n");
}

}  // namespace
}  // namespace worlds
