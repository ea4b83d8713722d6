// physics/pinball/reference_plant.cpp: the original's step, operation by
// operation (DYNAMICS.md). The angle arithmetic (atan2 of (x, y), wrapped
// into [0, 2 pi)) is the original's, kept so that rounding matches it.
#include "physics/pinball/reference_plant.h"

#include <cmath>
#include <numbers>

#include "physics/pinball/pinball_constants.h"
#include "base/dmath.h"

namespace pinball {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Polygons near the ball kept per step (more: every polygon is tested).
constexpr int kMaxCandidates = 64;

// The original's angle difference: atan2 of (x, y) (sic), wrapped to be >= 0.
double angle_between(double ax, double ay, double bx, double by) {
  double d = dmath::atan2(ax, ay) - dmath::atan2(bx, by);
  if (d < 0.0) d += kTwoPi;
  return d;
}

// True if the ball touches edge a-b (closest point within r) while heading
// towards it (angle to the closest point at most pi / 1.99). `reach` is r
// plus a relative 1e-9: a centre farther than that from the edge's bounding
// box is rejected before the original's arithmetic, which could not have
// found it within r either (rounding there is ~1e-16), so the filter only
// saves time and never changes a decision.
bool edge_hit(const BallState& ball, double r, double reach, worlds::Vec2 a, worlds::Vec2 b) {
  if (ball.x + reach < (a.x < b.x ? a.x : b.x) || ball.x - reach > (a.x < b.x ? b.x : a.x) ||
      ball.y + reach < (a.y < b.y ? a.y : b.y) || ball.y - reach > (a.y < b.y ? b.y : a.y))
    return false;
  double ex = b.x - a.x, ey = b.y - a.y;
  double dx = ball.x - a.x, dy = ball.y - a.y;
  double s = (dx * ex + dy * ey) / (ex * ex + ey * ey);
  if (s > 1.0) s = 1.0;
  else if (s < 0.0) s = 0.0;
  double cx = a.x + ex * s, cy = a.y + ey * s;
  double ox = ball.x - cx, oy = ball.y - cy;
  if (ox * ox + oy * oy > r * r) return false;
  double angle = angle_between(cx - ball.x, cy - ball.y, ball.xdot, ball.ydot);
  if (angle > kPi) angle = kTwoPi - angle;
  return !(angle > kPi / kHeadingDivisor);
}

// The velocity mirrored about edge a-b (vertices k, k+1), speed kept (the original's
// formulation through angles).
void mirror(const BallState& ball, worlds::Vec2 a, worlds::Vec2 b, double& vx, double& vy) {
  // The edge's direction, from vertex k+1 to vertex k, turned to point
  // towards +x (as the original does; a vertical edge keeps its direction).
  double ox = a.x - b.x, oy = a.y - b.y;
  if (ox < 0.0) {
    ox = b.x - a.x;
    oy = b.y - a.y;
  }
  double theta = angle_between(ball.xdot, ball.ydot, ox, oy) - kPi;
  if (theta < 0.0) theta += kTwoPi;
  theta += angle_between(-1.0, 0.0, ox, oy);
  if (theta > kTwoPi) theta -= kTwoPi;
  double speed = std::sqrt(ball.xdot * ball.xdot + ball.ydot * ball.ydot);
  vx = speed * dmath::cos(theta);
  vy = speed * dmath::sin(theta);
}

void move(BallState& ball, double r) {
  ball.x += ball.xdot * r / static_cast<double>(kSubSteps);
  ball.y += ball.ydot * r / static_cast<double>(kSubSteps);
}

double clip(double v) {
  if (v > kVelocityClip) return kVelocityClip;
  if (v < -kVelocityClip) return -kVelocityClip;
  return v;
}

// The polygons a step can reach from `ball`, into `candidates` (their
// indices); returns how many, or kMaxCandidates + 1 for too many (then
// every polygon is tested). Collisions keep the speed, so in its at most
// 21 moves the centre stays within `travel` of where it starts; only these
// are tested (the others would fail the bounding-box test in every
// sub-step), which saves time and changes nothing.
int reachable_polygons(const worlds::Maze& maze, const BallState& ball, double r,
                       int (&candidates)[kMaxCandidates]) {
  const double speed = std::sqrt(ball.xdot * ball.xdot + ball.ydot * ball.ydot);
  const double travel = speed * r * (kSubSteps + 1) / kSubSteps * (1.0 + 1e-9) + 1e-12;
  const double span = r + travel;
  int count = 0;
  const int polygons = static_cast<int>(maze.polygons.size());
  for (int k = 0; k < polygons && count <= kMaxCandidates; ++k) {
    const worlds::Polygon& poly = maze.polygons[static_cast<size_t>(k)];
    if (ball.x - span > poly.hi.x || ball.x + span < poly.lo.x || ball.y - span > poly.hi.y ||
        ball.y + span < poly.lo.y)
      continue;
    if (count < kMaxCandidates) candidates[count] = k;
    ++count;
  }
  return count;
}

// One sub-step's collision with the polygons tested (`all` of them, or the
// first `tested` of `candidates`): one polygon hit reflects the velocity off
// the edge hit (reversed at a vertex or on both faces of a thin wall), more
// than one reverses it. Returns true if exactly one was hit.
bool collide(const worlds::Maze& maze, BallState& ball, double r, double reach, bool all,
             const int* candidates, int tested) {
  int polygons_hit = 0;
  double sum_x = 0.0, sum_y = 0.0;
  for (int c = 0; c < tested; ++c) {
    const worlds::Polygon& poly = maze.polygons[static_cast<size_t>(all ? c : candidates[c])];
    if (ball.x - r > poly.hi.x || ball.x + r < poly.lo.x || ball.y - r > poly.hi.y ||
        ball.y + r < poly.lo.y)
      continue;
    const auto& v = poly.vertices;
    const size_t n = v.size();
    int edges_hit = 0;
    size_t first = 0;
    for (size_t k = 0; k < n; ++k) {
      if (edge_hit(ball, r, reach, v[k], v[k + 1 == n ? 0 : k + 1])) {
        if (edges_hit == 0) first = k;
        ++edges_hit;
      }
    }
    if (edges_hit == 0) continue;
    ++polygons_hit;
    if (edges_hit > 1) {  // a vertex, or both faces of a thin wall
      sum_x += -ball.xdot;
      sum_y += -ball.ydot;
    } else {
      double vx, vy;
      mirror(ball, v[first], v[first + 1 == n ? 0 : first + 1], vx, vy);
      sum_x += vx;
      sum_y += vy;
    }
  }
  if (polygons_hit == 1) {
    ball.xdot = sum_x;
    ball.ydot = sum_y;
  } else if (polygons_hit > 1) {
    ball.xdot = -ball.xdot;
    ball.ydot = -ball.ydot;
  }
  return polygons_hit == 1;
}

}  // namespace

StepResult reference_step(const worlds::Maze& maze, const worlds::Circle& exit,
                          BallState& ball, int action) {
  const double r = maze.ball_radius;
  const double reach = r * (1.0 + 1e-9);

  // 1. Impulse and clip, once per action step.
  switch (action) {
    case kAccX: ball.xdot += kImpulse; break;
    case kAccY: ball.ydot += kImpulse; break;
    case kDecX: ball.xdot -= kImpulse; break;
    case kDecY: ball.ydot -= kImpulse; break;
    default: break;
  }
  ball.xdot = clip(ball.xdot);
  ball.ydot = clip(ball.ydot);

  // The polygons this step can reach.
  int candidates[kMaxCandidates];
  const int count = reachable_polygons(maze, ball, r, candidates);
  const bool all = count > kMaxCandidates;  // too many: test every polygon
  const int tested = all ? static_cast<int>(maze.polygons.size()) : count;

  // 2. Sub-steps: move, collide, target test.
  for (int i = 0; i < kSubSteps; ++i) {
    move(ball, r);
    if (collide(maze, ball, r, reach, all, candidates, tested) && i == kSubSteps - 1)
      move(ball, r);
    double tx = ball.x - exit.centre.x, ty = ball.y - exit.centre.y;
    if (std::sqrt(tx * tx + ty * ty) < exit.radius) return {kRewardGoal, true};
  }

  // 3. Drag; 4. bounds net.
  ball.xdot *= kDrag;
  ball.ydot *= kDrag;
  bool placed = false;
  if (ball.x > 1.0) { ball.x = kBoundsHigh; placed = true; }
  if (ball.x < 0.0) { ball.x = kBoundsLow; placed = true; }
  if (ball.y > 1.0) { ball.y = kBoundsHigh; placed = true; }
  if (ball.y < 0.0) { ball.y = kBoundsLow; placed = true; }
  if (placed) ball.xdot = ball.ydot = 0.0;

  return {action == kNone ? kRewardNone : kRewardThrust, false};
}

}  // namespace pinball
