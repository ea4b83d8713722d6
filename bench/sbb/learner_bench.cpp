// bench/sbb/learner_bench.cpp: bid cost per effective instruction, the
// learner's cost per environment step (a decision, interpreted or compiled),
// the cost of building (compiling) a graph, and one generation at Table 4.2
// sizes on the corridor domain with 1 and 2 threads.
#include <benchmark/benchmark.h>

#include <algorithm>

#include "physics/corridor/corridor_domain.h"
#include "base/config.h"
#include "sbb/policy.h"
#include "sbb/run.h"
#include "sbb/variation.h"

namespace {

constexpr sbb::ProgramShape kShape{8, 4};

// A program of `length` instructions of which `effective` are effective:
// the effective ones write R0 from the state; the others write R7, never read.
sbb::Program program(int length, int effective, sbb::Rng& rng) {
  sbb::Program p;
  for (int i = 0; i < length; ++i) {
    sbb::Instruction in = sbb::random_instruction(rng, kShape);
    in.op = static_cast<uint8_t>(in.op % 4);  // + - * /: keep R0 live
    in.dst = i < length - effective ? 7 : 0;
    in.from_state = 1;
    p.code.push_back(in);
  }
  sbb::compile(p, kShape);
  return p;
}

void BM_Bid(benchmark::State& state) {
  const int length = static_cast<int>(state.range(0));
  const int effective = static_cast<int>(state.range(1));
  sbb::Rng rng(1, 1);
  std::vector<sbb::Program> programs;
  for (int i = 0; i < 64; ++i) programs.push_back(program(length, effective, rng));
  if (static_cast<int>(programs[0].effective.size()) != effective) state.SkipWithError("shape");
  double s[4] = {0.3, -0.7, 0.1, 0.9};
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sbb::bid(programs[k++ & 63], s, kShape));
    s[0] += 1e-9;
  }
  state.counters["ns_per_effective_instr"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * effective,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Bid)->Args({4, 4})->Args({16, 16})->Args({48, 48})->Args({48, 6})->Args({48, 12});

// A program of 24 instructions, 7..17 of them effective (the thesis's
// counts, 5.2.6). ops = 4: + - * / only, from the state (as the interpreter
// was first measured); ops = 8: every op, any source, the effective ones
// writing R0 or a register a later effective one reads (random, then kept
// only if its effective length is in 7..17).
sbb::Program member_program(int ops, sbb::Rng& rng) {
  if (ops == 4) return program(24, rng.between(7, 17), rng);
  for (;;) {
    sbb::Program p;
    for (int i = 0; i < 24; ++i) p.code.push_back(sbb::random_instruction(rng, kShape));
    sbb::compile(p, kShape);
    if (p.effective.size() >= 7 && p.effective.size() <= 17) return p;
  }
}

// A level of `hosts` hosts of `size` members.
sbb::Level random_level(int hosts, int size, int actions, int ops, sbb::Rng& rng) {
  sbb::Level l;
  int64_t id = 0;
  for (int h = 0; h < hosts; ++h) {
    sbb::Host host;
    host.id = h;
    for (int m = 0; m < size; ++m) {
      sbb::Symbiont s;
      s.id = id++;
      s.action = static_cast<int32_t>(rng.below(static_cast<uint32_t>(actions)));
      s.program = member_program(ops, rng);
      host.members.push_back(s.id);
      l.symbionts.push_back(std::move(s));
    }
    l.hosts.push_back(host);
  }
  return l;
}

// BM_Decide's levels: one level of 60 hosts of 10 members over 5 actions,
// or that level frozen under a second whose members choose its 60 hosts.
void decision_levels(int levels, int ops, sbb::Rng& rng, std::vector<sbb::Level>& frozen,
                     sbb::Level& top) {
  if (levels == 1) {
    top = random_level(60, 10, 5, ops, rng);
  } else {
    frozen.push_back(random_level(60, 10, 5, ops, rng));
    top = random_level(60, 10, 60, ops, rng);
  }
}

sbb::BidEngine engine_arg(benchmark::State& state, int64_t arg) {
  const sbb::BidEngine e = arg ? sbb::BidEngine::compiled : sbb::BidEngine::interpreter;
  state.SetLabel(arg ? "compiled" : "interpreter");
  return e;
}

// The learner's cost per environment step: one decision of a host of 10
// symbionts, at one level or two (10 level-1 members over 60 level-0 hosts).
// Args: levels; same_host (1: the same host every step, as in an episode;
// 0: a different host every call, no help from the branch predictor);
// engine (0 interpreter, 1 compiled); ops (4 or 8, member_program()).
void BM_Decide(benchmark::State& state) {
  const int levels = static_cast<int>(state.range(0));
  const bool same_host = state.range(1) != 0;
  const sbb::BidEngine engine = engine_arg(state, state.range(2));
  const int ops = static_cast<int>(state.range(3));
  sbb::Rng rng(2, 2);
  std::vector<sbb::Level> frozen;
  sbb::Level top;
  decision_levels(levels, ops, rng, frozen, top);
  sbb::PolicyGraph g(frozen, top, kShape, engine);
  if (g.engine() != engine) state.SkipWithError("engine not available in this build");
  double s[4] = {0.3, 0.7, 0.1, -0.2};
  int h = 0;
  double effective = 0;
  for (const auto& sym : top.symbionts) effective += static_cast<double>(sym.program.effective.size());
  for (auto _ : state) {
    benchmark::DoNotOptimize(g.decide(levels - 1, h, s));
    if (!same_host) h = (h + 1) % 60;
    s[0] += 1e-6;
  }
  state.counters["mean_effective_len"] = effective / static_cast<double>(top.symbionts.size());
}
BENCHMARK(BM_Decide)
    ->ArgNames({"levels", "same_host", "compiled", "ops"})
    ->ArgsProduct({{1, 2}, {1, 0}, {0, 1}, {4}})
    ->ArgsProduct({{1, 2}, {1}, {0, 1}, {8}});

// The same decisions for kInFlight episodes at a time
// (PolicyGraph::decide_lanes, compiled 4-lane bids on AVX), as a host's
// episodes are played in lanes. One iteration is kInFlight decisions;
// compare `ns_per_decision` with BM_Decide's time. Args: levels, same_host,
// ops, width (lanes per call: 4 AVX, 8 AVX-512F). Below the top level the
// episodes' own choices decide how many share a host, as in a run.
void BM_DecideLanes(benchmark::State& state) {
  const int levels = static_cast<int>(state.range(0));
  const bool same_host = state.range(1) != 0;
  const int ops = static_cast<int>(state.range(2));
  const int width = static_cast<int>(state.range(3));
  sbb::Rng rng(2, 2);
  std::vector<sbb::Level> frozen;
  sbb::Level top;
  decision_levels(levels, ops, rng, frozen, top);
  sbb::PolicyGraph g(frozen, top, kShape, sbb::BidEngine::compiled, true, width);
  if (g.lane_width() != width) {
    state.SkipWithError("no bids of this many lanes in this build or on this CPU");
    return;
  }
  // Episode k's state is BM_Decide's, shifted by k/10.
  constexpr int n = sbb::kInFlight;
  double s[4 * n];
  const double base[4] = {0.3, 0.7, 0.1, -0.2};
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < 4; ++j) s[4 * k + j] = base[j] + 0.1 * k;
  sbb::Decision out[n];
  int h = 0;
  for (auto _ : state) {
    g.decide_lanes(levels - 1, h, s, n, ~0u, out);
    benchmark::DoNotOptimize(out);
    if (!same_host) h = (h + 1) % 60;
    for (int k = 0; k < n; ++k) s[4 * k] += 1e-6;
  }
  state.counters["ns_per_decision"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * n,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_DecideLanes)
    ->ArgNames({"levels", "same_host", "ops", "width"})
    ->ArgsProduct({{1, 2}, {1, 0}, {4, 8}, {4, 8}});

// The cost of compiling: building a graph of one level of 120 hosts of 10
// members drawn from `symbionts` symbionts (ops = 8 programs), interpreted
// (copying only) or compiled (each symbiont's program once, then the hosts).
// After selection, a truck level holds 267 symbionts in 770 member places
// of 60 hosts; 120 hosts of 10 members over 400 symbionts is about that.
void BM_BuildGraph(benchmark::State& state) {
  const int symbionts = static_cast<int>(state.range(0));
  const sbb::BidEngine engine = engine_arg(state, state.range(1));
  constexpr int kHosts = 120, kSize = 10;
  sbb::Rng rng(4, 4);
  sbb::Level top;
  for (int k = 0; k < symbionts; ++k) {
    sbb::Symbiont s;
    s.id = k;
    s.action = static_cast<int32_t>(rng.below(5));
    s.program = member_program(8, rng);
    top.symbionts.push_back(std::move(s));
  }
  for (int h = 0; h < kHosts; ++h) {
    sbb::Host host;
    host.id = h;
    while (static_cast<int>(host.members.size()) < kSize) {
      const int64_t id = rng.below(static_cast<uint32_t>(symbionts));
      if (std::find(host.members.begin(), host.members.end(), id) == host.members.end())
        host.members.push_back(id);
    }
    std::sort(host.members.begin(), host.members.end());
    top.hosts.push_back(host);
  }
  size_t bytes = 0;
  for (auto _ : state) {
    sbb::PolicyGraph g({}, top, kShape, engine);
    bytes = g.code_bytes();
    benchmark::DoNotOptimize(&g);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["us_per_host"] = benchmark::Counter(n * kHosts / 1e6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["us_per_symbiont"] = benchmark::Counter(n * symbionts / 1e6,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["code_bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_BuildGraph)->ArgNames({"symbionts", "compiled"})->ArgsProduct({{400, 1200}, {0, 1}});

// One generation at Table 4.2 sizes (Psize = Hsize = 120, Pgap 20, Hgap
// 60, omega 10) on a 31 x 31 corridor (episodes up to 200 steps), after 3
// warm-up generations. items = host-point evaluations (episodes).
void BM_Generation(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  corridor::CorridorSpec spec{31, 31, 200};
  auto task = corridor::make_corridor_task(spec);
  sbb::Config cfg = sbb::Config::from_string(
      "[run]\nseed = 3\nthreads = " + std::to_string(threads) +
          "\n[[phase]]\nlevel = \"new\"\ngenerations = 1000000\npoints = \"start\"\n",
      "bench");
  sbb::RunConfig rc = sbb::read_run_config(cfg, *task);
  sbb::Learner learner(*task, rc);
  for (int i = 0; i < 3; ++i) learner.run_generation();
  int64_t episodes = 0, steps = 0;
  for (auto _ : state) {
    sbb::GenerationStats st = learner.run_generation();
    episodes += st.episodes;
    steps += st.steps;
  }
  state.SetItemsProcessed(episodes);
  state.counters["steps_per_episode"] = static_cast<double>(steps) / static_cast<double>(episodes);
}
BENCHMARK(BM_Generation)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(20);

}  // namespace

BENCHMARK_MAIN();
