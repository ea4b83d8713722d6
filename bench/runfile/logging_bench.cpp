// bench/runfile/logging_bench.cpp: what logging a run to HDF5
// costs (docs/performance.md, "Logging"). One corridor run with the thesis's
// population sizes (Table 4.2: psize 120, pgap 20, hsize 120, hgap 60), two
// phases of 10 generations, 500 validation and 500 test points, one thread:
//
//   BM_ChampionLogging  no run file (the learner and champion selection
//                       only) against champion-only logging: a generation row
//                       per generation, a checkpoint every 10, the final
//                       section with the champion's 500 test episodes (what
//                       `sbb run` does by default); the two alternate, six
//                       pairs
//   BM_TrainingLogging  no run file against every training episode of every
//                       generation logged (log_training_every = 1), two pairs
//
// Counters: wall_ratio and cpu_ratio (logged / none, over all pairs),
// none_s and logged_s (seconds a run), file_MB, logged_steps and
// bytes_per_step (of the whole file).
//
// BM_Create and BM_Part/K time the parts of champion-only logging: creating
// the file; K = 1 a generation row, 2 a generation row with a checkpoint
// (fsync'ed), 3 the final section with 500 test episodes, 4 recording those
// episodes. BM_Commit/N times one generation's transaction on a file already
// holding N logged steps: it should not grow with N (transactions are
// replayed onto the alternate copy, not copied; run_file.h).
//
//   build-runfile/bench/runfile/runfile_bench --benchmark_repetitions=3
//       --benchmark_report_aggregates_only=true   (one line)
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>

#include <filesystem>
#include <string>

#include "physics/registry.h"
#include "runfile/recorder.h"
#include "runfile/run_file.h"
#include "base/config.h"
#include "sbb/run.h"

namespace {

namespace fs = std::filesystem;

const char* kConfig = R"([run]
name = "logging-bench"
seed = 1
threads = 1
checkpoint_every = 10
log_training_every = 0
[domain]
name = "corridor"
[sbb]
psize = 120
pgap = 20
hsize = 120
hgap = 60
[evaluation]
validation = 500
test = 500
[[phase]]
level = "new"
generations = 10
points = "start_goal"
[[phase]]
level = "new"
generations = 10
points = "start"
)";

struct Experiment {
  sbb::Config cfg;
  std::unique_ptr<sbb::Task> task;
  sbb::RunConfig rc;
  std::string toml;
  explicit Experiment(const std::string& set) : cfg(sbb::Config::from_string(kConfig, "bench")) {
    if (!set.empty()) cfg.set(set);
    sbb::ConfigTable root = cfg.root();
    sbb::ConfigTable dom = root.table("domain");
    task = physics::find_domain(dom.string("name", "")).make_task(dom, cfg);
    dom.finish();
    rc = sbb::read_run_config(cfg, *task);
    toml = cfg.to_toml();
  }
};

std::string temp_path(const std::string& name) {
  return (fs::temp_directory_path() / ("sbb-logging-bench-" + name + ".h5")).string();
}

// One run of `e` in `mode` (0: no run file, 1: champion-only, 2: with
// training episodes); returns its wall and CPU seconds, and the file's size
// and logged steps.
struct Timing {
  double wall = 0, cpu = 0, bytes = 0, steps = 0;
};

double cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

Timing run_once(const Experiment& e, int mode, const std::string& path) {
  std::error_code ec;
  fs::remove(path, ec);
  Timing t;
  const auto w0 = std::chrono::steady_clock::now();
  const double c0 = cpu_seconds();
  sbb::Learner learner(*e.task, e.rc);
  if (mode == 0) {
    sbb::RunObserver none;
    learner.run(none);
    benchmark::DoNotOptimize(learner.select_champion());
  } else {
    runfile::RunFile file = runfile::RunFile::create(path, e.toml, e.rc, *e.task, "bench");
    runfile::RunRecorder recorder(file, e.rc);
    learner.run(recorder);
    benchmark::DoNotOptimize(runfile::finish_run(file, learner));
    t.steps = static_cast<double>(file.info().steps);
  }
  t.cpu = cpu_seconds() - c0;
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  if (mode != 0) t.bytes = static_cast<double>(fs::file_size(path));
  fs::remove(path, ec);
  return t;
}

// Runs `plain` without a run file and `logged` with logging `mode`,
// alternating (so that the machine's other load falls on both alike), and
// reports the ratios of their total times, the file size and, per logged
// step, its bytes.
void compare(benchmark::State& state, const Experiment& plain, const Experiment& logged_e,
             int mode, const std::string& path) {
  Timing none, logged;
  for (auto _ : state) {
    Timing a = run_once(plain, 0, path), b = run_once(logged_e, mode, path);
    none.wall += a.wall;
    none.cpu += a.cpu;
    logged.wall += b.wall;
    logged.cpu += b.cpu;
    logged.bytes = b.bytes;
    logged.steps = b.steps;
  }
  state.counters["wall_ratio"] = logged.wall / none.wall;
  state.counters["cpu_ratio"] = logged.cpu / none.cpu;
  state.counters["none_s"] = none.wall / static_cast<double>(state.iterations());
  state.counters["logged_s"] = logged.wall / static_cast<double>(state.iterations());
  state.counters["file_MB"] = logged.bytes / 1e6;
  state.counters["logged_steps"] = logged.steps;
  state.counters["bytes_per_step"] = logged.steps > 0 ? logged.bytes / logged.steps : 0.0;
}

// No run file against champion-only logging (the default).
void BM_ChampionLogging(benchmark::State& state) {
  Experiment e("");
  compare(state, e, e, 1, temp_path("champion"));
}
BENCHMARK(BM_ChampionLogging)->Unit(benchmark::kSecond)->Iterations(6);

// The same with every training episode of every generation logged.
void BM_TrainingLogging(benchmark::State& state) {
  Experiment none_e(""), all_e("run.log_training_every=1");
  compare(state, none_e, all_e, 2, temp_path("training"));
}
BENCHMARK(BM_TrainingLogging)->Unit(benchmark::kSecond)->Iterations(2);

// A run file holding `steps` logged steps (level-0 episodes of 1000 steps).
void fill(runfile::RunFile& file, const sbb::Task& task, int64_t steps) {
  std::vector<sbb::TrainingRecord> records;
  const auto episode = task.make_episode();
  for (int64_t done = 0; done < steps; done += 1000) {
    sbb::TrainingRecord r;
    r.host_id = done;
    r.point.id = done;
    r.outcome.steps = 1000;
    for (int t = 0; t < 1000; ++t) {
      sbb::TraceStep s;
      s.observation = {double(t % 9), double(t % 7), 1.0, 2.0};
      s.raw_state = {double(t % 9), double(t % 7), 4.0, 4.0};
      s.decision.action = t % 4;
      s.decision.levels = 1;
      s.decision.choices[0] = {0, t % 13, 0.25 * (t % 5)};
      s.step = {-0.01, t == 999, false};
      r.trace.steps.push_back(s);
    }
    r.trace.final_observation = {0, 0, 0, 0};
    r.trace.final_raw_state = {0, 0, 0, 0};
    records.push_back(std::move(r));
  }
  file.append_training_records(sbb::RunState{}, records);
}

void BM_Commit(benchmark::State& state) {
  Experiment e("");
  const std::string path = temp_path("commit");
  std::error_code ec;
  fs::remove(path, ec);
  runfile::RunFile file = runfile::RunFile::create(path, e.toml, e.rc, *e.task, "bench");
  if (state.range(0) > 0) fill(file, *e.task, state.range(0));
  sbb::GenerationStats st;
  for (auto _ : state) file.append_generation(st);
  state.counters["file_MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
  fs::remove(path, ec);
}
BENCHMARK(BM_Commit)->Arg(0)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond);

// The parts of champion-only logging, on the state after 10 generations of
// the run above: creating the file, a generation row, a generation row with
// a checkpoint, the final section with 500 test episodes, and recording the
// champion's test episodes (trace_set, run by finish_run).
struct Parts {
  Experiment e{""};
  sbb::Learner learner{*e.task, e.rc};
  sbb::ChampionReport report;
  std::vector<sbb::Point> validation, test;
  Parts() {
    for (int g = 0; g < 10; ++g) learner.run_generation();
    report = learner.select_champion();
    validation = e.task->evaluation_set(sbb::PointSet::validation, 500, e.rc.evaluation.seed);
    test = e.task->evaluation_set(sbb::PointSet::test, 500, e.rc.evaluation.seed);
  }
  std::vector<sbb::EpisodeTrace> traces() {
    return sbb::trace_set(learner.graph(), report.level, report.host, test,
                          e.task->evaluation_mode(), learner.pool(), nullptr);
  }
};

void BM_Create(benchmark::State& state) {
  Experiment e("");
  const std::string path = temp_path("create");
  std::error_code ec;
  for (auto _ : state) {
    state.PauseTiming();
    fs::remove(path, ec);
    state.ResumeTiming();
    benchmark::DoNotOptimize(runfile::RunFile::create(path, e.toml, e.rc, *e.task, "bench"));
  }
  fs::remove(path, ec);
}
BENCHMARK(BM_Create)->Unit(benchmark::kMillisecond);

void BM_Part(benchmark::State& state) {
  const int part = static_cast<int>(state.range(0));
  Parts p;
  const std::string path = temp_path("part");
  std::error_code ec;
  fs::remove(path, ec);
  std::vector<sbb::EpisodeTrace> traces = p.traces();
  for (auto _ : state) {
    if (part == 4) {
      benchmark::DoNotOptimize(p.traces());
      continue;
    }
    state.PauseTiming();
    fs::remove(path, ec);
    auto file = std::make_unique<runfile::RunFile>(
        runfile::RunFile::create(path, p.e.toml, p.e.rc, *p.e.task, "bench"));
    sbb::GenerationStats st;
    file->append_generation(st);  // the session's first transaction copies; time the next
    state.ResumeTiming();
    if (part == 1) file->append_generation(st);
    if (part == 2) file->commit_generation(&st, p.learner.state(), nullptr, true);
    if (part == 3) file->write_final(p.learner.state(), p.report, p.validation, p.test, traces);
    state.PauseTiming();
    file.reset();
    state.ResumeTiming();
  }
  fs::remove(path, ec);
}
BENCHMARK(BM_Part)->DenseRange(1, 4)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
