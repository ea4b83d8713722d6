// tests/physics/truck/truck_task_test.cpp: the truck task behind the
// adaptor (physics/truck/truck_task.h): each of the four ends reached
// through Episode::step with hand-computed step counts and rewards, the
// observation, the start routine, the straight-line rule and the fixed
// evaluation sets, and wall contact by both plants for the same scripted
// collision.
#include "physics/truck/truck_task.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>
#include <new>
#include <optional>
#include <set>
#include <string>

#include "physics/truck/kinematic_plant.h"
#include "worlds/truck_world.h"

// Counts C++ heap allocations (this test binary only) to check that
// Episode::step and reset allocate nothing.
namespace {
long g_allocations = 0;
}  // namespace
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#pragma GCC diagnostic pop

namespace truck {
namespace {

std::shared_ptr<const worlds::TruckWorld> thesis() {
  static auto w =
      worlds::load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/thesis.truck").world;
  return w;
}

// Plays `action` until the episode ends (at most `limit` steps); returns the
// steps and the last Step.
struct Played {
  int steps = 0;
  sbb::Step last;
  double reward_before_end = 0.0;  // sum of the rewards before the last step
};
Played play_sequence(sbb::Episode& ep, const std::vector<int>& actions) {
  Played p;
  for (int a : actions) {
    sbb::Step s = ep.step(a);
    ++p.steps;
    if (s.terminated || s.truncated) {
      p.last = s;
      return p;
    }
    p.reward_before_end += s.reward;
  }
  return p;
}
Played play(sbb::Episode& ep, int action, int limit = 1000) {
  return play_sequence(ep, std::vector<int>(static_cast<size_t>(limit), action));
}

sbb::Mode standard() { return {kStartRoutine, kStandardReward}; }
sbb::Mode spatiotemporal() { return {kStartRoutine, kSpatiotemporalReward}; }

TEST(TruckTask, DescribesItself) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  EXPECT_EQ(task->domain(), "truck");
  EXPECT_EQ(task->state_dim(), 4);
  EXPECT_EQ(task->num_actions(), 3);
  EXPECT_EQ(task->action_names(),
            (std::vector<std::string>{"straight", "steer +30 deg", "steer -30 deg"}));
  EXPECT_EQ(task->state_names(), (std::vector<std::string>{"x", "y", "theta_c", "theta_s"}));
  EXPECT_EQ(task->point_routines(), std::vector<std::string>{"start"});
  EXPECT_EQ(task->reward_modes(), (std::vector<std::string>{"standard", "spatiotemporal"}));
  EXPECT_EQ(task->end_reasons(),
            (std::vector<std::string>{"jackknife", "wall", "y_axis", "time", "unfinished"}));
  EXPECT_EQ(task->evaluation_mode().reward, kStandardReward);
  EXPECT_EQ(task->champion_rule(), sbb::ChampionRule::highest_mean_G);
  EXPECT_EQ(task->world_text(), thesis()->source_text);
}

TEST(TruckTask, YAxisEndsASolvedEpisode) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  auto ep = task->make_episode();
  // From x = 3.5 on the axis, heading +x: x = 2.5, 1.5, 0.5, -0.5.
  ep->reset(make_point({3.5, 0.0, 0.0, 0.0}), standard(), nullptr);
  Played p = play(*ep, 0);
  EXPECT_EQ(p.steps, 4);
  EXPECT_TRUE(p.last.terminated);
  EXPECT_FALSE(p.last.truncated);
  EXPECT_EQ(p.reward_before_end, 0.0);  // 0 on every step but the last
  sbb::Outcome o = ep->finish(nullptr);
  EXPECT_EQ(o.reason, kYAxis);
  EXPECT_TRUE(o.solved);
  EXPECT_EQ(o.steps, 4);
  EXPECT_DOUBLE_EQ(o.G, 1.0 / std::sqrt(0.25 + 1.0));  // Eq. 4.2 at (-0.5, 0, 0)
  EXPECT_EQ(p.last.reward, o.G);
  EXPECT_EQ(o.raw_return, o.G);
  // The same under the spatiotemporal reward: + Dmax / t = 600 / 4.
  ep->reset(make_point({3.5, 0.0, 0.0, 0.0}), spatiotemporal(), nullptr);
  play(*ep, 0);
  EXPECT_DOUBLE_EQ(ep->finish(nullptr).G, 1.0 / std::sqrt(1.25) + 150.0);
}

TEST(TruckTask, JackknifeEndsWithNothing) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  auto ep = task->make_episode();
  // Straight wheels and phi = 80 deg: phi' = phi + atan(sin phi / 14), so
  // 80 -> 84.02 -> 88.07 -> 92.1 degrees: a jackknife on step 3.
  double phi = 80 * kDegree;
  int expected = 0;
  while (std::abs(phi) <= 90 * kDegree) {
    phi += std::atan(std::sin(phi) / 14.0);
    ++expected;
  }
  EXPECT_EQ(expected, 3);
  ep->reset(make_point({30.0, 0.0, 80 * kDegree, 0.0}), spatiotemporal(), nullptr);
  Played p = play(*ep, 0);
  EXPECT_EQ(p.steps, expected);
  EXPECT_TRUE(p.last.terminated);
  sbb::Outcome o = ep->finish(nullptr);
  EXPECT_EQ(o.reason, kJackknife);
  EXPECT_EQ(o.G, 0.0);
  EXPECT_FALSE(o.solved);
}

TEST(TruckTask, TheRearTouchingTheWallEndsTheEpisode) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  auto ep = task->make_episode();
  // From x = 60, heading +x: x = 59, ..., 55 on step 5, the wall's edge.
  ep->reset(make_point({60.0, 10.0, 0.0, 0.0}), standard(), nullptr);
  Played p = play(*ep, 0);
  EXPECT_EQ(p.steps, 5);
  EXPECT_TRUE(p.last.terminated);
  sbb::Outcome o = ep->finish(nullptr);
  EXPECT_EQ(o.reason, kWall);
  EXPECT_DOUBLE_EQ(o.G, 1.0 / std::sqrt(55.0 * 55.0 + 100.0 + 1.0));
  EXPECT_FALSE(o.solved);
}

TEST(TruckTask, TheTimeRuleTruncates) {
  // Dmax = 20; from (10, 0) heading +y the truck reverses along -y: after t
  // steps t + sqrt(100 + t^2) first exceeds 20 at t = 8 (7 + 12.2 < 20 <
  // 8 + 12.8).
  auto world = worlds::parse_truck_world(
                   "[truck]\ncab_length = 6.0\nsemi_length = 14.0\nstep_distance = 1.0\n"
                   "steering_deg = [0.0, 30.0, -30.0]\nmax_steps = 20\n"
                   "[field]\nx = [0.0, 100.0]\ny = [-100.0, 100.0]\n",
                   "short")
                   .world;
  auto task = make_truck_task(world, TaskOptions{});
  auto ep = task->make_episode();
  ep->reset(make_point({10.0, 0.0, kPi / 2, kPi / 2}), standard(), nullptr);
  Played p = play(*ep, 0);
  EXPECT_EQ(p.steps, 8);
  EXPECT_FALSE(p.last.terminated);
  EXPECT_TRUE(p.last.truncated);
  sbb::Outcome o = ep->finish(nullptr);
  EXPECT_EQ(o.reason, kTime);
  EXPECT_NEAR(o.G, 1.0 / std::sqrt(100.0 + 64.0 + kPi * kPi / 4 + 1.0), 1e-12);
}

TEST(TruckTask, FullOutlineCatchesASideSwipe) {
  // Alongside the wall's right edge: the rear at x = 56 never enters the wall
  // but the 2.5 m wide semi overlaps it once the rear is below y = 50.
  TaskOptions rear, outline;
  outline.full_outline = true;
  auto t_rear = make_truck_task(thesis(), rear);
  auto t_outline = make_truck_task(thesis(), outline);
  auto e_rear = t_rear->make_episode();
  auto e_outline = t_outline->make_episode();
  sbb::Point start = make_point({56.0, 60.5, kPi / 2, kPi / 2});
  e_outline->reset(start, standard(), nullptr);
  Played p = play(*e_outline, 0);
  EXPECT_EQ(p.steps, 11);  // y = 60.5 - 11 = 49.5
  EXPECT_EQ(e_outline->finish(nullptr).reason, kWall);
  e_rear->reset(start, standard(), nullptr);
  Played q = play(*e_rear, 0, 200);
  EXPECT_GT(q.steps, 100);
  EXPECT_NE(e_rear->finish(nullptr).reason, kWall);
}

TEST(TruckTask, BothPlantsHitTheWallInTheSameScriptedCollision) {
  TaskOptions kin, dyn;
  dyn.plant = Plant::dynamic;
  for (bool outline : {false, true}) {
    kin.full_outline = dyn.full_outline = outline;
    auto tk = make_truck_task(thesis(), kin);
    auto td = make_truck_task(thesis(), dyn);
    auto ek = tk->make_episode();
    auto ed = td->make_episode();
    // Head-on, reversing at the wall: the rear reaches x = 54.5 on step 16.
    // (The dynamic semi's body reaches 0.7 m behind its rear point, so with
    // the outline test it may touch a step earlier.)
    sbb::Point head_on = make_point({70.5, 5.0, 0.0, 0.0});
    ek->reset(head_on, standard(), nullptr);
    ed->reset(head_on, standard(), nullptr);
    int sk = play(*ek, 0).steps, sd = play(*ed, 0).steps;
    EXPECT_EQ(sk, 16);
    if (outline) EXPECT_LE(std::abs(sk - sd), 1);
    else EXPECT_EQ(sd, 16);
    EXPECT_EQ(ek->finish(nullptr).reason, kWall);
    EXPECT_EQ(ed->finish(nullptr).reason, kWall);
    // Diagonally into the wall's bottom edge (y = -50) weaving +30, -30, -30, +30:
    // heading -45 deg, reversing up and left from (70, -70).
    std::vector<int> weave;
    for (int k = 0; k < 100; ++k) weave.push_back(k % 4 == 0 || k % 4 == 3 ? 1 : 2);
    sbb::Point diagonal = make_point({70.0, -70.0, -kPi / 4, -kPi / 4});
    ek->reset(diagonal, standard(), nullptr);
    ed->reset(diagonal, standard(), nullptr);
    Played pk = play_sequence(*ek, weave), pd = play_sequence(*ed, weave);
    sbb::Outcome ok = ek->finish(nullptr), od = ed->finish(nullptr);
    EXPECT_EQ(ok.reason, kWall) << "outline " << outline;
    EXPECT_EQ(od.reason, kWall) << "outline " << outline;
    EXPECT_GT(pk.steps, 20);
    EXPECT_LE(std::abs(pk.steps - pd.steps), 1) << "outline " << outline;
  }
}

TEST(TruckTask, ObservationWrapsAndRawStateDoesNot) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  auto ep = task->make_episode();
  double th = kPi - 0.01;
  ep->reset(make_point({80.0, 0.0, th, th}), standard(), nullptr);
  ep->step(2);  // right lock: theta_c += atan(1/12), past pi
  double tc = th + std::atan(1.0 / 12.0);
  EXPECT_DOUBLE_EQ(ep->raw_state()[2], tc);
  EXPECT_DOUBLE_EQ(ep->observation()[2], tc - 2 * kPi);
  EXPECT_DOUBLE_EQ(ep->observation()[3], th);
  EXPECT_EQ(ep->observation()[0], ep->raw_state()[0]);
}

TEST(TruckTask, HostContextCountsTrainingEpisodes) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  auto ep = task->make_episode();
  sbb::HostContext ctx;
  ep->reset(make_point({3.5, 0.0, 0.0, 0.0}), standard(), &ctx);
  play(*ep, 0);
  sbb::Outcome o = ep->finish(&ctx);
  EXPECT_EQ(ctx.episodes, 1);
  EXPECT_EQ(ctx.sum_return, o.raw_return);
}

TEST(TruckTask, StartRoutineFollowsSection424) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  sbb::Rng rng(3, 4);
  int below_wall_band = 0;
  for (int i = 0; i < 5000; ++i) {
    TruckState s = point_state(task->sample_point(kStartRoutine, rng));
    EXPECT_GT(s.x, 0.0);
    EXPECT_LT(s.x, 100.0);
    EXPECT_GT(s.y, -100.0);
    EXPECT_LT(s.y, 100.0);
    EXPECT_FALSE(s.x >= 45 && s.x <= 55 && s.y >= -50 && s.y <= 50) << "start in the wall";
    EXPECT_EQ(s.theta_c, s.theta_s);
    EXPECT_GT(s.theta_s, -kPi);
    EXPECT_LE(s.theta_s, kPi);
    if (s.x >= 45 && s.x <= 55) ++below_wall_band;
  }
  // x in [45, 55] only outside the wall's y range: about half of 10% of draws.
  EXPECT_GT(below_wall_band, 150);
  EXPECT_LT(below_wall_band, 400);
}

TEST(TruckTask, StraightLineRuleOnHandMadeStarts) {
  const worlds::TruckWorld& w = *thesis();
  EXPECT_FALSE(straight_path_clear(w, {80.0, 0.0, 0.0, 0.0}));    // straight through the wall
  EXPECT_FALSE(straight_path_clear(w, {80.0, 50.0, 0.0, 0.0}));   // along its top edge
  EXPECT_TRUE(straight_path_clear(w, {80.0, 50.5, 0.0, 0.0}));    // just above it
  EXPECT_TRUE(straight_path_clear(w, {80.0, 0.0, kPi, kPi}));     // reversing away, to x = 100
  EXPECT_TRUE(straight_path_clear(w, {30.0, 0.0, 0.0, 0.0}));     // the wall is ahead, not behind
  // Diagonal: from (90, 90) towards the origin passes (50, 50), the wall's
  // corner; from (90, 91) it crosses the top edge at (49, 50); from (30, 90)
  // it reaches the y-axis at (0, 60), left of the wall.
  EXPECT_FALSE(straight_path_clear(w, {90.0, 90.0, kPi / 4, kPi / 4}));
  EXPECT_FALSE(straight_path_clear(w, {90.0, 91.0, kPi / 4, kPi / 4}));
  EXPECT_TRUE(straight_path_clear(w, {30.0, 90.0, kPi / 4, kPi / 4}));
  // Stops at the field's edge: from (60, 90) heading -pi/2 it reverses up and out.
  EXPECT_TRUE(straight_path_clear(w, {50.0, 90.0, -kPi / 2, -kPi / 2}));
  EXPECT_FALSE(straight_path_clear(w, {50.0, 90.0, kPi / 2, kPi / 2}));
}

TEST(TruckTask, EvaluationSetsAreFixedBySeedAndObeyTheStraightLineRule) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  auto val = task->evaluation_set(sbb::PointSet::validation, 1000, 20130901);
  auto val2 = task->evaluation_set(sbb::PointSet::validation, 1000, 20130901);
  auto test = task->evaluation_set(sbb::PointSet::test, 1000, 20130901);
  auto other = task->evaluation_set(sbb::PointSet::validation, 1000, 7);
  ASSERT_EQ(val.size(), 1000u);
  ASSERT_EQ(test.size(), 1000u);
  for (size_t i = 0; i < val.size(); ++i) {
    EXPECT_EQ(val[i].id, static_cast<int64_t>(i));
    EXPECT_EQ(val[i].v, val2[i].v);
    TruckState s = point_state(val[i]);
    EXPECT_TRUE(straight_path_clear(*thesis(), s));
    EXPECT_EQ(worlds::wall_containing(*thesis(), {s.x, s.y}), -1);
    EXPECT_EQ(s.theta_c, s.theta_s);
  }
  EXPECT_NE(val[0].v, test[0].v);
  EXPECT_NE(val[0].v, other[0].v);
  // The rule rejects a real share of draws: the same stream without it differs.
  sbb::Rng rng(20130901, kValidationStream);
  int rejected = 0;
  for (int i = 0; i < 1000; ++i) rejected += straight_path_clear(*thesis(), sample_start(*thesis(), rng)) ? 0 : 1;
  EXPECT_GT(rejected, 100);
  EXPECT_LT(rejected, 400);
}

TEST(TruckTask, StepAndResetAllocateNothing) {
  for (bool dynamic : {false, true}) {
    for (bool outline : {false, true}) {
      TaskOptions o;
      o.plant = dynamic ? Plant::dynamic : Plant::kinematic;
      o.full_outline = outline;
      auto task = make_truck_task(thesis(), o);
      auto ep = task->make_episode();
      auto points = task->evaluation_set(sbb::PointSet::test, 20, 5);
      sbb::Rng rng(1, 1);
      long before = g_allocations;
      int steps = 0;
      for (const sbb::Point& p : points) {
        ep->reset(p, spatiotemporal(), nullptr);
        for (int k = 0; k < 200; ++k, ++steps) {
          sbb::Step s = ep->step(static_cast<int>(rng.below(3)));
          if (s.terminated || s.truncated) break;
        }
        ep->finish(nullptr);
      }
      EXPECT_GT(steps, 100);
      EXPECT_EQ(g_allocations - before, 0) << "dynamic " << dynamic << " outline " << outline;
    }
  }
}

// step_all (the kinematic plant's steps of many episodes together) gives
// every episode what step() gives it alone, with episodes ending at
// different steps (an ended episode's step says so again), any subset
// stepped, both plants and both outlines, and allocates nothing.
TEST(TruckTask, SteppingManyEpisodesAtOnceEqualsOneByOne) {
  for (bool dynamic : {false, true}) {
    for (bool outline : {false, true}) {
      TaskOptions o;
      o.plant = dynamic ? Plant::dynamic : Plant::kinematic;
      o.full_outline = outline;
      auto task = make_truck_task(thesis(), o);
      constexpr int n = 20;
      std::vector<std::unique_ptr<sbb::Episode>> many, alone;
      std::vector<sbb::Episode*> ptrs;
      auto points = task->evaluation_set(sbb::PointSet::test, n, 7);
      for (int e = 0; e < n; ++e) {
        many.push_back(task->make_episode());
        alone.push_back(task->make_episode());
        many.back()->reset(points[static_cast<size_t>(e)], spatiotemporal(), nullptr);
        alone.back()->reset(points[static_cast<size_t>(e)], spatiotemporal(), nullptr);
        ptrs.push_back(many.back().get());
      }
      sbb::Rng rng(4, 4);
      int ended = 0;
      const long before = g_allocations;
      for (int k = 0; k < (dynamic ? 60 : 400); ++k) {
        int32_t actions[n];
        sbb::Step out[n];
        for (int e = 0; e < n; ++e) actions[e] = static_cast<int32_t>(rng.below(3));
        const uint32_t active = k % 5 == 4 ? (rng.next_u32() & ((1u << n) - 1)) : (1u << n) - 1;
        task->step_all(ptrs, actions, active, out);
        for (int e = 0; e < n; ++e) {
          if (!(active & (1u << e))) continue;
          const sbb::Step s = alone[static_cast<size_t>(e)]->step(actions[e]);
          ASSERT_EQ(out[e].reward, s.reward) << e << " at " << k;
          ASSERT_EQ(out[e].terminated, s.terminated) << e << " at " << k;
          ASSERT_EQ(out[e].truncated, s.truncated) << e << " at " << k;
          ended += s.terminated || s.truncated;
          const auto a = many[static_cast<size_t>(e)]->raw_state();
          const auto b = alone[static_cast<size_t>(e)]->raw_state();
          ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << e << " at " << k;
        }
      }
      EXPECT_EQ(g_allocations - before, 0);
      EXPECT_GT(ended, 0) << "no episode ended: the test would not see an ended one stepped";
      for (int e = 0; e < n; ++e)
        EXPECT_EQ(many[static_cast<size_t>(e)]->finish(nullptr), alone[static_cast<size_t>(e)]->finish(nullptr));
    }
  }
}

TEST(TruckTask, RejectsAThetaTestOutOfRange) {
  TaskOptions o;
  o.spatiotemporal_theta = 0.0;
  EXPECT_THROW(make_truck_task(thesis(), o), std::invalid_argument);
  o.spatiotemporal_theta = 4.0;
  EXPECT_THROW(make_truck_task(thesis(), o), std::invalid_argument);
}

TEST(TruckTask, SpatiotemporalThetaTestIsAParameter) {
  // Ending at the dock with theta_s = 60 deg: a bonus only with the printed pi test.
  TaskOptions text, printed;
  printed.spatiotemporal_theta = kPi;
  double th = 60 * kDegree;
  // Start 2.5 m out along the heading so that 3 straight steps end at x < 0.
  TruckState start{2.5 * std::cos(th), 2.5 * std::sin(th), th, th};
  for (const TaskOptions* o : {&text, &printed}) {
    auto task = make_truck_task(thesis(), *o);
    auto ep = task->make_episode();
    ep->reset(make_point(start), spatiotemporal(), nullptr);
    Played p = play(*ep, 0);
    EXPECT_EQ(p.steps, 3);
    sbb::Outcome out = ep->finish(nullptr);
    double x = 2.5 * std::cos(th) - 3 * std::cos(th), y = 2.5 * std::sin(th) - 3 * std::sin(th);
    double base = 1.0 / std::sqrt(x * x + y * y + th * th + 1.0);
    EXPECT_NEAR(out.G, o == &printed ? base + 200.0 : base, 1e-12);
    EXPECT_FALSE(out.solved);  // 60 deg fails the solved test either way
  }
}

// The continuous action (Episode::step_continuous): a world angle gives the
// atomic action's states bit for bit on both plants, angles beyond the limit
// are clamped, and the task declares it. The continuous step allocates
// nothing either.
void expect_continuous_matches(const TaskOptions& options, int steps) {
  auto task = make_truck_task(thesis(), options);
  ASSERT_TRUE(task->continuous_action().has_value());
  EXPECT_EQ(task->continuous_action()->unit, "rad");
  EXPECT_DOUBLE_EQ(task->continuous_action()->hi, kMaxContinuousSteering);
  auto a = task->make_episode();
  auto b = task->make_episode();
  const sbb::Point start = make_point({70.0, 30.0, 2.0, 2.0});
  a->reset(start, task->evaluation_mode(), nullptr);
  b->reset(start, task->evaluation_mode(), nullptr);
  const double angles[3] = {0.0, 30.0 * kDegree, -30.0 * kDegree};
  const long before = g_allocations;
  for (int t = 0; t < steps; ++t) {
    const int action = (t / 7) % 3;
    sbb::Step sa = a->step(action);
    sbb::Step sb = b->step_continuous(angles[action]);
    for (int j = 0; j < 4; ++j) ASSERT_EQ(a->raw_state()[static_cast<size_t>(j)], b->raw_state()[static_cast<size_t>(j)]) << "step " << t;
    ASSERT_EQ(sa.reward, sb.reward);
    ASSERT_EQ(sa.terminated, sb.terminated);
    if (sa.terminated || sa.truncated) break;
  }
  EXPECT_EQ(g_allocations, before);
}

TEST(TruckTask, ContinuousWorldAngleMatchesAtomicActionKinematic) {
  expect_continuous_matches(TaskOptions{}, 200);
}

TEST(TruckTask, ContinuousWorldAngleMatchesAtomicActionDynamic) {
  TaskOptions o;
  o.plant = Plant::dynamic;
  expect_continuous_matches(o, 40);
}

TEST(TruckTask, ContinuousActionIsClampedAndStartsNewAngles) {
  auto task = make_truck_task(thesis(), TaskOptions{});
  auto a = task->make_episode();
  auto b = task->make_episode();
  auto c = task->make_episode();
  const sbb::Point start = make_point({70.0, 30.0, 0.5, 0.5});
  for (auto* e : {a.get(), b.get(), c.get()}) e->reset(start, task->evaluation_mode(), nullptr);
  a->step_continuous(5.0);
  b->step_continuous(kMaxContinuousSteering);
  c->step_continuous(0.3);
  for (size_t j = 0; j < 4; ++j) EXPECT_EQ(a->raw_state()[j], b->raw_state()[j]);
  // 0.3 rad is none of the world's angles: theta_c turns by atan2(sin 0.3, 6).
  EXPECT_NEAR(c->raw_state()[2], 0.5 - std::atan2(std::sin(0.3), 6.0), 1e-15);
}

// Transfer to another world (sbb evaluate --world): a start is carried
// unchanged when this world's evaluation sets could hold it, and refused
// inside a wall, off the field, or against the straight-line rule.
TEST(TruckTask, EvaluationPointsCarryOntoAnotherWorld) {
  auto two_walls = make_truck_task(
      worlds::load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/two_walls.truck").world,
      TaskOptions{});
  auto point = [](double x, double y, double theta) {
    sbb::Point p;
    p.id = 7;
    p.v = {x, y, theta, theta};
    return p;
  };
  auto reason = [&](const sbb::Point& p) {
    std::string why;
    std::optional<sbb::Point> q = two_walls->carry_evaluation_point(p, &why);
    if (q) {
      EXPECT_EQ(q->v, p.v);
      EXPECT_EQ(q->id, p.id);
      return std::string("kept");
    }
    return why;
  };
  // Reversing from (20, 0) with theta_s = 0 heads for x = 0: clear.
  EXPECT_EQ(reason(point(20.0, 0.0, 0.0)), "kept");
  // Inside the rectangle x in [45, 55], y in [-20, 50].
  EXPECT_NE(reason(point(50.0, 0.0, 0.0)).find("inside a wall"), std::string::npos);
  // Inside the slanted polygon (its centre).
  EXPECT_NE(reason(point(50.0, -47.5, 0.0)).find("inside a wall"), std::string::npos);
  // Off the field (x beyond 100).
  EXPECT_NE(reason(point(120.0, 0.0, 0.0)).find("outside the open field"), std::string::npos);
  // theta_s = pi reverses towards +x, into the rectangle.
  EXPECT_NE(reason(point(20.0, 0.0, kPi)).find("straight-line rule"), std::string::npos);
  // The world's own test set is carried whole.
  for (const sbb::Point& p : two_walls->evaluation_set(sbb::PointSet::test, 50, 3))
    EXPECT_EQ(reason(p), "kept");
}

}  // namespace
}  // namespace truck
