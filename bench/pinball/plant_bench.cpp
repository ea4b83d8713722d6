// bench/pinball/plant_bench.cpp: steps per second of the reference and the
// Box2D plant on the thesis's maze (data/worlds/pinball_hard.maze) under
// uniformly random atomic actions. An episode restarts from a uniform valid
// start after reaching the exit or after kEpisodeSteps steps, so the figures
// include the (amortised) reset. Run:
//   build/bench/pinball/pinball_bench --benchmark_min_time=2
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "physics/pinball/box2d_plant.h"
#include "physics/pinball/pinball_task.h"
#include "physics/pinball/pinball_constants.h"
#include "physics/pinball/reference_plant.h"
#include "base/rng.h"
#include "worlds/maze.h"

namespace {

constexpr int kEpisodeSteps = 2000;

const worlds::Maze& thesis_maze() {
  static const worlds::LoadedMaze loaded =
      worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze");
  return *loaded.maze;
}

// Uniform valid starts (the ball clear of obstacles and outside the exit).
std::vector<pinball::BallState> starts(const worlds::Maze& maze, int n) {
  sbb::Rng rng(12345, 1);
  std::vector<pinball::BallState> out;
  while (static_cast<int>(out.size()) < n) {
    worlds::Vec2 p{rng.uniform(), rng.uniform()};
    double dx = p.x - maze.target.centre.x, dy = p.y - maze.target.centre.y;
    if (dx * dx + dy * dy < maze.target.radius * maze.target.radius) continue;
    if (worlds::ball_clear_of_obstacles(maze, p, maze.ball_radius)) out.push_back({p.x, p.y, 0, 0});
  }
  return out;
}

template <class Plant>
void run(benchmark::State& state, Plant& plant, const worlds::Maze& maze) {
  auto s = starts(maze, 64);
  sbb::Rng rng(99, 3);
  size_t next = 0;
  int t = 0;
  plant.reset(s[next++ % s.size()]);
  for (auto _ : state) {
    pinball::StepResult r = plant.step(static_cast<int>(rng.below(pinball::kNumActions)), maze.target);
    benchmark::DoNotOptimize(r);
    if (r.terminal || ++t == kEpisodeSteps) {
      plant.reset(s[next++ % s.size()]);
      t = 0;
    }
  }
  state.counters["steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void BM_ReferenceStep(benchmark::State& state) {
  pinball::ReferencePlant plant(thesis_maze());
  run(state, plant, thesis_maze());
}
BENCHMARK(BM_ReferenceStep);

void BM_Box2dStep(benchmark::State& state) {
  pinball::Box2dOptions o;
  o.world_steps = static_cast<int>(state.range(0));
  pinball::Box2dPlant plant(thesis_maze(), o);
  run(state, plant, thesis_maze());
}
BENCHMARK(BM_Box2dStep)->Arg(1)->Arg(2);

void BM_Box2dReset(benchmark::State& state) {
  pinball::Box2dPlant plant(thesis_maze());
  auto s = starts(thesis_maze(), 64);
  size_t next = 0;
  for (auto _ : state) {
    plant.reset(s[next++ % s.size()]);
    benchmark::DoNotOptimize(plant.step(pinball::kNone, thesis_maze().target));
  }
}
BENCHMARK(BM_Box2dReset);

// The same through the adaptor (sbb::Episode: virtual step, observation,
// the Eq. 4.1 budget), as the learner drives it; episodes are validation
// style (no host context, budget tau) from the task's own test starts.
void BM_EpisodeStep(benchmark::State& state) {
  static const worlds::LoadedMaze loaded =
      worlds::load_maze(std::string(SBB_SOURCE_DIR) + "/data/worlds/pinball_hard.maze");
  pinball::TaskOptions o;
  o.plant = state.range(0) ? pinball::PlantKind::box2d : pinball::PlantKind::reference;
  auto task = pinball::make_pinball_task(loaded.maze, o);
  auto points = task->evaluation_set(sbb::PointSet::test, 64, 1);
  auto ep = task->make_episode();
  sbb::Rng rng(99, 3);
  size_t next = 0;
  ep->reset(points[next++ % points.size()], task->evaluation_mode(), nullptr);
  for (auto _ : state) {
    sbb::Step s = ep->step(static_cast<int>(rng.below(pinball::kNumActions)));
    benchmark::DoNotOptimize(ep->observation().data());
    if (s.terminated || s.truncated) {
      benchmark::DoNotOptimize(ep->finish(nullptr));
      ep->reset(points[next++ % points.size()], task->evaluation_mode(), nullptr);
    }
  }
  state.SetLabel(state.range(0) ? "box2d" : "reference");
}
BENCHMARK(BM_EpisodeStep)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
