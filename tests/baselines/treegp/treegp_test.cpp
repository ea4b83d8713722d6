// tests/baselines/treegp/treegp_test.cpp: tree GP on the truck: the fitness
// of hand-built programs against hand-played episodes, the steering
// saturation, determinism for 1 and 2 threads, and learning on the wall-less
// world (the best fitness improves over the generations).
#include "baselines/treegp/treegp.h"

#include <gtest/gtest.h>

#include <cmath>

#include "physics/corridor/corridor_domain.h"
#include "physics/truck/truck_task.h"
#include "worlds/truck_world.h"

namespace baselines::treegp {
namespace {

std::shared_ptr<const worlds::TruckWorld> world(const std::string& file) {
  return worlds::load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/" + file).world;
}

Node n(Op op, double v = 0.0) { return {op, v}; }

// A constant program steers 0.3 rad; its fitness on two cases is the sum of
// x^2 + y^2 + theta_s^2 + 1 at the end of each, played by hand through the
// continuous action.
TEST(TreeGp, FitnessIsTheSumOfEndErrors) {
  auto task = truck::make_truck_task(world("thesis.truck"), {});
  Program p;
  p.rpb = {n(Op::constant, 0.3)};
  std::vector<sbb::Point> cases = {truck::make_point({30.0, 10.0, 0.2, 0.2}, 0),
                                   truck::make_point({80.0, -60.0, 2.5, 2.5}, 1)};
  std::vector<double> f = fitness({p}, *task, cases, 1.0, 1, nullptr);
  double want = 0.0;
  auto ep = task->make_episode();
  for (const sbb::Point& c : cases) {
    ep->reset(c, task->evaluation_mode(), nullptr);
    while (true) {
      sbb::Step s = ep->step_continuous(0.3);
      if (s.terminated || s.truncated) break;
    }
    auto o = ep->observation();
    want += o[0] * o[0] + o[1] * o[1] + o[3] * o[3] + 1.0;
  }
  EXPECT_DOUBLE_EQ(f[0], want);
  // A hard left lock jackknifes the first case at once: jackknife_error is
  // added to its error only.
  Program lock;
  lock.rpb = {n(Op::constant, 1.0)};
  std::vector<sbb::Point> one = {truck::make_point({30.0, 10.0, 0.2, 0.2}, 0)};
  const double plain = fitness({lock}, *task, one, 1.0, 1, nullptr)[0];
  ep->reset(one[0], task->evaluation_mode(), nullptr);
  sbb::Step s;
  do s = ep->step_continuous(1.0); while (!s.terminated && !s.truncated);
  ASSERT_EQ(ep->finish(nullptr).reason, truck::kJackknife);
  EXPECT_DOUBLE_EQ(fitness({lock}, *task, one, 1.0, 1, nullptr, 500.0)[0], plain + 500.0);
}

TEST(TreeGp, SteeringSaturatesAndIgnoresNaN) {
  const double obs[4] = {50.0, 0.0, 0.0, 0.0};
  Program p;
  p.rpb = {n(Op::x)};
  EXPECT_EQ(TreePolicy(p, 1.0).steering(obs), 1.0);
  p.rpb = {n(Op::sub), n(Op::theta_c), n(Op::x)};
  EXPECT_EQ(TreePolicy(p, 1.0).steering(obs), -1.0);
  p.rpb = {n(Op::constant, 0.25)};
  EXPECT_EQ(TreePolicy(p, 1.0).steering(obs), 0.25);
  p.rpb = {n(Op::constant, std::nan(""))};
  EXPECT_EQ(TreePolicy(p, 1.0).steering(obs), 0.0);
}

TreeGpParams small() {
  TreeGpParams p;
  p.population = 60;
  p.generations = 4;
  p.cases = 8;
  p.pgap = 2;
  p.adfs = 1;
  p.seed = 12;
  return p;
}

TEST(TreeGp, SameResultForOneAndTwoThreads) {
  auto task = truck::make_truck_task(world("thesis.truck"), {});
  TreeGpResult a = evolve(*task, small(), 1);
  TreeGpResult b = evolve(*task, small(), 2);
  ASSERT_EQ(a.curve.size(), 4u);
  EXPECT_EQ(a.final_population, b.final_population);
  EXPECT_EQ(a.final_standardized, b.final_standardized);
  for (size_t g = 0; g < a.curve.size(); ++g) {
    EXPECT_EQ(a.curve[g].best_adjusted, b.curve[g].best_adjusted);
    EXPECT_EQ(a.curve[g].median_adjusted, b.curve[g].median_adjusted);
    EXPECT_EQ(a.curve[g].steps, b.curve[g].steps);
  }
  TreeGpParams other = small();
  other.seed = 13;
  EXPECT_NE(evolve(*task, other, 2).final_standardized, a.final_standardized);
}

// On the wall-less world, evolution improves the best individual: generation
// 9's best beats the random generation 0's on the same (fixed) cases.
// Tournaments: at this population Koza's proportionate selection on 1 / (1 +
// s) is nearly uniform (s is in the tens of thousands), so it would not show
// learning in 10 generations.
TEST(TreeGp, BestFitnessImprovesWithoutTheWall) {
  auto task = truck::make_truck_task(world("thesis_nowall.truck"), {});
  TreeGpParams p = small();
  p.population = 200;
  p.generations = 10;
  p.pgap = 0;  // fixed cases, so the figures compare
  p.adfs = 0;
  p.selection = Selection::tournament;
  TreeGpResult r = evolve(*task, p, 2);
  EXPECT_GT(r.curve.back().best_adjusted, r.curve.front().best_adjusted);
  EXPECT_GT(r.curve.back().median_adjusted, r.curve.front().median_adjusted);
  // The champion on a small test set.
  auto test = task->evaluation_set(sbb::PointSet::test, 40, 3);
  p.champion_candidates = 10;
  TreeChampion c = select_champion(r, *task, test, p, 2);
  ASSERT_EQ(c.candidate_solved.size(), 10u);
  for (int s : c.candidate_solved) EXPECT_LE(s, c.test.solved);
}

TEST(TreeGp, RefusesParametersOutOfRangeAndDomainsWithoutSteering) {
  auto task = truck::make_truck_task(world("thesis.truck"), {});
  TreeGpParams p = small();
  p.adfs = 5;
  EXPECT_THROW(evolve(*task, p, 1), std::invalid_argument);
  p = small();
  p.pgap = p.cases + 1;
  EXPECT_THROW(evolve(*task, p, 1), std::invalid_argument);
  auto grid = corridor::make_corridor_task({});  // no continuous action
  EXPECT_THROW(evolve(*grid, small(), 1), std::invalid_argument);
}

}  // namespace
}  // namespace baselines::treegp
