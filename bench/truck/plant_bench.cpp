// bench/truck/plant_bench.cpp: steps per second of the truck plants on the
// thesis world (data/worlds/thesis.truck) under uniformly random atomic
// actions. An episode restarts from the next of 64 starts drawn by the
// thesis's routine when it ends, so the figures include the (amortised)
// reset and the end tests. Run:
//   build/bench/truck/truck_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "physics/truck/dynamic_plant.h"
#include "physics/truck/kinematic_plant.h"
#include "physics/truck/truck_task.h"
#include "base/rng.h"
#include "worlds/truck_world.h"

namespace {

std::shared_ptr<const worlds::TruckWorld> thesis() {
  static const auto w =
      worlds::load_truck_world(std::string(SBB_SOURCE_DIR) + "/data/worlds/thesis.truck").world;
  return w;
}

std::vector<truck::TruckState> starts(int n) {
  sbb::Rng rng(12345, 1);
  std::vector<truck::TruckState> out;
  for (int i = 0; i < n; ++i) out.push_back(truck::sample_start(*thesis(), rng));
  return out;
}

// Steps per second (the Time column is the time per step).
void rate(benchmark::State& state) {
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

// The kinematic map and the default end tests (jackknife, rear in a wall,
// y-axis, Dmax), as plain functions: the plant's own cost.
void BM_KinematicPlantStep(benchmark::State& state) {
  const worlds::TruckWorld& w = *thesis();
  truck::KinematicModel m(w);
  auto s0 = starts(64);
  sbb::Rng rng(99, 3);
  size_t next = 0;
  int t = 0;
  truck::TruckState s = s0[next++ % s0.size()];
  for (auto _ : state) {
    s = truck::kinematic_step(m, s, static_cast<int>(rng.below(3)));
    ++t;
    bool end = truck::jackknifed(s) || worlds::wall_containing(w, {s.x, s.y}) >= 0 ||
               truck::crossed_y_axis(s) || truck::over_time(s, t, w.step_distance, w.max_steps);
    benchmark::DoNotOptimize(s);
    if (end) {
      s = s0[next++ % s0.size()];
      t = 0;
    }
  }
  rate(state);
}
BENCHMARK(BM_KinematicPlantStep);

// What the learner sees: sbb::Episode::step through the task (a virtual call
// per step, the observation, the reward on the last step).
void episode_bench(benchmark::State& state, const truck::TaskOptions& options) {
  auto task = truck::make_truck_task(thesis(), options);
  auto ep = task->make_episode();
  auto s0 = starts(64);
  sbb::Rng rng(99, 3);
  size_t next = 0;
  sbb::Mode mode = task->evaluation_mode();
  ep->reset(truck::make_point(s0[next++ % s0.size()]), mode, nullptr);
  for (auto _ : state) {
    sbb::Step r = ep->step(static_cast<int>(rng.below(3)));
    benchmark::DoNotOptimize(r);
    if (r.terminated || r.truncated) {
      benchmark::DoNotOptimize(ep->finish(nullptr));
      ep->reset(truck::make_point(s0[next++ % s0.size()]), mode, nullptr);
    }
  }
  rate(state);
}

void BM_KinematicEpisodeStep(benchmark::State& state) { episode_bench(state, {}); }
BENCHMARK(BM_KinematicEpisodeStep);

// The continuous action (Episode::step_continuous, tree GP's path): the same
// episodes under a uniformly random steering angle in [-1, 1] rad.
void BM_KinematicEpisodeStepContinuous(benchmark::State& state) {
  auto task = truck::make_truck_task(thesis(), {});
  auto ep = task->make_episode();
  auto s0 = starts(64);
  sbb::Rng rng(99, 3);
  size_t next = 0;
  sbb::Mode mode = task->evaluation_mode();
  ep->reset(truck::make_point(s0[next++ % s0.size()]), mode, nullptr);
  for (auto _ : state) {
    sbb::Step r = ep->step_continuous(rng.uniform(-1.0, 1.0));
    benchmark::DoNotOptimize(r);
    if (r.terminated || r.truncated) {
      benchmark::DoNotOptimize(ep->finish(nullptr));
      ep->reset(truck::make_point(s0[next++ % s0.size()]), mode, nullptr);
    }
  }
  rate(state);
}
BENCHMARK(BM_KinematicEpisodeStepContinuous);

void BM_KinematicEpisodeStepFullOutline(benchmark::State& state) {
  truck::TaskOptions o;
  o.full_outline = true;
  episode_bench(state, o);
}
BENCHMARK(BM_KinematicEpisodeStepFullOutline);

void BM_DynamicEpisodeStep(benchmark::State& state) {
  truck::TaskOptions o;
  o.plant = truck::Plant::dynamic;
  episode_bench(state, o);
  state.counters["substeps"] = o.dynamic.substeps;
}
BENCHMARK(BM_DynamicEpisodeStep);

// The dynamic plant alone, by substeps per 1-m step (the reference setting
// is truck::kDynamicSubsteps): the cost grows linearly with them.
void BM_DynamicPlantStep(benchmark::State& state) {
  truck::DynamicParams p;
  p.substeps = static_cast<int>(state.range(0));
  truck::DynamicPlant d(thesis(), p);
  auto s0 = starts(64);
  sbb::Rng rng(99, 3);
  size_t next = 0;
  int t = 0;
  d.reset(s0[next++ % s0.size()]);
  for (auto _ : state) {
    d.step(static_cast<int>(rng.below(3)));
    benchmark::DoNotOptimize(d.state());
    if (truck::jackknifed(d.state()) || truck::crossed_y_axis(d.state()) || ++t == 600) {
      d.reset(s0[next++ % s0.size()]);
      t = 0;
    }
  }
  rate(state);
  state.counters["substeps"] = p.substeps;
}
BENCHMARK(BM_DynamicPlantStep)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16);

// The fixed evaluation sets: 1000 starts with the straight-line rule.
void BM_EvaluationSet1000(benchmark::State& state) {
  auto task = truck::make_truck_task(thesis(), {});
  for (auto _ : state) benchmark::DoNotOptimize(task->evaluation_set(sbb::PointSet::test, 1000, 1));
}
BENCHMARK(BM_EvaluationSet1000);

}  // namespace
BENCHMARK_MAIN();
