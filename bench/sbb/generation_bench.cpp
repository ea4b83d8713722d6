// bench/sbb/generation_bench.cpp: the learner on the real domains.
//   BM_Generation/<domain>/<threads>: one generation at Table 4.2 sizes
//     (Psize = Hsize = 120, Pgap 20, Hgap 60) after one warm-up generation;
//     items = host-point evaluations (episodes).
//   BM_StepShare/<domain>: per atomic step, the learner's decision and the
//     plant's step timed apart on the same recorded episodes of evolved
//     hosts; learner_share = decide / (decide + step).
// Domains are built through the registry from the shipped world files.
#include <benchmark/benchmark.h>

#include <chrono>
#include <sstream>
#include <string>

#include "physics/registry.h"
#include "base/config.h"
#include "sbb/evaluate.h"
#include "sbb/run.h"

namespace {

struct DomainCase {
  const char* name;
  const char* domain_toml;  // the [domain] table
  const char* points;
  const char* reward;
  int omega;
};

const DomainCase kCases[] = {
    {"pinball_box2d",
     "name = \"pinball\"\nworld = \"" SBB_SOURCE_DIR "/data/worlds/pinball_hard.maze\"\nplant = \"box2d\"\n",
     "start", "budget", 10},
    {"pinball_reference",
     "name = \"pinball\"\nworld = \"" SBB_SOURCE_DIR "/data/worlds/pinball_hard.maze\"\nplant = \"reference\"\n",
     "start", "budget", 10},
    {"truck_kinematic",
     "name = \"truck\"\nworld = \"" SBB_SOURCE_DIR "/data/worlds/thesis.truck\"\nplant = \"kinematic\"\n",
     "start", "standard", 15},
    {"corridor", "name = \"corridor\"\nwidth = 31\nheight = 31\nmax_steps = 200\n", "start",
     "efficiency", 10},
};

struct Built {
  sbb::Config cfg;
  std::unique_ptr<sbb::Task> task;
  sbb::RunConfig rc;
};

Built build(const DomainCase& c, int threads) {
  std::ostringstream text;
  text << "[run]\nseed = 5\nthreads = " << threads << "\n[sbb]\nomega = " << c.omega
       << "\n[domain]\n" << c.domain_toml << "[[phase]]\nlevel = \"new\"\ngenerations = 1000000\n"
       << "points = \"" << c.points << "\"\nreward = \"" << c.reward << "\"\n";
  Built b{sbb::Config::from_string(text.str(), c.name), nullptr, {}};
  b.task = physics::make_task(b.cfg);
  b.rc = sbb::read_run_config(b.cfg, *b.task);
  return b;
}

void BM_Generation(benchmark::State& state, const DomainCase* c) {
  const int threads = static_cast<int>(state.range(0));
  Built b = build(*c, threads);
  sbb::Learner learner(*b.task, b.rc);
  learner.run_generation();
  int64_t episodes = 0, steps = 0;
  for (auto _ : state) {
    sbb::GenerationStats st = learner.run_generation();
    episodes += st.episodes;
    steps += st.steps;
  }
  state.SetItemsProcessed(episodes);
  state.counters["steps_per_episode"] = static_cast<double>(steps) / static_cast<double>(episodes);
}

void BM_StepShare(benchmark::State& state, const DomainCase* c) {
  Built b = build(*c, 1);
  b.rc.params.psize = 40;
  b.rc.params.pgap = 10;
  b.rc.params.hsize = 40;
  b.rc.params.hgap = 20;
  sbb::Learner learner(*b.task, b.rc);
  for (int g = 0; g < 3; ++g) learner.run_generation();  // some selection
  sbb::PolicyGraph graph = learner.graph();
  std::vector<sbb::Point> points = b.task->evaluation_set(sbb::PointSet::validation, 20, 1);
  std::unique_ptr<sbb::Episode> ep = b.task->make_episode();
  const int hosts = static_cast<int>(learner.state().current.hosts.size());
  const int level = learner.state().level();
  double decide_s = 0, step_s = 0;
  int64_t steps = 0;
  using clock = std::chrono::steady_clock;
  for (auto _ : state) {
    for (size_t p = 0; p < points.size(); ++p) {
      const int host = static_cast<int>(p) % hosts;
      ep->reset(points[p], b.task->evaluation_mode(), nullptr);
      for (;;) {
        auto t0 = clock::now();
        sbb::Decision d = graph.decide(level, host, ep->observation().data());
        auto t1 = clock::now();
        sbb::Step s = ep->step(d.action);
        auto t2 = clock::now();
        decide_s += std::chrono::duration<double>(t1 - t0).count();
        step_s += std::chrono::duration<double>(t2 - t1).count();
        ++steps;
        if (s.terminated || s.truncated) break;
      }
      ep->finish(nullptr);
    }
  }
  state.SetItemsProcessed(steps);
  state.counters["decide_us"] = 1e6 * decide_s / static_cast<double>(steps);
  state.counters["step_us"] = 1e6 * step_s / static_cast<double>(steps);
  state.counters["learner_share"] = decide_s / (decide_s + step_s);
}

int register_all() {
  for (const DomainCase& c : kCases) {
    bool known = false;
    const std::string toml = c.domain_toml;
    for (const physics::Domain& d : physics::domains()) {
      std::string quoted = "\"";
      quoted += d.name;
      quoted += "\"";
      known |= toml.find(quoted) != std::string::npos;
    }
    if (!known) continue;
    std::string generation = "BM_Generation/", share = "BM_StepShare/";
    generation += c.name;
    share += c.name;
    benchmark::RegisterBenchmark(generation.c_str(), BM_Generation, &c)
        ->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(2);
    benchmark::RegisterBenchmark(share.c_str(), BM_StepShare, &c)
        ->Unit(benchmark::kMillisecond)->Iterations(3);
  }
  return 0;
}
const int registered = register_all();

}  // namespace

BENCHMARK_MAIN();
