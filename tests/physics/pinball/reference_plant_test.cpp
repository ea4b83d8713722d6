// tests/physics/pinball/reference_plant_test.cpp: the reference plant
// against hand-computed cases (scenes written inline; expectations derived
// by hand from DYNAMICS.md in the comments), against a plain transcription
// of DYNAMICS.md without the plant's speed-ups, and against the 12 episodes
// recorded from the original Java code (data/original-edge-cases.csv).
#include "physics/pinball/reference_plant.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "physics/pinball/pinball_constants.h"
#include "base/rng.h"
#include "worlds/maze.h"
#include "base/dmath.h"

namespace pinball {
namespace {

// The four 0.01-thick walls of the original mazes.
const char* kWalls =
    "polygon 0.0 0.0 0.0 0.01 1.0 0.01 1.0 0.0\n"
    "polygon 0.0 0.0 0.01 0.0 0.01 1.0 0.0 1.0\n"
    "polygon 0.0 1.0 0.0 0.99 1.0 0.99 1.0 1.0\n"
    "polygon 1.0 1.0 0.99 1.0 0.99 0.0 1.0 0.0\n";

std::shared_ptr<const worlds::Maze> maze(const std::string& text) {
  return worlds::parse_maze(text, "inline.maze").maze;
}

// Ball radius 0.02: at velocity 1 a sub-step moves 0.001.
std::shared_ptr<const worlds::Maze> box(const std::string& extra = "",
                                        const std::string& target = "target 0.9 0.9 0.01") {
  return maze("ball 0.02\n" + target + "\nstart 0.5 0.5\n" + kWalls + extra);
}

TEST(ReferencePlant, FreeFlightWithDrag) {
  auto m = maze("ball 0.02\ntarget 0.9 0.9 0.01\n");
  BallState b{0.5, 0.5, 0.0, 0.0};
  // +x: xdot = 0.2; 20 moves of 0.2 * 0.02 / 20 -> x = 0.504; drag -> 0.199.
  StepResult r = reference_step(*m, m->target, b, kAccX);
  EXPECT_EQ(r.reward, -5.0);
  EXPECT_FALSE(r.terminal);
  EXPECT_NEAR(b.x, 0.504, 1e-13);
  EXPECT_EQ(b.y, 0.5);
  EXPECT_NEAR(b.xdot, 0.199, 1e-15);
  EXPECT_EQ(b.ydot, 0.0);
  // none: x += 0.199 * 0.02 = 0.00398; xdot = 0.199 * 0.995.
  r = reference_step(*m, m->target, b, kNone);
  EXPECT_EQ(r.reward, -1.0);
  EXPECT_NEAR(b.x, 0.50798, 1e-13);  // 40 rounded additions
  EXPECT_NEAR(b.xdot, 0.199 * 0.995, 1e-15);
  // +y then -y: ydot 0.2 * 0.995 = 0.199, then (0.199 - 0.2) * 0.995.
  reference_step(*m, m->target, b, kAccY);
  r = reference_step(*m, m->target, b, kDecY);
  EXPECT_EQ(r.reward, -5.0);
  EXPECT_NEAR(b.ydot, (0.199 - 0.2) * 0.995, 1e-15);
  EXPECT_NEAR(b.y, 0.5 + 0.2 * 0.02 + (0.199 - 0.2) * 0.02, 1e-13);
}

// Straight into each outer wall at velocity 1, starting 0.0355 from its
// inner face: after 16 moves (0.016) the centre is 0.0195 < r from the face,
// the velocity is mirrored, and the last 4 moves go back 0.004.
struct WallCase {
  const char* name;
  BallState start;
  double x, y;  // expected centre after the step
};

TEST(ReferencePlant, StraightBounceOffEachOuterWall) {
  auto m = box();
  const WallCase cases[] = {
      {"left", {0.0455, 0.5, -1.0, 0.0}, 0.0335, 0.5},
      {"right", {0.9545, 0.5, 1.0, 0.0}, 0.9665, 0.5},
      {"bottom", {0.5, 0.0455, 0.0, -1.0}, 0.5, 0.0335},
      {"top", {0.5, 0.9545, 0.0, 1.0}, 0.5, 0.9665},
  };
  for (const WallCase& c : cases) {
    SCOPED_TRACE(c.name);
    BallState b = c.start;
    StepResult r = reference_step(*m, m->target, b, kNone);
    EXPECT_EQ(r.reward, -1.0);
    EXPECT_NEAR(b.x, c.x, 1e-12);
    EXPECT_NEAR(b.y, c.y, 1e-12);
    // Mirrored, speed kept, then drag; the other component is the
    // original's trigonometric residue (~1e-16).
    EXPECT_NEAR(b.xdot, -c.start.xdot * 0.995, 1e-12);
    EXPECT_NEAR(b.ydot, -c.start.ydot * 0.995, 1e-12);
    EXPECT_NEAR(std::hypot(b.xdot, b.ydot), 0.995, 1e-15);
  }
}

TEST(ReferencePlant, SlantedBounce) {
  // The hypotenuse x + y = 1 of a triangle. Moving (-1, 0) from
  // (0.635, 0.4): the distance to the line is (x + y - 1) / sqrt 2, within
  // r = 0.02 after 7 moves (x = 0.628). Mirroring (-1, 0) about the
  // direction (-1, 1) gives (0, 1); 13 more moves raise y by 0.013.
  auto m = maze("ball 0.02\ntarget 0.9 0.9 0.01\npolygon 0.3 0.3 0.7 0.3 0.3 0.7\n");
  BallState b{0.635, 0.4, -1.0, 0.0};
  reference_step(*m, m->target, b, kNone);
  EXPECT_NEAR(b.x, 0.628, 1e-12);
  EXPECT_NEAR(b.y, 0.413, 1e-12);
  EXPECT_NEAR(b.xdot, 0.0, 1e-12);
  EXPECT_NEAR(b.ydot, 0.995, 1e-12);
}

TEST(ReferencePlant, VertexHitReversesExactly) {
  // A vertex at (0.5, 0.5) pointing +x. From x = 0.5355 at velocity -1 the
  // centre is 0.0195 from the vertex after 16 moves; the closest point of
  // both edges is the vertex, so both are hit: the velocity is reversed
  // exactly, (1, 0) (no trigonometry), and 4 moves take x to 0.5235.
  auto m = maze("ball 0.02\ntarget 0.9 0.9 0.01\npolygon 0.5 0.5 0.3 0.4 0.3 0.6\n");
  BallState b{0.5355, 0.5, -1.0, 0.0};
  reference_step(*m, m->target, b, kNone);
  EXPECT_NEAR(b.x, 0.5235, 1e-12);
  EXPECT_EQ(b.y, 0.5);
  EXPECT_EQ(b.xdot, 1.0 * 0.995);
  EXPECT_EQ(b.ydot, 0.0);
}

TEST(ReferencePlant, TwoObstacleHitReverses) {
  // Diagonally into the bottom-left corner at (-1, -1): after 16 moves the
  // centre (0.0295, 0.0295) is 0.0195 from the left wall's face and from
  // the bottom wall's face, two polygons in one sub-step: reversed to
  // (1, 1) exactly; 4 moves back.
  auto m = box();
  BallState b{0.0455, 0.0455, -1.0, -1.0};
  reference_step(*m, m->target, b, kNone);
  EXPECT_NEAR(b.x, 0.0335, 1e-12);
  EXPECT_NEAR(b.y, 0.0335, 1e-12);
  EXPECT_EQ(b.xdot, 0.995);
  EXPECT_EQ(b.ydot, 0.995);
}

TEST(ReferencePlant, ExtraMoveAfterLastSubStepCollision) {
  // From x = 0.0495 at -1 the wall is reached on the 20th move (x = 0.0295);
  // after the mirror the ball makes a 21st move, to 0.0305 (not 0.0295).
  auto m = box();
  BallState b{0.0495, 0.5, -1.0, 0.0};
  reference_step(*m, m->target, b, kNone);
  EXPECT_NEAR(b.x, 0.0305, 1e-12);
  EXPECT_NEAR(b.xdot, 0.995, 1e-12);
  // A hit on the 19th move (from 0.0488: x = 0.0298) gets no extra move:
  // 19 moves in, 1 back.
  BallState c{0.0488, 0.5, -1.0, 0.0};
  reference_step(*m, m->target, c, kNone);
  EXPECT_NEAR(c.x, 0.0488 - 0.019 + 0.001, 1e-12);
}

TEST(ReferencePlant, TargetEntryMidStep) {
  // Target (0.5, 0.5), radius 0.04. From x = 0.5505 at -1 the centre is
  // strictly inside after 11 moves (distance 0.0395): the step returns
  // +10,000 at once, with that mid-step state and no drag.
  auto m = maze("ball 0.02\ntarget 0.5 0.5 0.04\n");
  BallState b{0.5505, 0.5, -1.0, 0.0};
  StepResult r = reference_step(*m, m->target, b, kNone);
  EXPECT_TRUE(r.terminal);
  EXPECT_EQ(r.reward, 10000.0);
  EXPECT_NEAR(b.x, 0.5395, 1e-12);
  EXPECT_EQ(b.xdot, -1.0);
  // Only the centre counts: a ball overlapping the target disc by its own
  // radius but with its centre outside does not end the episode.
  BallState c{0.5, 0.5 + 0.04 + 0.005, 0.0, 0.0};
  EXPECT_FALSE(reference_step(*m, m->target, c, kNone).terminal);
  // Another exit than the maze's (goal diversity) is honoured.
  worlds::Circle other{{0.2, 0.2}, 0.04};
  BallState d{0.2405, 0.2, 0.0, 0.0};
  EXPECT_TRUE(reference_step(*m, other, d, kDecX).terminal);
}

TEST(ReferencePlant, ClipOnEveryActionOnly) {
  auto m = maze("ball 0.02\ntarget 0.9 0.9 0.01\n");
  // +x on 0.95 gives 1.15, clipped to 1; -y on -0.95 gives -1.15 -> -1.
  BallState b{0.5, 0.5, 0.95, -0.95};
  reference_step(*m, m->target, b, kAccX);
  EXPECT_EQ(b.xdot, 1.0 * 0.995);
  EXPECT_EQ(b.ydot, -0.95 * 0.995);
  BallState c{0.5, 0.5, 0.1, -0.95};
  reference_step(*m, m->target, c, kDecY);
  EXPECT_EQ(c.ydot, -1.0 * 0.995);
  // "none" clips too (a component above 1 after a slanted bounce).
  BallState d{0.5, 0.5, 1.3, -1.2};
  reference_step(*m, m->target, d, kNone);
  EXPECT_EQ(d.xdot, 0.995);
  EXPECT_EQ(d.ydot, -0.995);
  EXPECT_NEAR(d.x, 0.5 + 0.02, 1e-15);
}

TEST(ReferencePlant, BoundsNet) {
  auto m = maze("ball 0.015\ntarget 0.5 0.06 0.04\n");
  // x < 0: placed at 0.05, both velocities zeroed, although +y was applied
  // (y moved by 0.2 * 0.015 first).
  BallState b{-0.02, 0.5, 0.0, 0.0};
  reference_step(*m, m->target, b, kAccY);
  EXPECT_EQ(b.x, 0.05);
  EXPECT_NEAR(b.y, 0.5 + 0.2 * 0.015, 1e-15);
  EXPECT_EQ(b.xdot, 0.0);
  EXPECT_EQ(b.ydot, 0.0);
  // x > 1 and y > 1: (0.95, 0.95).
  BallState c{1.03, 1.04, 0.0, 0.0};
  reference_step(*m, m->target, c, kNone);
  EXPECT_EQ(c.x, 0.95);
  EXPECT_EQ(c.y, 0.95);
  // y < 0 only.
  BallState d{0.3, -0.01, 0.0, 0.0};
  reference_step(*m, m->target, d, kNone);
  EXPECT_EQ(d.x, 0.3);
  EXPECT_EQ(d.y, 0.05);
}

// --- A plain transcription of DYNAMICS.md, without the plant's candidate
// and bounding-box filters: the plant must equal it bit for bit.
double angle(double ax, double ay, double bx, double by) {
  double d = dmath::atan2(ax, ay) - dmath::atan2(bx, by);
  return d < 0 ? d + 2 * std::numbers::pi : d;
}

StepResult plain_step(const worlds::Maze& m, BallState& b, int action) {
  const double r = m.ball_radius, pi = std::numbers::pi;
  double dx[] = {0.2, 0, -0.2, 0, 0}, dy[] = {0, 0.2, 0, -0.2, 0};
  b.xdot = std::min(1.0, std::max(-1.0, b.xdot + dx[action]));
  b.ydot = std::min(1.0, std::max(-1.0, b.ydot + dy[action]));
  for (int i = 0; i < 20; ++i) {
    b.x += b.xdot * r / 20.0;
    b.y += b.ydot * r / 20.0;
    int hits = 0;
    double sx = 0, sy = 0;
    for (const auto& p : m.polygons) {
      if (b.x - r > p.hi.x || b.x + r < p.lo.x || b.y - r > p.hi.y || b.y + r < p.lo.y) continue;
      int edges = 0;
      size_t first = 0;
      const size_t n = p.vertices.size();
      for (size_t k = 0; k < n; ++k) {
        worlds::Vec2 a = p.vertices[k], c = p.vertices[(k + 1) % n];
        double ex = c.x - a.x, ey = c.y - a.y;
        double s = ((b.x - a.x) * ex + (b.y - a.y) * ey) / (ex * ex + ey * ey);
        s = s > 1 ? 1 : (s < 0 ? 0 : s);
        double px = a.x + ex * s, py = a.y + ey * s;
        if ((b.x - px) * (b.x - px) + (b.y - py) * (b.y - py) > r * r) continue;
        double t = angle(px - b.x, py - b.y, b.xdot, b.ydot);
        if (t > pi) t = 2 * pi - t;
        if (t > pi / 1.99) continue;
        if (edges++ == 0) first = k;
      }
      if (!edges) continue;
      ++hits;
      if (edges > 1) {
        sx -= b.xdot;
        sy -= b.ydot;
      } else {
        worlds::Vec2 a = p.vertices[first], c = p.vertices[(first + 1) % n];
        double ox = a.x - c.x, oy = a.y - c.y;
        if (ox < 0) { ox = -ox; oy = -oy; }
        double th = angle(b.xdot, b.ydot, ox, oy) - pi;
        if (th < 0) th += 2 * pi;
        th += angle(-1, 0, ox, oy);
        if (th > 2 * pi) th -= 2 * pi;
        double v = std::sqrt(b.xdot * b.xdot + b.ydot * b.ydot);
        sx += v * dmath::cos(th);
        sy += v * dmath::sin(th);
      }
    }
    if (hits == 1) {
      b.xdot = sx;
      b.ydot = sy;
      if (i == 19) {
        b.x += b.xdot * r / 20.0;
        b.y += b.ydot * r / 20.0;
      }
    } else if (hits > 1) {
      b.xdot = -b.xdot;
      b.ydot = -b.ydot;
    }
    double tx = b.x - m.target.centre.x, ty = b.y - m.target.centre.y;
    if (std::sqrt(tx * tx + ty * ty) < m.target.radius) return {10000, true};
  }
  b.xdot *= 0.995;
  b.ydot *= 0.995;
  bool placed = false;
  if (b.x > 1) { b.x = 0.95; placed = true; }
  if (b.x < 0) { b.x = 0.05; placed = true; }
  if (b.y > 1) { b.y = 0.95; placed = true; }
  if (b.y < 0) { b.y = 0.05; placed = true; }
  if (placed) b.xdot = b.ydot = 0;
  return {action == 4 ? -1.0 : -5.0, false};
}

TEST(ReferencePlant, EqualsPlainTranscriptionBitForBit) {
  for (const char* file : {"pinball_hard", "pinball_simple", "pinball_pockets"}) {
    SCOPED_TRACE(file);
    auto m = worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/" + file + ".maze").maze;
    sbb::Rng rng(2024, 5);
    int bounces = 0;
    for (int e = 0; e < 40; ++e) {
      worlds::Vec2 p{rng.uniform(), rng.uniform()};
      if (!worlds::ball_clear_of_obstacles(*m, p, m->ball_radius)) continue;
      BallState a{p.x, p.y, 0, 0}, b = a;
      for (int t = 0; t < 400; ++t) {
        int action = static_cast<int>(rng.below(5));
        double before = std::hypot(a.xdot, a.ydot);
        StepResult ra = reference_step(*m, m->target, a, action);
        StepResult rb = plain_step(*m, b, action);
        ASSERT_EQ(a, b) << "episode " << e << " step " << t;
        ASSERT_EQ(ra.reward, rb.reward);
        ASSERT_EQ(ra.terminal, rb.terminal);
        if (ra.terminal) break;
        bounces += std::abs(std::hypot(a.xdot, a.ydot) - before) > 0.25;
      }
    }
    EXPECT_GT(bounces, 0);  // the episodes did exercise collisions
  }
}

// --- The 12 episodes recorded from the original Java code -----------------

struct Row {
  int episode, step, action;
  double x, y, xdot, ydot, reward;
  int terminal;
};

std::vector<Row> read_csv(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "episode,step,action,x,y,xdot,ydot,reward,terminal");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::stringstream s(line);
    std::string f[9];
    for (auto& x : f) std::getline(s, x, ',');
    rows.push_back({std::stoi(f[0]), std::stoi(f[1]), std::stoi(f[2]), std::stod(f[3]),
                    std::stod(f[4]), std::stod(f[5]), std::stod(f[6]), std::stod(f[7]),
                    std::stoi(f[8])});
  }
  return rows;
}

TEST(ReferencePlant, ReproducesTheOriginalsRecordedEpisodes) {
  auto m = worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze").maze;
  auto rows = read_csv(std::string(SBB_SOURCE_DIR) + "/tests/physics/pinball/data/original-edge-cases.csv");
  ASSERT_EQ(rows.size(), 318u);
  BallState b;
  int episodes = 0;
  double worst = 0.0;
  for (const Row& row : rows) {
    if (row.step == 0) {
      b = {row.x, row.y, row.xdot, row.ydot};
      ++episodes;
      continue;
    }
    SCOPED_TRACE("episode " + std::to_string(row.episode) + " step " + std::to_string(row.step));
    StepResult r = reference_step(*m, m->target, b, row.action);
    EXPECT_EQ(r.reward, row.reward);
    EXPECT_EQ(r.terminal ? 1 : 0, row.terminal);
    for (auto [got, want] : {std::pair{b.x, row.x}, std::pair{b.y, row.y},
                             std::pair{b.xdot, row.xdot}, std::pair{b.ydot, row.ydot}}) {
      EXPECT_NEAR(got, want, 1e-9);
      worst = std::max(worst, std::abs(got - want));
    }
  }
  EXPECT_EQ(episodes, 12);
  RecordProperty("worst_abs_error", std::to_string(worst));
}

}  // namespace
}  // namespace pinball
