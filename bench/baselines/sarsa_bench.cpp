// bench/baselines/sarsa_bench.cpp: what a Sarsa(lambda) step costs beside
// the plant step it learns from (docs/baselines.md, "Cost"):
//   - the order-4 Fourier features of 4 variables (625 cosines) by the
//     angle-addition recurrence (8 libm calls) and by 625 std::cos calls;
//   - a whole Sarsa step's own work (features, 5 x 625 action values,
//     epsilon-greedy, trace marking, weight update, trace decay) on
//     pinball's Fourier basis and on the truck's tile coding;
//   - the plant steps through the adaptor: pinball (Box2D), truck (kinematic);
//   - a tree GP step: one program evaluation (a depth-6 full tree).
// Run (interleaved repetitions, CPU time):
//   build/bench/baselines/baselines_bench --benchmark_repetitions=3 --benchmark_min_time=0.5
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "baselines/sarsa/fourier.h"
#include "baselines/sarsa/sarsa.h"
#include "baselines/treegp/tree.h"
#include "physics/pinball/pinball_task.h"
#include "physics/truck/truck_task.h"
#include "base/rng.h"
#include "worlds/maze.h"
#include "worlds/truck_world.h"

namespace {

std::unique_ptr<sbb::Task> pinball_task() {
  auto maze = worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze").maze;
  return pinball::make_pinball_task(maze, {});
}

std::unique_ptr<sbb::Task> truck_task() {
  auto w = worlds::load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/thesis.truck").world;
  return truck::make_truck_task(w, {});
}

// 256 random observations in the ranges of the experiment files.
std::vector<std::array<double, 4>> observations(const std::vector<double>& lo,
                                                const std::vector<double>& hi) {
  sbb::Rng rng(17, 17);
  std::vector<std::array<double, 4>> out(256);
  for (auto& o : out)
    for (size_t j = 0; j < 4; ++j) o[j] = rng.uniform(lo[j], hi[j]);
  return out;
}

void BM_FourierFeaturesRecurrence(benchmark::State& state) {
  baselines::sarsa::FourierBasis b(4, 4);
  auto ws = b.workspace();
  std::vector<double> phi(625);
  auto obs = observations({0, 0, 0, 0}, {1, 1, 1, 1});
  size_t i = 0;
  for (auto _ : state) {
    b.features(obs[i++ % obs.size()], phi, ws);
    benchmark::DoNotOptimize(phi.data());
  }
}
BENCHMARK(BM_FourierFeaturesRecurrence);

void BM_FourierFeaturesDirectCos(benchmark::State& state) {
  baselines::sarsa::FourierBasis b(4, 4);
  std::vector<double> phi(625);
  auto obs = observations({0, 0, 0, 0}, {1, 1, 1, 1});
  size_t i = 0;
  for (auto _ : state) {
    const auto& s = obs[i++ % obs.size()];
    for (int k = 0; k < 625; ++k) phi[static_cast<size_t>(k)] = b.feature_direct(k, s);
    benchmark::DoNotOptimize(phi.data());
  }
}
BENCHMARK(BM_FourierFeaturesDirectCos);

baselines::sarsa::SarsaParams pinball_params() {
  baselines::sarsa::SarsaParams p;  // experiments/pinball/sarsa.toml
  p.basis = baselines::sarsa::BasisKind::fourier;
  p.lo = {0.0, 0.0, -1.0, -1.0};
  p.hi = {1.0, 1.0, 1.0, 1.0};
  p.alpha = 0.001;
  p.lambda = 0.9;
  p.epsilon = 0.01;
  return p;
}

baselines::sarsa::SarsaParams truck_params() {
  baselines::sarsa::SarsaParams p;  // experiments/truck/sarsa.toml
  p.basis = baselines::sarsa::BasisKind::tiles;
  p.tilings = 16;
  p.tiles = {10, 10, 8, 8};
  p.lo = {0.0, -100.0, -3.2, -3.2};
  p.hi = {100.0, 100.0, 3.2, 3.2};
  p.memory = 262144;
  p.alpha = 0.25;
  p.lambda = 0.25;
  p.epsilon = 0.05;
  p.trace = baselines::sarsa::TraceKind::replacing;
  p.reward = baselines::sarsa::RewardKind::truck;
  return p;
}

void sarsa_step(benchmark::State& state, const sbb::Task& task,
                const baselines::sarsa::SarsaParams& p) {
  baselines::sarsa::SarsaAgent agent(task, p);
  auto obs = observations(p.lo, p.hi);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(agent.step_work(obs[i++ % obs.size()], -1.0));
}

void BM_SarsaStepPinballFourier(benchmark::State& state) {
  auto task = pinball_task();
  sarsa_step(state, *task, pinball_params());
}
BENCHMARK(BM_SarsaStepPinballFourier);

void BM_SarsaStepTruckTiles(benchmark::State& state) {
  auto task = truck_task();
  sarsa_step(state, *task, truck_params());
}
BENCHMARK(BM_SarsaStepTruckTiles);

// The plant step through the adaptor under random actions, restarting at a
// new start when an episode ends.
void plant_step(benchmark::State& state, const sbb::Task& task) {
  auto ep = task.make_episode();
  sbb::Rng rng(5, 5);
  const sbb::Mode mode = task.evaluation_mode();
  ep->reset(task.sample_point(0, rng), mode, nullptr);
  const auto n = static_cast<uint32_t>(task.num_actions());
  for (auto _ : state) {
    sbb::Step s = ep->step(static_cast<int>(rng.below(n)));
    if (s.terminated || s.truncated) {
      state.PauseTiming();
      ep->finish(nullptr);
      ep->reset(task.sample_point(0, rng), mode, nullptr);
      state.ResumeTiming();
    }
  }
}

void BM_PlantStepPinballBox2d(benchmark::State& state) {
  auto task = pinball_task();
  plant_step(state, *task);
}
BENCHMARK(BM_PlantStepPinballBox2d);

void BM_PlantStepTruckKinematic(benchmark::State& state) {
  auto task = truck_task();
  plant_step(state, *task);
}
BENCHMARK(BM_PlantStepTruckKinematic);

void BM_TreeEvaluateDepth6(benchmark::State& state) {
  sbb::Rng rng(3, 3);
  baselines::treegp::Program p = baselines::treegp::make_ramped(4, 0, 2, 6, true, rng);  // full, depth 6
  auto obs = observations({0, -100, -3.2, -3.2}, {100, 100, 3.2, 3.2});
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(baselines::treegp::evaluate(p, obs[i++ % obs.size()]));
  state.counters["nodes"] = static_cast<double>(p.rpb.size());
}
BENCHMARK(BM_TreeEvaluateDepth6);

}  // namespace
BENCHMARK_MAIN();
