// tests/physics/pinball/pinball_task_test.cpp: the pinball task (thesis
// 4.1): Eq. 4.1 on a hand-computed sequence of episodes of one host, the
// point routines (never an invalid point, the rules of 4.1.4), the fixed
// evaluation sets, the observation, and reading the [domain] options.
#include "physics/pinball/pinball_task.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "base/config.h"
#include "base/rng.h"
#include "worlds/maze.h"

namespace pinball {
namespace {

std::shared_ptr<const worlds::Maze> shipped(const std::string& name) {
  return worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/" + name + ".maze").maze;
}

// A box with the exit at (0.5, 0.5), radius 0.04; ball radius 0.02.
std::shared_ptr<const worlds::Maze> box() {
  return worlds::parse_maze("ball 0.02\ntarget 0.5 0.5 0.04\nstart 0.2 0.2\n"
                            "polygon 0.0 0.0 0.0 0.01 1.0 0.01 1.0 0.0\n"
                            "polygon 0.0 0.0 0.01 0.0 0.01 1.0 0.0 1.0\n"
                            "polygon 0.0 1.0 0.0 0.99 1.0 0.99 1.0 1.0\n"
                            "polygon 1.0 1.0 0.99 1.0 0.99 0.0 1.0 0.0\n",
                            "box.maze")
      .maze;
}

sbb::Point point(double x, double y, double ex = 0.5, double ey = 0.5) {
  sbb::Point p;
  p.v = {x, y, ex, ey};
  return p;
}

struct EpisodeRun {
  sbb::Outcome outcome;
  std::vector<sbb::Step> steps;
};

// Runs one episode with a scripted policy: `actions` in a loop.
EpisodeRun run(sbb::Episode& e, const sbb::Point& p, sbb::HostContext* ctx,
        const std::vector<int>& actions) {
  EpisodeRun r;
  e.reset(p, {kRoutineStart, kRewardBudget}, ctx);
  for (size_t t = 0;; ++t) {
    sbb::Step s = e.step(actions[t % actions.size()]);
    r.steps.push_back(s);
    if (s.terminated || s.truncated) break;
  }
  r.outcome = e.finish(ctx);
  return r;
}

TEST(PinballTask, Eq41OnAHandComputedSequenceOfEpisodes) {
  TaskOptions o;
  o.plant = PlantKind::reference;
  auto task = make_pinball_task(box(), o);
  auto ep = task->make_episode();
  sbb::HostContext ctx;

  // 1. First episode: budget 500. At rest, "none" costs 1 a step and never
  //    moves the ball: truncated when 500 + g <= 0, after 500 steps. G = 0.
  EpisodeRun a = run(*ep, point(0.2, 0.2), &ctx, {kNone});
  EXPECT_EQ(a.outcome.steps, 500);
  EXPECT_TRUE(a.steps.back().truncated);
  EXPECT_FALSE(a.outcome.solved);
  EXPECT_EQ(a.outcome.G, 0.0);
  EXPECT_EQ(a.outcome.reason, kEndBudget);
  EXPECT_EQ(a.outcome.raw_return, -500.0);
  EXPECT_EQ(ctx, (sbb::HostContext{1, -500.0}));

  // 2. Budget 10000 - 500 = 9500. Two "none", then -x from 0.0005 outside
  //    the exit: the centre is inside after 3 moves of 0.0002, in step 3.
  //    g = -2 (the goal step costs nothing), G = 1 - 2/10000.
  EpisodeRun b = run(*ep, point(0.5405, 0.5), &ctx, {kNone, kNone, kDecX});
  EXPECT_EQ(b.outcome.steps, 3);
  EXPECT_TRUE(b.steps.back().terminated);
  EXPECT_EQ(b.steps.back().reward, 10000.0);
  EXPECT_TRUE(b.outcome.solved);
  EXPECT_EQ(b.outcome.reason, kEndExit);
  EXPECT_DOUBLE_EQ(b.outcome.G, 0.9998);
  EXPECT_EQ(b.outcome.raw_return, 10000.0 - 2.0);
  EXPECT_EQ(ctx, (sbb::HostContext{2, -502.0}));

  // 3. Budget 10000 - 502/2 = 9749. Thrust +x, -x, ... (5 a step; the ball
  //    hovers near its start, far from the exit): truncated when
  //    9749 - 5n <= 0, n = 1950; g = -9750.
  EpisodeRun c = run(*ep, point(0.2, 0.2), &ctx, {kAccX, kDecX});
  EXPECT_EQ(c.outcome.steps, 1950);
  EXPECT_EQ(c.outcome.G, 0.0);
  EXPECT_EQ(ctx, (sbb::HostContext{3, -10252.0}));

  // 4. Budget 10000 - 10252/3 = 6582.67: "none" truncated after 6583 steps.
  EXPECT_NEAR(episode_budget(&ctx, 10000, 500, 10000), 10000 - 10252.0 / 3, 1e-9);
  EpisodeRun d = run(*ep, point(0.2, 0.2), &ctx, {kNone});
  EXPECT_EQ(d.outcome.steps, 6583);
  EXPECT_EQ(ctx, (sbb::HostContext{4, -16835.0}));

  // 5. A solved episode under that budget: immediately -x, g = 0, G = 1.
  EpisodeRun f = run(*ep, point(0.5405, 0.5), &ctx, {kDecX});
  EXPECT_EQ(f.outcome.steps, 1);
  EXPECT_EQ(f.outcome.G, 1.0);
  EXPECT_EQ(ctx, (sbb::HostContext{5, -16835.0}));

  // Validation and test episodes (no context): the fixed eval_budget
  // (default tau), whatever the host did; the context is not touched.
  EpisodeRun v = run(*ep, point(0.2, 0.2), nullptr, {kNone});
  EXPECT_EQ(v.outcome.steps, 10000);
  EXPECT_EQ(ctx, (sbb::HostContext{5, -16835.0}));
}

TEST(PinballTask, BudgetAndRewardFunctions) {
  sbb::HostContext none;
  EXPECT_EQ(episode_budget(&none, 10000, 500, 7000), 500.0);
  EXPECT_EQ(episode_budget(nullptr, 10000, 500, 7000), 7000.0);
  sbb::HostContext two{2, -3000.0};
  EXPECT_EQ(episode_budget(&two, 10000, 500, 7000), 8500.0);
  EXPECT_EQ(episodic_reward(true, -2500.0, 10000), 0.75);
  EXPECT_EQ(episodic_reward(false, -2500.0, 10000), 0.0);
  EXPECT_EQ(episodic_reward(true, 0.0, 10000), 1.0);
}

TEST(PinballTask, EvalBudgetIsConfigurable) {
  TaskOptions o;
  o.plant = PlantKind::reference;
  o.eval_budget = 300;
  o.first_budget = 100;
  auto task = make_pinball_task(box(), o);
  auto ep = task->make_episode();
  EXPECT_EQ(run(*ep, point(0.2, 0.2), nullptr, {kNone}).outcome.steps, 300);
  sbb::HostContext ctx;
  EXPECT_EQ(run(*ep, point(0.2, 0.2), &ctx, {kAccX, kDecX}).outcome.steps, 20);
}

// Independent checks of the rules of 4.1.4 (not the task's own helpers).
double min_distance_to_edges(const worlds::Maze& m, worlds::Vec2 p) {
  double best = 1e9;
  for (const auto& poly : m.polygons)
    for (size_t i = 0; i < poly.vertices.size(); ++i) {
      worlds::Vec2 a = poly.vertices[i], b = poly.vertices[(i + 1) % poly.vertices.size()];
      double ex = b.x - a.x, ey = b.y - a.y;
      double t = std::clamp(((p.x - a.x) * ex + (p.y - a.y) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
      best = std::min(best, std::hypot(p.x - a.x - t * ex, p.y - a.y - t * ey));
    }
  return best;
}

bool inside_any(const worlds::Maze& m, worlds::Vec2 p) {
  for (const auto& poly : m.polygons) {
    bool in = false;
    const auto& v = poly.vertices;
    for (size_t i = 0, j = v.size() - 1; i < v.size(); j = i++)
      if ((v[i].y > p.y) != (v[j].y > p.y) &&
          p.x < v[j].x + (p.y - v[j].y) * (v[i].x - v[j].x) / (v[i].y - v[j].y))
        in = !in;
    if (in) return true;
  }
  return false;
}

TEST(PinballTask, PointRoutinesNeverProduceAnInvalidPoint) {
  for (const char* name : {"pinball_hard", "pinball_simple", "pinball_pockets"}) {
    SCOPED_TRACE(name);
    auto m = shipped(name);
    TaskOptions o;
    o.plant = PlantKind::reference;
    auto task = make_pinball_task(m, o);
    ASSERT_EQ(task->point_routines(), (std::vector<std::string>{"start", "start_exit", "maze_start"}));
    const double r = m->ball_radius, R = m->target.radius;
    const worlds::Vec2 goal = m->target.centre;
    sbb::Rng rng(42, 9);
    double sum_x = 0;
    const int n = 3000;
    for (int i = 0; i < n; ++i) {
      for (int routine : {kRoutineStart, kRoutineStartExit, kRoutineMazeStart}) {
        sbb::Point p = task->sample_point(routine, rng);
        worlds::Vec2 s{p.v[0], p.v[1]}, e{p.v[2], p.v[3]};
        ASSERT_TRUE(s.x >= 0 && s.x <= 1 && s.y >= 0 && s.y <= 1);
        ASSERT_FALSE(inside_any(*m, s));
        ASSERT_GE(min_distance_to_edges(*m, s), r);  // the ball fits
        ASSERT_GE(std::hypot(s.x - goal.x, s.y - goal.y), R);  // not in the goal
        if (routine == kRoutineStartExit) {
          ASSERT_FALSE(inside_any(*m, e));
          ASSERT_GE(min_distance_to_edges(*m, e), r);
          ASSERT_GE(std::hypot(e.x - goal.x, e.y - goal.y), 2 * R);  // not the goal
          ASSERT_GT(std::hypot(e.x - s.x, e.y - s.y), R + r);        // not touching the ball
        } else {
          ASSERT_EQ(e, goal);
        }
        if (routine == kRoutineMazeStart) {
          ASSERT_NE(std::find(m->starts.begin(), m->starts.end(), s), m->starts.end());
        }
        if (routine == kRoutineStart) sum_x += s.x;
      }
    }
    // Uniform: the mean start is well inside the square, not stuck at a corner.
    EXPECT_GT(sum_x / n, 0.3);
    EXPECT_LT(sum_x / n, 0.7);
  }
}

TEST(PinballTask, ExitsSpreadOverTheMaze) {
  auto task = make_pinball_task(shipped("pinball_hard"));
  sbb::Rng rng(1, 2);
  int quadrant[4] = {};
  for (int i = 0; i < 2000; ++i) {
    sbb::Point p = task->sample_point(kRoutineStartExit, rng);
    ++quadrant[(p.v[2] > 0.5 ? 1 : 0) + (p.v[3] > 0.5 ? 2 : 0)];
  }
  for (int q : quadrant) EXPECT_GT(q, 300);
}

TEST(PinballTask, EvaluationSetsAreFixedBySeedAndSet) {
  auto task = make_pinball_task(shipped("pinball_hard"));
  auto v1 = task->evaluation_set(sbb::PointSet::validation, 500, 20130901);
  auto v2 = task->evaluation_set(sbb::PointSet::validation, 500, 20130901);
  auto t1 = task->evaluation_set(sbb::PointSet::test, 500, 20130901);
  auto v3 = task->evaluation_set(sbb::PointSet::validation, 500, 7);
  ASSERT_EQ(v1.size(), 500u);
  ASSERT_EQ(t1.size(), 500u);
  for (int i = 0; i < 500; ++i) {
    EXPECT_EQ(v1[static_cast<size_t>(i)].id, i);
    EXPECT_EQ(v1[static_cast<size_t>(i)].v, v2[static_cast<size_t>(i)].v);
    // The global exit.
    EXPECT_EQ(t1[static_cast<size_t>(i)].v[2], 0.5);
    EXPECT_EQ(t1[static_cast<size_t>(i)].v[3], 0.06);
  }
  EXPECT_NE(v1[0].v, t1[0].v);
  EXPECT_NE(v1[0].v, v3[0].v);
  EXPECT_EQ(task->evaluation_mode().points, kRoutineStart);
  EXPECT_EQ(task->champion_rule(), sbb::ChampionRule::most_solved);
}

TEST(PinballTask, AlternateExit) {
  TaskOptions o;
  o.exit = worlds::Vec2{0.9, 0.9};
  auto task = make_pinball_task(box(), o);
  sbb::Rng rng(5, 5);
  sbb::Point p = task->sample_point(kRoutineStart, rng);
  EXPECT_EQ(p.v[2], 0.9);
  EXPECT_EQ(p.v[3], 0.9);
  auto set = task->evaluation_set(sbb::PointSet::test, 10, 1);
  EXPECT_EQ(set[3].v[2], 0.9);
  // The exit's radius is the maze's (0.04): from 0.0405 beside it, one
  // step of -x enters it.
  auto ep = task->make_episode();
  ep->reset(point(0.9405, 0.9, 0.9, 0.9), {}, nullptr);
  EXPECT_TRUE(ep->step(kDecX).terminated);

  TaskOptions bad;
  bad.exit = worlds::Vec2{0.005, 0.5};  // inside the left wall
  EXPECT_THROW(make_pinball_task(box(), bad), std::invalid_argument);
  bad.exit = worlds::Vec2{1.5, 0.5};
  EXPECT_THROW(make_pinball_task(box(), bad), std::invalid_argument);
}

TEST(PinballTask, ObservationAndNames) {
  TaskOptions o;
  o.plant = PlantKind::reference;
  auto raw = make_pinball_task(box(), o);
  o.observation = Observation::original;
  auto orig = make_pinball_task(box(), o);
  EXPECT_EQ(raw->domain(), "pinball");
  EXPECT_EQ(raw->state_dim(), 4);
  EXPECT_EQ(raw->num_actions(), 5);
  EXPECT_EQ(raw->action_names(), (std::vector<std::string>{"+x", "+y", "-x", "-y", "none"}));
  EXPECT_EQ(raw->state_names(), (std::vector<std::string>{"x", "y", "xdot", "ydot"}));
  EXPECT_EQ(orig->state_names()[2], "(xdot+1)/2");
  EXPECT_EQ(raw->point_names(), (std::vector<std::string>{"x", "y", "exit_x", "exit_y"}));
  EXPECT_EQ(raw->end_reasons(), (std::vector<std::string>{"exit", "budget"}));
  EXPECT_EQ(raw->reward_modes(), (std::vector<std::string>{"budget"}));
  EXPECT_EQ(raw->world_name(), "box.maze");
  EXPECT_NE(raw->world_text().find("ball 0.02"), std::string::npos);

  auto a = raw->make_episode();
  auto b = orig->make_episode();
  for (auto* e : {a.get(), b.get()}) {
    e->reset(point(0.2, 0.3), {}, nullptr);
    e->step(kAccX);
  }
  // After +x: xdot = 0.199, x = 0.2 + 0.2 * 0.02.
  EXPECT_NEAR(a->observation()[0], 0.204, 1e-12);
  EXPECT_EQ(a->observation()[1], 0.3);
  EXPECT_NEAR(a->observation()[2], 0.199, 1e-12);
  EXPECT_EQ(a->observation()[3], 0.0);
  EXPECT_NEAR(b->observation()[2], (0.199 + 1) / 2, 1e-12);
  EXPECT_EQ(b->observation()[3], 0.5);
  EXPECT_NEAR(b->raw_state()[2], 0.199, 1e-12);  // raw stays raw
}

TEST(PinballTask, BothPlantsBehindTheAdaptor) {
  for (PlantKind k : {PlantKind::reference, PlantKind::box2d}) {
    TaskOptions o;
    o.plant = k;
    auto task = make_pinball_task(box(), o);
    auto ep = task->make_episode();
    // Reached in one step from 0.0005 outside the exit (free flight).
    EpisodeRun r = run(*ep, point(0.5405, 0.5), nullptr, {kDecX});
    EXPECT_TRUE(r.outcome.solved) << plant_name(k);
    EXPECT_EQ(r.outcome.steps, 1);
    // The same point and actions give the same outcome twice.
    EpisodeRun a = run(*ep, point(0.2, 0.7), nullptr, {kAccX, kAccX, kDecY, kNone});
    EpisodeRun b = run(*ep, point(0.2, 0.7), nullptr, {kAccX, kAccX, kDecY, kNone});
    EXPECT_EQ(a.outcome, b.outcome);
  }
}

TEST(PinballTask, OutcomesDoNotDependOnEpisodeHistory) {
  // As evaluation threads use them: each episode object runs its own share
  // of the points in its own order. A fixed policy of the observation must
  // give every point the same outcome, bit for bit, whichever object ran
  // it and whatever it ran before.
  TaskOptions o;
  o.eval_budget = 1500;
  auto task = make_pinball_task(shipped("pinball_hard"), o);
  auto points = task->evaluation_set(sbb::PointSet::validation, 24, 3);
  auto policy = [](std::span<const double> s) {
    return static_cast<int>(std::abs(s[0] * 17.0 + s[1] * 31.0 + s[2] * 3.0)) % 5;
  };
  auto play = [&](sbb::Episode& e, const sbb::Point& p) {
    e.reset(p, task->evaluation_mode(), nullptr);
    for (;;) {
      sbb::Step s = e.step(policy(e.observation()));
      if (s.terminated || s.truncated) break;
    }
    return e.finish(nullptr);
  };
  auto first = task->make_episode();
  std::vector<sbb::Outcome> forward;
  for (const auto& p : points) forward.push_back(play(*first, p));
  auto second = task->make_episode();
  for (size_t i = points.size(); i-- > 0;)
    EXPECT_EQ(play(*second, points[i]), forward[i]) << "point " << i;
  int solved = 0;
  for (const auto& out : forward) solved += out.solved;
  RecordProperty("solved", solved);
}

TEST(PinballTask, ReadsDomainOptionsWithRanges) {
  auto cfg = sbb::Config::from_string(
      "[domain]\nplant = \"reference\"\nobservation = \"original\"\nexit = [0.5, 0.9]\n"
      "eval_budget = 2000\nbox2d_world_steps = 2\n",
      "t.toml");
  sbb::ConfigTable d = cfg.root().table("domain");
  TaskOptions o = read_task_options(d);
  EXPECT_EQ(o.plant, PlantKind::reference);
  EXPECT_EQ(o.observation, Observation::original);
  ASSERT_TRUE(o.exit.has_value());
  EXPECT_EQ(o.exit->y, 0.9);
  EXPECT_EQ(o.eval_budget, 2000.0);
  EXPECT_EQ(o.box2d.world_steps, 2);
  EXPECT_EQ(o.tau, 10000.0);
  EXPECT_EQ(o.first_budget, 500.0);
  d.finish();  // every key was read

  auto expect_error = [](const std::string& text, const std::string& what) {
    auto c = sbb::Config::from_string("[domain]\n" + text + "\n", "t.toml");
    sbb::ConfigTable t = c.root().table("domain");
    try {
      read_task_options(t);
      ADD_FAILURE() << "no error for " << text;
    } catch (const sbb::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  expect_error("plant = \"bullet\"", "t.toml:2:9: domain.plant: expected one of \"reference\", \"box2d\"");
  expect_error("observation = \"scaled\"", "domain.observation");
  expect_error("exit = [0.5]", "domain.exit: expected 2 numbers");
  expect_error("exit = [0.5, 1.5]", "domain.exit: expected [x, y] in the unit square");
  expect_error("eval_budget = 20000", "domain.eval_budget: expected a number in [1, 10000]");
  expect_error("box2d_world_steps = 3", "domain.box2d_world_steps: expected a divisor of 20");
  expect_error("first_budget = 0", "domain.first_budget");
}

TEST(PinballTask, RefusesAMazeWithoutRoom) {
  // The ball is wider than any gap.
  auto m = worlds::parse_maze("ball 0.45\ntarget 0.5 0.5 0.04\n"
                              "polygon 0.0 0.0 0.0 0.01 1.0 0.01 1.0 0.0\n"
                              "polygon 0.0 0.0 0.01 0.0 0.01 1.0 0.0 1.0\n"
                              "polygon 0.0 1.0 0.0 0.99 1.0 0.99 1.0 1.0\n"
                              "polygon 1.0 1.0 0.99 1.0 0.99 0.0 1.0 0.0\n"
                              "polygon 0.3 0.3 0.7 0.3 0.7 0.7 0.3 0.7\n",
                              "full.maze")
               .maze;
  EXPECT_THROW(make_pinball_task(m), std::runtime_error);
}

// Transfer to another maze (sbb evaluate --world): the thesis maze's test
// set carried onto the simple maze keeps exactly the starts where the ball
// fits there (checked here with the test's own geometry), with the simple
// maze's exit.
TEST(PinballTask, EvaluationPointsCarryOntoAnotherMaze) {
  auto hard = make_pinball_task(shipped("pinball_hard"));
  auto simple_maze = shipped("pinball_simple");
  auto simple = make_pinball_task(simple_maze);
  const auto drawn = hard->evaluation_set(sbb::PointSet::test, 300, 20130901);
  const worlds::Vec2 goal = simple_maze->target.centre;
  int kept = 0, skipped = 0;
  for (const sbb::Point& p : drawn) {
    const worlds::Vec2 s{p.v[0], p.v[1]};
    const bool fits = !inside_any(*simple_maze, s) &&
                      min_distance_to_edges(*simple_maze, s) >= simple_maze->ball_radius &&
                      std::hypot(s.x - goal.x, s.y - goal.y) >= simple_maze->target.radius;
    std::string why;
    std::optional<sbb::Point> q = simple->carry_evaluation_point(p, &why);
    ASSERT_EQ(q.has_value(), fits) << "point " << p.id << " (" << s.x << ", " << s.y << ")";
    if (q) {
      ++kept;
      EXPECT_EQ(q->id, p.id);
      EXPECT_EQ(q->v[0], p.v[0]);
      EXPECT_EQ(q->v[1], p.v[1]);
      EXPECT_EQ(q->v[2], goal.x);
      EXPECT_EQ(q->v[3], goal.y);
    } else {
      ++skipped;
      EXPECT_NE(why.find("not a valid start on"), std::string::npos) << why;
    }
  }
  // The two mazes' obstacles differ: some starts fit, some do not.
  EXPECT_GT(kept, 0);
  EXPECT_GT(skipped, 0);
  // On its own maze every point of its set is kept unchanged.
  for (const sbb::Point& p : drawn) {
    std::optional<sbb::Point> q = hard->carry_evaluation_point(p, nullptr);
    ASSERT_TRUE(q.has_value());
    EXPECT_EQ(q->v, p.v);
  }
}

}  // namespace
}  // namespace pinball
