// tests/physics/pinball/box2d_plant_test.cpp: the Box2D plant against the
// reference plant (reference_plant.h), and the physical properties it must
// keep on every shipped maze: no escape from the square, no penetration,
// speed kept through elastic bounces, and results that do not depend on
// what the plant ran before a reset.
//
// Tolerances (docs/pinball.md, "The two plants"):
//  - free flight: Box2D works in single precision, so rows agree with the
//    reference to 2e-6 (maze units, velocity units) until the first bounce;
//  - a bounce off a wall: the position within 0.05 r (the reference decides
//    bounces at sub-step granularity, r/20 of travel at speed 1; Box2D at
//    the time of impact, within its slop), the velocity within 1e-6;
//  - speed through a bounce: 1e-5 relative;
//  - penetration: at most 2% of r (Box2D stops the ball 3 linear slops,
//    1.5% of r, inside the contact skin before pushing it out).
#include "physics/pinball/box2d_plant.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "physics/pinball/pinball_constants.h"
#include "physics/pinball/reference_plant.h"
#include "base/rng.h"
#include "worlds/maze.h"

namespace pinball {
namespace {

const char* kShipped[] = {"pinball_hard", "pinball_simple", "pinball_pockets"};

std::shared_ptr<const worlds::Maze> shipped(const std::string& name) {
  return worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/" + name + ".maze").maze;
}

std::shared_ptr<const worlds::Maze> walls_only(double r) {
  return worlds::parse_maze("ball " + std::to_string(r) +
                                "\ntarget 0.5 0.5 0.04\n"
                                "polygon 0.0 0.0 0.0 0.01 1.0 0.01 1.0 0.0\n"
                                "polygon 0.0 0.0 0.01 0.0 0.01 1.0 0.0 1.0\n"
                                "polygon 0.0 1.0 0.0 0.99 1.0 0.99 1.0 1.0\n"
                                "polygon 1.0 1.0 0.99 1.0 0.99 0.0 1.0 0.0\n",
                            "walls.maze")
      .maze;
}

worlds::Vec2 random_start(const worlds::Maze& m, sbb::Rng& rng) {
  for (;;) {
    worlds::Vec2 p{rng.uniform(), rng.uniform()};
    double d = std::hypot(p.x - m.target.centre.x, p.y - m.target.centre.y);
    if (d >= m.target.radius && worlds::ball_clear_of_obstacles(m, p, m.ball_radius)) return p;
  }
}

double clip1(double v) { return std::max(-1.0, std::min(1.0, v)); }

TEST(Box2dPlant, SameRowsAsReferenceUntilTheFirstCollision) {
  for (const char* name : kShipped) {
    SCOPED_TRACE(name);
    auto m = shipped(name);
    Box2dPlant box(*m);
    ReferencePlant ref(*m);
    sbb::Rng rng(7, 1);
    int compared = 0;
    for (int e = 0; e < 40; ++e) {
      worlds::Vec2 p = random_start(*m, rng);
      box.reset({p.x, p.y, 0, 0});
      ref.reset({p.x, p.y, 0, 0});
      for (int t = 0; t < 300; ++t) {
        int a = static_cast<int>(rng.below(kNumActions));
        BallState before = ref.state();
        StepResult rr = ref.step(a, m->target);
        StepResult rb = box.step(a, m->target);
        // Free flight: the reference's velocity is the impulse, clip and
        // drag of the previous one; anything else was a collision.
        double ix = a == kAccX ? kImpulse : a == kDecX ? -kImpulse : 0.0;
        double iy = a == kAccY ? kImpulse : a == kDecY ? -kImpulse : 0.0;
        double fx = clip1(before.xdot + ix), fy = clip1(before.ydot + iy);
        if (!rr.terminal) fx *= kDrag, fy *= kDrag;
        if (std::abs(ref.state().xdot - fx) > 1e-12 || std::abs(ref.state().ydot - fy) > 1e-12)
          break;
        const BallState& a1 = box.state();
        const BallState& b1 = ref.state();
        ASSERT_NEAR(a1.x, b1.x, 2e-6) << "episode " << e << " step " << t;
        ASSERT_NEAR(a1.y, b1.y, 2e-6);
        ASSERT_NEAR(a1.xdot, b1.xdot, 2e-6);
        ASSERT_NEAR(a1.ydot, b1.ydot, 2e-6);
        ASSERT_EQ(rb.reward, rr.reward);
        ASSERT_EQ(rb.terminal, rr.terminal);
        ++compared;
        if (rr.terminal) break;
      }
    }
    EXPECT_GT(compared, 500);
  }
}

TEST(Box2dPlant, SingleBounceOffEachOuterWallMatchesReference) {
  for (double r : {0.015, 0.02}) {
    auto m = walls_only(r);
    const double gap = 0.03;  // from the wall's inner face to the ball
    struct Case {
      const char* name;
      BallState s;
    } cases[] = {
        {"left", {0.01 + r + gap, 0.3, -0.8, 0.0}},
        {"right", {0.99 - r - gap, 0.3, 0.8, 0.0}},
        {"bottom", {0.3, 0.01 + r + gap, 0.0, -0.8}},
        {"top", {0.3, 0.99 - r - gap, 0.0, 0.8}},
        {"left, slanted", {0.01 + r + gap, 0.3, -0.8, 0.3}},
    };
    for (const Case& c : cases) {
      SCOPED_TRACE(std::string(c.name) + " r=" + std::to_string(r));
      for (int world_steps : {1, 2}) {
        Box2dPlant box(*m, Box2dOptions{world_steps});
        ReferencePlant ref(*m);
        box.reset(c.s);
        ref.reset(c.s);
        const double speed0 = std::hypot(c.s.xdot, c.s.ydot);
        // 0.03 at 0.8 r per step: the bounce is in step 3; stop at 6.
        for (int t = 1; t <= 6; ++t) {
          box.step(kNone, m->target);
          ref.step(kNone, m->target);
        }
        const BallState& a = box.state();
        const BallState& b = ref.state();
        EXPECT_NEAR(a.x, b.x, 0.05 * r);
        EXPECT_NEAR(a.y, b.y, 0.05 * r);
        EXPECT_NEAR(a.xdot, b.xdot, 1e-6);
        EXPECT_NEAR(a.ydot, b.ydot, 1e-6);
        // The bounce happened (the normal component changed sign) and kept
        // the speed: 6 drags of 0.995, nothing else.
        EXPECT_LT(a.xdot * c.s.xdot + a.ydot * c.s.ydot, speed0 * speed0);
        EXPECT_NEAR(std::hypot(a.xdot, a.ydot) / (speed0 * std::pow(kDrag, 6)), 1.0, 1e-5);
      }
    }
  }
}

TEST(Box2dPlant, SpeedKeptThroughSlantedAndVertexBounces) {
  // A slanted edge (x + y = 1) and a sharp vertex, hit with "none" only.
  auto m = worlds::parse_maze("ball 0.02\ntarget 0.9 0.9 0.01\n"
                              "polygon 0.3 0.3 0.7 0.3 0.3 0.7\n"
                              "polygon 0.9 0.5 0.75 0.45 0.75 0.55\n",
                              "slant.maze")
               .maze;
  struct Case {
    const char* name;
    BallState s;
  } cases[] = {{"slanted edge", {0.66, 0.42, -1.0, 0.0}}, {"vertex", {0.95, 0.5, -1.0, 0.0}}};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Box2dPlant box(*m);
    box.reset(c.s);
    double speed = std::hypot(c.s.xdot, c.s.ydot);
    bool turned = false;
    for (int t = 1; t <= 5; ++t) {
      box.step(kNone, m->target);
      speed *= kDrag;
      const BallState& a = box.state();
      EXPECT_NEAR(std::hypot(a.xdot, a.ydot) / speed, 1.0, 1e-5) << "step " << t;
      turned = turned || a.xdot > -0.5;
    }
    EXPECT_TRUE(turned);
  }
}

TEST(Box2dPlant, RandomEpisodesNeverEscapeNorPenetrate) {
  for (const char* name : kShipped) {
    SCOPED_TRACE(name);
    auto m = shipped(name);
    const double r = m->ball_radius;
    Box2dPlant box(*m);
    sbb::Rng rng(11, 2);
    double worst = 0.0;  // deepest penetration, maze units
    int bounces = 0;
    for (int e = 0; e < 60; ++e) {
      worlds::Vec2 p = random_start(*m, rng);
      box.reset({p.x, p.y, 0, 0});
      for (int t = 0; t < 600; ++t) {
        // Mostly thrust, so that speeds reach the clip.
        int a = rng.chance(0.8) ? static_cast<int>(rng.below(4)) : kNone;
        double vx = box.state().xdot, vy = box.state().ydot;
        StepResult res = box.step(a, m->target);
        const BallState& s = box.state();
        ASSERT_TRUE(s.x >= 0.0 && s.x <= 1.0 && s.y >= 0.0 && s.y <= 1.0)
            << "escaped at episode " << e << " step " << t;
        for (const worlds::Polygon& poly : m->polygons) {
          ASSERT_FALSE(worlds::inside_polygon(poly, {s.x, s.y}))
              << "centre inside the polygon of line " << poly.line;
          worst = std::max(worst, r - worlds::distance_to_boundary(poly, {s.x, s.y}));
        }
        bounces += (vx * s.xdot + vy * s.ydot) < 0.0;
        if (res.terminal) break;
      }
    }
    EXPECT_LE(worst, 0.02 * r);
    EXPECT_GT(bounces, 50);
    RecordProperty(std::string(name) + "_worst_penetration_of_r", std::to_string(worst / r));
  }
}

TEST(Box2dPlant, NoTunnellingThroughAThinWallAtFullSpeed) {
  // Full thrust along +x into the right wall (0.01 thick, 2/3 of the thesis
  // ball's radius) and diagonally into a corner, for 300 steps each.
  auto m = walls_only(0.015);
  Box2dPlant box(*m);
  for (int diagonal = 0; diagonal < 2; ++diagonal) {
    box.reset({0.5, 0.5, 0.0, 0.0});
    for (int t = 0; t < 300; ++t) {
      box.step(diagonal && t % 2 ? kAccY : kAccX, m->target);
      const BallState& s = box.state();
      ASSERT_LE(s.x, 0.99 - 0.98 * 0.015) << "step " << t;
      ASSERT_LE(s.y, 0.99 - 0.98 * 0.015) << "step " << t;
      ASSERT_GE(s.x, 0.01 + 0.98 * 0.015) << "step " << t;
    }
  }
}

TEST(Box2dPlant, ResetThenRunEqualsAFreshWorld) {
  auto m = shipped("pinball_hard");
  sbb::Rng rng(3, 3);
  struct Episode {
    BallState start;
    std::vector<int> actions;
    std::vector<BallState> states;
  };
  std::vector<Episode> episodes(24);
  for (Episode& e : episodes) {
    worlds::Vec2 p = random_start(*m, rng);
    e.start = {p.x, p.y, 0, 0};
    for (int t = 0; t < 400; ++t) e.actions.push_back(static_cast<int>(rng.below(kNumActions)));
    Box2dPlant fresh(*m);  // a new world for every episode
    fresh.reset(e.start);
    for (int a : e.actions) {
      StepResult r = fresh.step(a, m->target);
      e.states.push_back(fresh.state());
      if (r.terminal) break;
    }
  }
  // One plant, reused in a shuffled order, twice through: every state is
  // the fresh world's, bit for bit.
  Box2dPlant reused(*m);
  for (int pass = 0; pass < 2; ++pass)
    for (size_t i = 0; i < episodes.size(); ++i) {
      const Episode& e = episodes[(i * 7 + static_cast<size_t>(pass) * 5) % episodes.size()];
      reused.reset(e.start);
      for (size_t t = 0; t < e.states.size(); ++t) {
        reused.step(e.actions[t], m->target);
        ASSERT_EQ(reused.state(), e.states[t]) << "pass " << pass << " step " << t;
      }
    }
}

// History independence on every shipped maze and world-step count: a probe
// episode gives the same states bit for bit on a fresh plant and after any
// history of other episodes on the same plant (long random walks that move
// the ball's proxy through the whole tree, fast starts, exits, very short
// episodes), and reset() leaves the broad-phase tree exactly as a fresh
// world has it. (The states alone did not catch a reset that skips the tree:
// 1,200 random probes of 2,000 steps after other episodes came out equal
// anyway, since the tree's order matters only for simultaneous contacts.
// The tree's query order does catch it: every ball move rebalances it.)
TEST(Box2dPlant, ProbeEpisodeIndependentOfEarlierEpisodes) {
  for (const char* name : kShipped) {
    auto m = shipped(name);
    for (int world_steps : {1, 2}) {
      SCOPED_TRACE(std::string(name) + " world_steps " + std::to_string(world_steps));
      Box2dOptions o;
      o.world_steps = world_steps;
      // The probe: thrust into the square's bottom-left corner, where the
      // ball touches two walls at once (the order of its two contacts, which
      // the tree decides, then matters), then random actions.
      sbb::Rng rng(21, 4);
      const BallState probe_start{0.06, 0.05, -0.8, -0.9};
      std::vector<int> probe_actions;
      for (int t = 0; t < 300; ++t) probe_actions.push_back(t % 2 ? kDecX : kDecY);
      for (int t = 0; t < 1200; ++t) probe_actions.push_back(static_cast<int>(rng.below(kNumActions)));
      auto play = [&](Box2dPlant& plant) {
        std::vector<BallState> out;
        plant.reset(probe_start);
        for (int a : probe_actions) {
          StepResult r = plant.step(a, m->target);
          out.push_back(plant.state());
          if (r.terminal) break;
        }
        return out;
      };
      Box2dPlant fresh(*m, o);
      fresh.reset(probe_start);
      const std::vector<int> fresh_tree = fresh.broad_phase_order();
      const std::vector<BallState> expected = play(fresh);
      ASSERT_GT(expected.size(), 100u);

      Box2dPlant reused(*m, o);
      for (int history = 0; history < 6; ++history) {
        for (int e = 0; e <= history; ++e) {
          worlds::Vec2 q = random_start(*m, rng);
          reused.reset({q.x, q.y, rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)});
          const int length = 1 + static_cast<int>(rng.below(3000));
          for (int t = 0; t < length; ++t)
            if (reused.step(static_cast<int>(rng.below(kNumActions)), m->target).terminal) break;
        }
        reused.reset(probe_start);
        ASSERT_EQ(reused.broad_phase_order(), fresh_tree) << "history " << history;
        const std::vector<BallState> got = play(reused);
        ASSERT_EQ(got.size(), expected.size()) << "history " << history;
        for (size_t t = 0; t < got.size(); ++t)
          ASSERT_EQ(got[t], expected[t]) << "history " << history << " step " << t;
      }
    }
  }
}

TEST(Box2dPlant, TargetEntryMidStepAsTheReference) {
  auto m = worlds::parse_maze("ball 0.02\ntarget 0.5 0.5 0.04\n", "t.maze").maze;
  for (int world_steps : {1, 2, 5}) {
    Box2dPlant box(*m, Box2dOptions{world_steps});
    box.reset({0.5505, 0.5, -1.0, 0.0});
    StepResult r = box.step(kNone, m->target);
    EXPECT_TRUE(r.terminal);
    EXPECT_EQ(r.reward, kRewardGoal);
    // Inside after 11 of the 20 sub-step moves, as in the reference; the
    // velocity without drag.
    EXPECT_NEAR(box.state().x, 0.5395, 1e-6);
    EXPECT_NEAR(box.state().xdot, -1.0, 1e-6);
  }
}

TEST(Box2dPlant, BoundsNetAsTheReference) {
  auto m = worlds::parse_maze("ball 0.015\ntarget 0.5 0.06 0.04\n", "b.maze").maze;
  Box2dPlant box(*m);
  box.reset({-0.02, 0.5, 0.0, 0.0});
  box.step(kAccY, m->target);
  EXPECT_NEAR(box.state().x, 0.05, 1e-7);
  EXPECT_NEAR(box.state().y, 0.5 + 0.2 * 0.015, 1e-6);
  EXPECT_EQ(box.state().xdot, 0.0);
  EXPECT_EQ(box.state().ydot, 0.0);
  box.reset({1.03, 1.04, 0.0, 0.0});
  box.step(kNone, m->target);
  EXPECT_NEAR(box.state().x, 0.95, 1e-7);
  EXPECT_NEAR(box.state().y, 0.95, 1e-7);
}

TEST(Box2dPlant, RejectsBadOptions) {
  auto m = walls_only(0.02);
  EXPECT_THROW(Box2dPlant(*m, Box2dOptions{3}), std::invalid_argument);
  EXPECT_THROW(Box2dPlant(*m, Box2dOptions{0}), std::invalid_argument);
  Box2dPlant ok(*m, Box2dOptions{4});
  EXPECT_NEAR(ok.scale(), 1.0 / 0.02, 1e-9);
}

}  // namespace
}  // namespace pinball
