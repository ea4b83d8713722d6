// experiments/cli/cmd_run.cpp: `sbb run`: one trial of an experiment, from
// its configuration or resumed from its run file, under mpirun or alone.
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <unistd.h>

#include "base/fs.h"
#include "baselines/run/commands.h"
#include "baselines/run/learner.h"
#include "experiments/cli/progress.h"
#include "experiments/cli/run_setup.h"
#include "experiments/cli/subcommands.h"
#include "experiments/cli/version.h"
#include "experiments/mpi/evaluation.h"
#include "physics/registry.h"
#include "runfile/baseline_file.h"
#include "runfile/recorder.h"
#include "runfile/run_file.h"
#include "base/config.h"
#include "sbb/estimate.h"
#include "sbb/run.h"

namespace cli {

namespace {

// Set by SIGINT/SIGTERM; the run loop stops between generations. With
// g_end_of_run below, the only globals of the program: a signal handler can
// reach nothing else.
std::atomic<bool> g_stop{false};
extern "C" void on_signal(int) { g_stop.store(true); }

// The end-of-run work (champion, test episodes, analysis records) cannot be
// stopped half way, and its results are stored in one final transaction;
// the checkpoint after the last generation is on disk before it starts. A
// signal then ends the program at once: it says what is kept, removes the
// writer's side files (PATH.alt, PATH.lock; PATH itself is always a
// complete version, run_file.h) and exits 130. Only async-signal-safe
// calls; the strings are set before the handler is installed.
struct EndOfRunInterrupt {
  std::string message;  // written to stderr
  std::string alt;      // side files to remove ("" without a run file)
  std::string lock;
};
EndOfRunInterrupt g_end_of_run;
extern "C" void on_signal_at_end_of_run(int) {
  const EndOfRunInterrupt& e = g_end_of_run;
  ssize_t ignored = ::write(STDERR_FILENO, e.message.data(), e.message.size());
  (void)ignored;
  if (!e.alt.empty()) ::unlink(e.alt.c_str());
  if (!e.lock.empty()) ::unlink(e.lock.c_str());
  ::_exit(130);
}

// --- sbb run -----------------------------------------------------------------

// The shorthands (--seed, --threads, --generations) are kept as the text
// the user typed and checked by the rule of the key they stand for, so that
// `--seed -3` fails exactly as `--set run.seed=-3` does.
struct RunOptions {
  std::string config;
  std::vector<std::string> sets;
  std::optional<std::string> seed;         // run.seed
  std::string out;                         // "": the config's
  std::optional<std::string> threads;      // run.threads
  std::optional<std::string> generations;  // caps every phase's generations
  bool quiet = false;
  bool dry_run = false;
  bool overwrite = false;             // replace an existing run file
  std::string resume;                 // a run file to continue
  std::optional<std::string> extend;  // with resume: more generations for the last phase
};

// A configured experiment: the document, its task and the learner's view.
struct Experiment {
  sbb::Config cfg;
  std::unique_ptr<sbb::Task> task;
  sbb::RunConfig rc;
};

// The --generations cap, checked by the rule of a phase's `generations`.
int64_t generation_cap(const std::optional<std::string>& text) {
  if (!text) return -1;
  return sbb::parse_integer_option("--generations " + *text, *text, sbb::kMinGenerations,
                                   sbb::kMaxGenerations);
}

// A run file path must not name a folder (it would be replaced, or refused
// with advice to resume it).
void check_not_folder(const std::string& path) {
  if (std::filesystem::is_directory(path))
    throw std::runtime_error(path +
                             " is a folder, not a run file: give --out a file path, "
                             "e.g. " +
                             (std::filesystem::path(path) / "{name}-seed{seed}.h5").string());
}

Experiment load_experiment(sbb::Config cfg, int64_t generation_cap) {
  Experiment e{std::move(cfg), nullptr, {}};
  e.task = physics::make_task(e.cfg);
  e.rc = sbb::read_run_config(e.cfg, *e.task, generation_cap);
  e.cfg.root().finish();
  return e;
}

void print_summary(const sbb::ChampionReport& r, const sbb::RunConfig& rc, double seconds,
                   std::ostream& out) {
  char line[512];
  std::snprintf(line, sizeof line,
                "champion: host %lld (level %d), validation %d/%zu solved, mean G %.4f\n",
                static_cast<long long>(r.host_id), r.level, r.validation.solved,
                r.validation.outcomes.size(), r.validation.mean_G);
  out << line;
  std::snprintf(line, sizeof line, "test: %d/%zu solved, mean G %.4f\n", r.test.solved,
                r.test.outcomes.size(), r.test.mean_G);
  out << line;
  out << "run \"" << rc.name << "\" seed " << rc.seed << " took " << cli::format_duration(seconds)
      << "\n";
}

// Runs `learner` to the end with its run file (if any), then picks and
// tests the champion. Returns the exit code.
int drive(sbb::Learner& learner, runfile::RunFile* file, bool quiet, double seconds_before) {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  auto t0 = std::chrono::steady_clock::now();
  cli::Progress progress(learner.config(), std::cerr, quiet);
  std::optional<runfile::RunRecorder> recorder;
  if (file) recorder.emplace(*file, learner.config(), &progress);
  sbb::RunObserver& observer = recorder ? static_cast<sbb::RunObserver&>(*recorder) : progress;
  if (!quiet)
    std::cerr << "running \"" << learner.config().name << "\" on " << learner.threads()
              << " thread(s)" << (file ? ", run file " + file->path() : std::string()) << "\n";
  if (!quiet && learner.state().generation == 0)  // engine plants: sbb/estimate.h
    if (auto e = sbb::estimate_trial(learner.task(), learner.config(), learner.threads()))
      std::cerr << e->line() << "\n";
  if (!learner.run(observer, &g_stop)) {
    std::cerr << "interrupted after generation " << learner.state().generation;
    if (recorder) {
      recorder->checkpoint_now(learner.state());
      std::cerr << "; checkpoint written, continue with: sbb run --resume " << file->path();
    }
    std::cerr << "\n";
    return 130;
  }
  // The evolution is over: a checkpoint of its last generation (unless one
  // was due anyway), so that `--resume` does only the end-of-run work. From
  // here a signal ends the program at once, keeping that checkpoint.
  const int64_t generation = learner.state().generation;
  if (recorder && file->info().checkpoint_generation != generation)
    recorder->checkpoint_now(learner.state());
  g_end_of_run.message =
      file ? "\ninterrupted during the end-of-run work; " + file->path() +
                 " keeps the checkpoint after generation " + std::to_string(generation) +
                 " (every generation); do the end-of-run work with: sbb run --resume " +
                 file->path() + "\n"
           : std::string("\ninterrupted during the end-of-run work (no run file: nothing kept)\n");
  g_end_of_run.alt = file ? file->path() + ".alt" : "";
  g_end_of_run.lock = file ? file->path() + ".lock" : "";
  std::signal(SIGINT, on_signal_at_end_of_run);
  std::signal(SIGTERM, on_signal_at_end_of_run);
  if (g_stop.load()) on_signal_at_end_of_run(SIGINT);  // a signal came during the checkpoint
  sbb::ChampionReport r;
  if (file) {
    r = runfile::finish_run(*file, learner,
                            [&](const std::vector<runfile::EndOfRunStep>& plan, size_t next) {
                              progress.on_end_of_run(plan, next);
                            });
  } else {
    if (!quiet)
      std::cerr << "selecting the champion on " << learner.config().evaluation.validation
                << " validation points\n";
    r = learner.select_champion();
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  double seconds =
      seconds_before + std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  print_summary(r, learner.config(), seconds, std::cout);
  if (file) std::cout << "run file: " << file->path() << "\n";
  return 0;
}

// `level = "load"` phases take levels from other run files, checked
// against this run's task and register count.
void set_loader(sbb::Learner& learner) {
  const sbb::Task& task = learner.task();
  const int registers = learner.config().params.registers;
  learner.set_level_loader([&task, registers](const std::string& path, int levels) {
    return runfile::load_levels(path, levels, task, registers);
  });
}

// Where a missing `from` file was looked for: a relative `from` is read
// beside the configuration first, then from the working directory (the
// configuration holds it made absolute from the latter, Config::resolve_path).
std::string tried_paths(const std::string& absolute, const std::string& config) {
  namespace fs = std::filesystem;
  const fs::path cwd = fs::current_path();
  const fs::path rel = fs::path(absolute).lexically_relative(cwd);
  if (config.empty() || rel.empty() || *rel.begin() == "..") return "tried " + absolute;
  const fs::path beside = fs::absolute(fs::path(config).parent_path() / rel).lexically_normal();
  if (beside == fs::path(absolute)) return "tried " + absolute;
  return "tried " + beside.string() + " (beside " + config + ") and " + absolute +
         " (from the working directory)";
}

// `ranks`: under mpirun, ranks > 0 serve rank 0's episodes (experiments/mpi/).
int resume_command(const RunOptions& o, mpi::TrialRanks& ranks) {
  if (o.generations)
    throw std::runtime_error(
        "--resume continues a run as it was configured: to give its last "
        "phase more generations, use --extend N");
  if (!o.config.empty() || !o.sets.empty() || o.seed || !o.out.empty())
    throw std::runtime_error(
        "--resume continues a run exactly as it was configured: only "
        "--threads, --quiet and --extend may be given with it");
  if (baselines::is_baseline_file(o.resume)) {
    if (o.extend)
      throw std::runtime_error(o.resume +
                               ": --extend is for SBB run files (a baseline's run "
                               "is configured by its own [learner] table)");
    baselines::ResumeOptions b;
    if (o.threads)
      b.threads = static_cast<int>(
          sbb::parse_integer_option("--threads " + *o.threads, *o.threads, 0, sbb::kMaxThreads));
    b.quiet = o.quiet;
    b.version = sbb_version();
    return baselines::resume_command(o.resume, b, std::cout, std::cerr);
  }
  runfile::RunFile file = runfile::RunFile::open(o.resume);
  if (o.extend) {
    // The rule of a phase's `generations`, for the generations added.
    const int64_t more = sbb::parse_integer_option("--extend " + *o.extend, *o.extend,
                                                   sbb::kMinGenerations, sbb::kMaxGenerations);
    // Every rank would rewrite the file: extend in one process, then resume
    // under the launcher.
    if (ranks.several())
      throw std::runtime_error(
          "--extend rewrites the run file, so it runs in one process: give "
          "it without mpirun");
    const bool was_complete = file.info().complete;
    file.extend_last_phase(more);
    if (!o.quiet)
      std::cerr << "extending " << o.resume << ": its last phase now has "
                << file.info().schedule.back().generations << " generations (" << more << " more"
                << (was_complete ? "; the champion will be selected again" : "") << ")\n";
  }
  if (file.info().complete)
    throw std::runtime_error(o.resume +
                             ": the run is complete; nothing to resume (to give its "
                             "last phase more generations: --extend N)");
  std::unique_ptr<runfile::RunSetup> setup = runfile::rebuild_run(file);
  if (o.threads) {
    // The rule of run.threads, applied to the rebuilt configuration.
    setup->rc.threads = static_cast<int>(
        sbb::parse_integer_option("--threads " + *o.threads, *o.threads, 0, sbb::kMaxThreads));
  }
  if (ranks.worker()) return ranks.serve(*setup->task, setup->rc);
  std::optional<sbb::RunState> state = file.resume();
  const int64_t after = state ? state->generation : 0;
  sbb::Learner learner = state ? sbb::Learner(*setup->task, setup->rc, std::move(*state))
                               : sbb::Learner(*setup->task, setup->rc);
  if (!o.quiet && learner.finished())
    std::cerr << "resuming " << o.resume << ": every generation (" << after
              << ") is done; doing the end-of-run work\n";
  else if (!o.quiet) std::cerr << "resuming " << o.resume << " after generation " << after << "\n";
  set_loader(learner);
  learner.set_evaluation_backend(ranks.backend(learner, &g_stop, o.quiet));
  return drive(learner, &file, o.quiet, 0.0);
}

int run_command(const RunOptions& o, mpi::TrialRanks& ranks) {
  if (!o.resume.empty()) return resume_command(o, ranks);
  if (o.extend) throw std::runtime_error("--extend N goes with --resume RUN.h5 (a run to extend)");
  if (o.config.empty())
    throw std::runtime_error("sbb run needs --config FILE (or --resume RUN.h5)");
  sbb::Config cfg = sbb::Config::from_file(o.config);
  for (const std::string& s : o.sets) cfg.set(s);
  if (o.seed) cfg.set("run.seed", *o.seed, "--seed " + *o.seed);
  if (o.threads) cfg.set("run.threads", *o.threads, "--threads " + *o.threads);
  if (!o.out.empty()) cfg.set("run.out", base::toml_string(o.out), "--out " + o.out);
  // [learner] kind: the baselines (baselines/run/) run themselves.
  if (const std::string kind = baselines::learner_kind(cfg); kind != "sbb")
    return baselines::run_command(
        std::move(cfg), kind,
        {generation_cap(o.generations), o.quiet, o.dry_run, o.overwrite, o.config, sbb_version()},
        runfile::remove_run_file, std::cout, std::cerr);
  Experiment e = load_experiment(std::move(cfg), generation_cap(o.generations));
  if (o.dry_run) {
    std::cout << e.cfg.to_toml() << "\n";
    return 0;
  }
  if (ranks.worker()) return ranks.serve(*e.task, e.rc);
  // The run file: never overwrite one.
  const std::string out_path = sbb::expand_run_pattern(e.rc.out, e.rc.name, e.rc.seed);
  std::optional<runfile::RunFile> file;
  if (!out_path.empty()) {
    check_not_folder(out_path);
    if (std::filesystem::exists(out_path)) {
      if (!o.overwrite) throw std::runtime_error(runfile::existing_run_file_error(out_path));
      runfile::remove_run_file(out_path);
    }
    std::filesystem::path parent = std::filesystem::path(out_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
  }
  if (!o.quiet) {
    std::cout << "# effective configuration of " << o.config << "\n" << e.cfg.to_toml() << "\n\n";
    std::cout.flush();
  }
  // Levels to load must be there before the run file is made.
  for (size_t k = 0; k < e.rc.phases.size(); ++k) {
    const sbb::PhaseConfig& ph = e.rc.phases[k];
    if (ph.level != sbb::PhaseConfig::LevelAction::load) continue;
    if (!std::filesystem::exists(ph.load_from))
      throw std::runtime_error("phase " + std::to_string(k + 1) +
                               " loads levels from a run file "
                               "that is not there: " +
                               tried_paths(ph.load_from, o.config));
    runfile::load_levels(ph.load_from, ph.load_levels, *e.task, e.rc.params.registers);
  }
  if (!out_path.empty())
    file.emplace(runfile::RunFile::create(out_path, e.cfg.to_toml(), e.rc, *e.task, sbb_version()));
  sbb::Learner learner(*e.task, e.rc);
  set_loader(learner);
  learner.set_evaluation_backend(ranks.backend(learner, &g_stop, o.quiet));
  return drive(learner, file ? &*file : nullptr, o.quiet, 0.0);
}

}  // namespace

Subcommand add_run(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  RunOptions& o = *options;
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Run one trial of an experiment: evolve, pick the champion on the validation set, "
      "test it, print the test count.");
  cmd->add_option("-c,--config", o.config, "Experiment TOML file (experiments/*/)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--resume", o.resume,
                  "Continue an interrupted run from its run file's last checkpoint")
      ->check(CLI::ExistingFile);
  cmd->add_option("--extend", o.extend,
                  "With --resume: give the run's last phase N more generations (a complete "
                  "run is reopened and its champion selected again), bit-identical to a run "
                  "configured that long");
  cmd->add_option("--set", o.sets,
                  "Override a key: KEY=VALUE, e.g. sbb.omega=12 or phase.0.generations=5 "
                  "(repeatable)");
  cmd->add_option("--seed", o.seed, "Run seed (default: [run] seed)");
  cmd->add_option("--out", o.out,
                  "Run file path (HDF5; an existing one is refused unless --overwrite); "
                  "{name} and {seed} expand (default: [run] out)");
  cmd->add_option("--threads", o.threads,
                  "Evaluation threads, 0 = all cores (default: [run] threads)");
  cmd->add_option("--generations", o.generations,
                  "Cap every phase at N generations, for quick trials (default: no cap)");
  cmd->add_flag("-q,--quiet", o.quiet, "No configuration echo and no progress lines");
  cmd->add_flag("--overwrite", o.overwrite, "Replace the run file if it exists (default: refuse)");
  cmd->add_flag("--dry-run", o.dry_run, "Print the effective configuration as TOML and exit");
  return {cmd, [options](int& argc, char**& argv) {
            mpi::TrialRanks ranks(&argc, &argv);  // MPI only under mpirun or srun
            return run_command(*options, ranks);
          }};
}

}  // namespace cli
