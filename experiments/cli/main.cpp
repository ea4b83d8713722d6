// experiments/cli/main.cpp: the `sbb` program. Each subcommand parses into an
// options struct, validates it and calls one function; everything else lives
// in the libraries. `sbb --help` and `sbb SUBCOMMAND --help` list every
// option with its default.
#include <CLI/CLI.hpp>
#include <H5Fpublic.h>
#include <H5public.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <unistd.h>

#include "experiments/cli/evaluate_points.h"
#include "experiments/cli/info.h"
#include "experiments/batch/command.h"
#include "baselines/run/baseline_file.h"
#include "baselines/run/commands.h"
#include "baselines/run/learner.h"
#include "experiments/cli/progress.h"
#include "experiments/cli/version.h"
#include "experiments/mpi/batch_transport.h"
#include "experiments/mpi/evaluation.h"
#include "experiments/runfile/commands.h"
#include "experiments/runfile/recorder.h"
#include "experiments/runfile/run_file.h"
#include "experiments/runfile/run_setup.h"
#include "physics/registry.h"
#include "sbb/config.h"
#include "sbb/estimate.h"
#include "sbb/run.h"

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
  bool overwrite = false;    // replace an existing run file
  std::string resume;        // a run file to continue
  std::optional<std::string> extend;  // with resume: more generations for the last phase
};

// A configured experiment: the document, its task and the learner's view.
struct Experiment {
  sbb::Config cfg;
  std::unique_ptr<sbb::Task> task;
  sbb::RunConfig rc;
};

// A TOML basic string holding `s`.
std::string toml_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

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
    throw std::runtime_error(path + " is a folder, not a run file: give --out a file path, "
                             "e.g. " + (std::filesystem::path(path) / "{name}-seed{seed}.h5").string());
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
    throw std::runtime_error("--resume continues a run as it was configured: to give its last "
                             "phase more generations, use --extend N");
  if (!o.config.empty() || !o.sets.empty() || o.seed || !o.out.empty())
    throw std::runtime_error("--resume continues a run exactly as it was configured: only "
                             "--threads, --quiet and --extend may be given with it");
  if (baselines::is_baseline_file(o.resume)) {
    if (o.extend)
      throw std::runtime_error(o.resume + ": --extend is for SBB run files (a baseline's run "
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
      throw std::runtime_error("--extend rewrites the run file, so it runs in one process: give "
                               "it without mpirun");
    const bool was_complete = file.info().complete;
    file.extend_last_phase(more);
    if (!o.quiet)
      std::cerr << "extending " << o.resume << ": its last phase now has "
                << file.info().schedule.back().generations << " generations (" << more
                << " more" << (was_complete ? "; the champion will be selected again" : "")
                << ")\n";
  }
  if (file.info().complete)
    throw std::runtime_error(o.resume + ": the run is complete; nothing to resume (to give its "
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
  else if (!o.quiet)
    std::cerr << "resuming " << o.resume << " after generation " << after << "\n";
  set_loader(learner);
  learner.set_evaluation_backend(ranks.backend(learner, &g_stop, o.quiet));
  return drive(learner, &file, o.quiet, 0.0);
}

int run_command(const RunOptions& o, mpi::TrialRanks& ranks) {
  if (!o.resume.empty()) return resume_command(o, ranks);
  if (o.extend) throw std::runtime_error("--extend N goes with --resume RUN.h5 (a run to extend)");
  if (o.config.empty()) throw std::runtime_error("sbb run needs --config FILE (or --resume RUN.h5)");
  sbb::Config cfg = sbb::Config::from_file(o.config);
  for (const std::string& s : o.sets) cfg.set(s);
  if (o.seed) cfg.set("run.seed", *o.seed, "--seed " + *o.seed);
  if (o.threads) cfg.set("run.threads", *o.threads, "--threads " + *o.threads);
  if (!o.out.empty()) cfg.set("run.out", toml_string(o.out), "--out " + o.out);
  // [learner] kind: the baselines (baselines/run/) run themselves.
  if (const std::string kind = baselines::learner_kind(cfg); kind != "sbb")
    return baselines::run_command(std::move(cfg), kind,
                                  {generation_cap(o.generations), o.quiet, o.dry_run, o.overwrite,
                                   o.config, sbb_version()},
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
      if (!o.overwrite)
        throw std::runtime_error(runfile::existing_run_file_error(out_path));
      runfile::remove_run_file(out_path);
    }
    std::filesystem::path parent = std::filesystem::path(out_path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
  }
  if (!o.quiet) {
    std::cout << "# effective configuration of " << o.config << "\n"
              << e.cfg.to_toml() << "\n\n";
    std::cout.flush();
  }
  // Levels to load must be there before the run file is made.
  for (size_t k = 0; k < e.rc.phases.size(); ++k) {
    const sbb::PhaseConfig& ph = e.rc.phases[k];
    if (ph.level != sbb::PhaseConfig::LevelAction::load) continue;
    if (!std::filesystem::exists(ph.load_from))
      throw std::runtime_error("phase " + std::to_string(k + 1) + " loads levels from a run file "
                               "that is not there: " + tried_paths(ph.load_from, o.config));
    runfile::load_levels(ph.load_from, ph.load_levels, *e.task, e.rc.params.registers);
  }
  if (!out_path.empty())
    file.emplace(runfile::RunFile::create(out_path, e.cfg.to_toml(), e.rc, *e.task, sbb_version()));
  sbb::Learner learner(*e.task, e.rc);
  set_loader(learner);
  learner.set_evaluation_backend(ranks.backend(learner, &g_stop, o.quiet));
  return drive(learner, file ? &*file : nullptr, o.quiet, 0.0);
}

// --- sbb evaluate / replay / export ----------------------------------------------

// --- sbb step ----------------------------------------------------------------

struct StepCommandOptions {
  std::string world;
  std::string domain;  // "" = guess from the world file
  std::string plant;
  std::string start;
  std::string actions = "-";
};

std::vector<double> parse_numbers(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  for (std::string item; std::getline(ss, item, ',');) {
    try {
      size_t used = 0;
      out.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::runtime_error(what + ": expected comma-separated numbers, got \"" + text + "\"");
    }
  }
  return out;
}

// The actions of `path` ("-" = stdin), one a line, into `s` with the line
// of each (for errors).
void read_actions(const std::string& path, physics::StepOptions& s) {
  std::ifstream file;
  std::istream* in = &std::cin;
  if (path != "-") {
    file.open(path);
    if (!file) throw std::runtime_error(path + ": cannot open the actions file");
    in = &file;
  }
  const std::string name = path == "-" ? "<stdin>" : path;
  s.actions_name = name;
  std::string line;
  for (int n = 1; std::getline(*in, line); ++n) {
    auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    auto last = line.find_last_not_of(" \t\r");
    std::string tok = line.substr(first, last - first + 1);
    try {
      size_t used = 0;
      int a = std::stoi(tok, &used);
      if (used != tok.size()) throw std::invalid_argument(tok);
      s.actions.push_back(a);
      s.action_lines.push_back(n);
    } catch (const std::exception&) {
      throw std::runtime_error(name + ":" + std::to_string(n) +
                               ": expected one integer action a line, got \"" + tok + "\"");
    }
  }
}

const physics::Domain& domain_for(const std::string& world, const std::string& domain) {
  return domain.empty() ? physics::domain_for_world(world) : physics::find_domain(domain);
}

int step_command(const StepCommandOptions& o) {
  const physics::Domain& d = domain_for(o.world, o.domain);
  physics::StepOptions s;
  s.world = o.world;
  s.plant = o.plant;
  s.start = parse_numbers(o.start, "--start");
  read_actions(o.actions, s);
  d.step(s, std::cout, std::cerr);
  return 0;
}

// --- sbb world ---------------------------------------------------------------

struct WorldOptions {
  std::string file;
  std::string domain;
  std::string out;
};

int world_check_command(const WorldOptions& o) {
  domain_for(o.file, o.domain).check_world(o.file, std::cout, std::cerr);
  return 0;
}

int world_draw_command(const WorldOptions& o) {
  domain_for(o.file, o.domain).draw_world(o.file, o.out, nullptr);
  std::cout << "wrote " << o.out << "\n";
  return 0;
}

int domains_command() {
  for (const physics::Domain& d : physics::domains())
    std::cout << d.name << "\t" << d.summary << "\n";
  return 0;
}

// Parses the command line. Returns -1 to go on, else the exit code: 0 for
// --help and --version, 2 for a usage error, said as every error is
// ("sbb: error: ...", with where to read more).
int parse_command_line(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  // An unknown first word: CLI11 would say "A subcommand is required".
  if (argc > 1 && argv[1][0] != '-' &&
      std::find(names.begin(), names.end(), std::string(argv[1])) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    std::cerr << "sbb: error: unknown subcommand \"" << argv[1] << "\" (expected one of: " << list
              << "; see sbb --help)\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForAllHelp& e) {
    // CLI11 lists one level of subcommands: the options of `world check`
    // and `world draw` follow, so that --help-all is every option.
    app.exit(e);
    for (const CLI::App* sub : app.get_subcommands({}))
      for (const CLI::App* nested : sub->get_subcommands({}))
        std::cout << "\n" << sub->get_name() << " " << nested->get_name() << "\n"
                  << nested->help("", CLI::AppFormatMode::Sub);
    return 0;
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // The deepest subcommand given, for "see sbb SUB --help".
    std::string where = "sbb";
    for (const CLI::App* a = &app;;) {
      const std::vector<CLI::App*> given = a->get_subcommands();
      if (given.empty()) break;
      a = given.front();
      where += " " + a->get_name();
    }
    std::cerr << "sbb: error: " << e.what() << " (see " << where << " --help)\n";
    return 2;
  }
  return -1;
}

}  // namespace

int main(int argc, char** argv) {
  // A file grown past RLIMIT_FSIZE (or a quota) must fail its write with
  // EFBIG and reach the run file's error path ("RUN.h5: ..."), not kill the
  // program with SIGXFSZ and no message (docs/reliability.md, "Full disk").
  std::signal(SIGXFSZ, SIG_IGN);
  // HDF5 1.10's exit handler crashes (SIGSEGV) on a file whose close failed
  // (a full disk): every handle is closed by its owner before exit anyway,
  // so the library's own clean-up at exit is skipped. Must precede any
  // other HDF5 call.
  H5dont_atexit();
  CLI::App app{"sbb: hierarchical Symbiotic Bid-Based GP against engine physics.\n"
               "See README.md and docs/ for the experiments, file formats and examples."};
  app.set_version_flag("--version", std::string("sbb ") + sbb_version());
  app.set_help_all_flag("--help-all", "Print every subcommand with every option and its default");
  app.require_subcommand(1);
  app.get_formatter()->column_width(36);

  // sbb run
  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand(
      "run", "Run one trial of an experiment: evolve, pick the champion on the validation set, "
             "test it, print the test count.");
  run_cmd->add_option("-c,--config", run.config, "Experiment TOML file (experiments/*/)")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--resume", run.resume,
                      "Continue an interrupted run from its run file's last checkpoint")
      ->check(CLI::ExistingFile);
  run_cmd->add_option("--extend", run.extend,
                      "With --resume: give the run's last phase N more generations (a complete "
                      "run is reopened and its champion selected again), bit-identical to a run "
                      "configured that long");
  run_cmd->add_option("--set", run.sets,
                      "Override a key: KEY=VALUE, e.g. sbb.omega=12 or phase.0.generations=5 "
                      "(repeatable)");
  run_cmd->add_option("--seed", run.seed, "Run seed (default: [run] seed)");
  run_cmd->add_option("--out", run.out,
                      "Run file path (HDF5; an existing one is refused unless --overwrite); "
                      "{name} and {seed} expand (default: [run] out)");
  run_cmd->add_option("--threads", run.threads,
                      "Evaluation threads, 0 = all cores (default: [run] threads)");
  run_cmd->add_option("--generations", run.generations,
                      "Cap every phase at N generations, for quick trials (default: no cap)");
  run_cmd->add_flag("-q,--quiet", run.quiet, "No configuration echo and no progress lines");
  run_cmd->add_flag("--overwrite", run.overwrite,
                    "Replace the run file if it exists (default: refuse)");
  run_cmd->add_flag("--dry-run", run.dry_run,
                    "Print the effective configuration as TOML and exit");

  // sbb step
  StepCommandOptions step;
  CLI::App* step_cmd = app.add_subcommand(
      "step", "Play atomic actions from a start on a world and print the episode as CSV");
  step_cmd->add_option("-w,--world", step.world, "World file")->required()->check(CLI::ExistingFile);
  step_cmd->add_option("--domain", step.domain, "Domain (default: from the world file)");
  step_cmd->add_option("--plant", step.plant, "Plant (default: the domain's default)");
  step_cmd->add_option("--start", step.start, "Start values, comma-separated (domain-defined)")
      ->required();
  step_cmd->add_option("--actions", step.actions, "Actions file, one integer a line, - = stdin")
      ->capture_default_str();

  // sbb world check|draw
  CLI::App* world_cmd = app.add_subcommand("world", "Check or draw a world file");
  world_cmd->require_subcommand(1);
  WorldOptions wcheck, wdraw;
  CLI::App* check_cmd = world_cmd->add_subcommand("check", "Validate a world file and summarise it");
  check_cmd->add_option("file", wcheck.file, "World file")->required()->check(CLI::ExistingFile);
  check_cmd->add_option("--domain", wcheck.domain, "Domain (default: from the world file)");
  CLI::App* draw_cmd = world_cmd->add_subcommand("draw", "Draw a world file to PNG or SVG");
  draw_cmd->add_option("file", wdraw.file, "World file")->required()->check(CLI::ExistingFile);
  draw_cmd->add_option("-o,--out", wdraw.out, "Output image, .png or .svg")->required();
  draw_cmd->add_option("--domain", wdraw.domain, "Domain (default: from the world file)");

  // sbb evaluate
  runfile::EvaluateOptions eval;
  CLI::App* eval_cmd = app.add_subcommand(
      "evaluate", "Run a stored host (default: the champion) again on the run's validation or "
                  "test set, on N fresh starts (--points N --seed S) or on your own points "
                  "(--points FILE.csv); print one CSV row per point and a summary");
  eval_cmd->add_option("run_file", eval.run_file, "Run file (.h5)")->required()->check(CLI::ExistingFile);
  // Integer options are kept as typed and checked by their rule
  // (parse_integer_option), as `sbb run`'s shorthands are.
  std::optional<std::string> eval_host, eval_seed_text, eval_threads;
  eval_cmd->add_option("--host", eval_host, "Host id (default: the champion)");
  eval_cmd->add_option("--points", eval.points,
                       "validation or test (the run's sets), N (N fresh valid starts drawn "
                       "from --seed) or FILE.csv (a header naming the point's values, one "
                       "point a line)")
      ->capture_default_str();
  std::string eval_start;
  eval_cmd->add_option("--start", eval_start,
                       "Evaluate from this one start instead: the point's values, comma-separated "
                       "(pinball x,y[,exit_x,exit_y]: the exit defaults to the maze's; truck "
                       "x,y,theta_c,theta_s)");
  eval_cmd->add_option("--draw", eval.draw,
                       "Also draw on the world (OUT.png or OUT.svg): with --start, the host's "
                       "path coloured by the decision in use; else a map of the points, each "
                       "solved or not");
  eval_cmd->add_option("--seed", eval_seed_text,
                       "Seed of the fresh points of --points N, 0 or more (default: 1)");
  eval_cmd->add_option("--threads", eval_threads,
                       "Threads, 0 = all cores, at most " + std::to_string(sbb::kMaxThreads) +
                           " (default: 0)");
  eval_cmd->add_option("--plant", eval.target.plant,
                       "Evaluate under this plant of the run's domain instead of its own "
                       "(pinball: box2d, reference; truck: kinematic, dynamic)");
  eval_cmd->add_option("--world", eval.target.world,
                       "Evaluate on this world file of the run's domain instead of the logged "
                       "one; the run's set keeps only the points that are valid starts there");
  eval_cmd->add_flag("--json", eval.json,
                     "Print the results as one JSON object instead of CSV rows");
  eval_cmd->footer(
      "Transfer between plants and worlds (docs/analyses.md, \"Transfer\"): the run is rebuilt "
      "from its file with [domain] plant or world replaced, as --set would, so the domain's "
      "rules check them. The output names the plant and world the run was evolved on and "
      "those it was evaluated on. Examples:\n"
      "  sbb evaluate run.h5 --plant box2d\n"
      "  sbb evaluate run.h5 --world data/worlds/pinball_simple.maze --points 100\n"
      "  sbb evaluate run.h5 --plant reference --points test --json\n"
      "The champion from a start of your own, drawn:\n"
      "  sbb evaluate run.h5 --start 0.06,0.95 --draw path.png\n"
      "Where the champion generalises, a map of the test starts:\n"
      "  sbb evaluate run.h5 --points test --draw map.png");

  // sbb replay
  runfile::ReplayOptions replay;
  CLI::App* replay_cmd = app.add_subcommand(
      "replay", "Re-simulate a logged episode and check that every logged state is reproduced");
  replay_cmd->add_option("run_file", replay.run_file, "Run file (.h5)")->required()->check(CLI::ExistingFile);
  replay_cmd->add_option("--episode", replay.episode, "Episode index in the log, 0-based")
      ->capture_default_str();
  replay_cmd->add_flag("--policy", replay.policy,
                       "Re-run the logged host instead of the logged actions");
  replay_cmd->add_option("--draw", replay.draw,
                         "Also draw the world and the trajectory coloured by meta action "
                         "(OUT.png or OUT.svg)");
  replay_cmd->add_option("--video", replay.video,
                         "Also write the episode as a video, a frame per state with the step, the "
                         "action and the bids (OUT.mp4 or OUT.gif; needs ffmpeg)");
  replay_cmd->add_option("--fps", replay.fps, "Frames a second of --video")->capture_default_str();

  // sbb export
  runfile::ExportOptions exp;
  bool minari = false;
  CLI::App* export_cmd = app.add_subcommand("export", "Export a run's logged episodes");
  export_cmd->add_flag("--minari", minari, "Farama Minari's dataset layout (required: the one "
                                           "format so far)");
  export_cmd->add_option("run_file", exp.run_file, "Run file (.h5)")->required()->check(CLI::ExistingFile);
  export_cmd->add_option("dir", exp.dir, "Output folder (must not exist)")->required();
  export_cmd->add_option("--episodes", exp.episodes, "Which episodes")
      ->check(CLI::IsMember({"all", "training", "test"}))->capture_default_str();

  // sbb info
  std::string info_file;
  CLI::App* info_cmd = app.add_subcommand(
      "info", "Summarise a run file on one screen: experiment, phases, progress, champion, "
              "what is logged, size");
  info_cmd->add_option("run_file", info_file, "Run file (.h5)")->required()->check(CLI::ExistingFile);
  // sbb batch (experiments/batch/command.h)
  batch::BatchCli batch_cli;
  CLI::App* batch_cmd = batch::add_subcommand(app, batch_cli);

  // sbb domains
  CLI::App* domains_cmd = app.add_subcommand("domains", "List the registered task domains");

  if (int code = parse_command_line(app, argc, argv); code >= 0) return code;
  try {
    uint64_t eval_seed = 1;
    if (*eval_cmd) {
      if (eval_host)
        eval.host_id = sbb::parse_integer_option("--host " + *eval_host, *eval_host, 0, INT64_MAX);
      if (eval_seed_text)
        eval_seed = static_cast<uint64_t>(sbb::parse_integer_option(
            "--seed " + *eval_seed_text, *eval_seed_text, 0, INT64_MAX));  // the rule of run.seed
      if (eval_threads)
        eval.threads = static_cast<int>(sbb::parse_integer_option(
            "--threads " + *eval_threads, *eval_threads, 0, sbb::kMaxThreads));  // run.threads'
    }
    if (*run_cmd) {
      mpi::TrialRanks ranks(&argc, &argv);  // MPI only under mpirun or srun
      return run_command(run, ranks);
    }
    if (*batch_cmd) return mpi::batch_subcommand(batch_cli, argc, argv);
    if (*step_cmd) return step_command(step);
    if (*check_cmd) return world_check_command(wcheck);
    if (*draw_cmd) return world_draw_command(wdraw);
    if (*domains_cmd) return domains_command();
    if (*info_cmd && baselines::is_baseline_file(info_file))
      return baselines::info_command(info_file, std::cout);
    if (*info_cmd) return cli::info_command(info_file, std::cout);
    if (*eval_cmd && baselines::is_baseline_file(eval.run_file) &&
        (!eval.target.empty() || eval.json || !eval_start.empty() || !eval.draw.empty()))
      throw std::runtime_error(eval.run_file + ": --plant, --world, --json, --start and --draw "
                               "are for SBB run files; a baseline learner's file is evaluated on "
                               "its own plant and world");
    if (*eval_cmd && baselines::is_baseline_file(eval.run_file))
      return baselines::evaluate_command(
          eval.run_file, eval.points, eval.threads,
          cli::custom_points(eval.points) ? cli::point_source(eval.points, eval_seed)
                                          : baselines::PointSource{},
          std::cout, std::cerr);
    if (*eval_cmd && !eval_start.empty()) {
      if (eval.points != "test")
        throw std::runtime_error("--start " + eval_start + " is the one point evaluated: give it "
                                 "without --points");
      return runfile::evaluate_command(eval, std::cout, std::cerr,
                                       cli::start_point_source(eval_start));
    }
    if (*eval_cmd)
      return cli::custom_points(eval.points)
                 ? cli::evaluate_points_command(eval, eval_seed, std::cout, std::cerr)
                 : runfile::evaluate_command(eval, std::cout, std::cerr);
    if (*replay_cmd && baselines::is_baseline_file(replay.run_file) && !replay.video.empty())
      throw std::runtime_error("--video: " + replay.run_file + " is a baseline learner's run file; "
                               "--video draws SBB's episodes (use --draw)");
    if (*replay_cmd && baselines::is_baseline_file(replay.run_file))
      return baselines::replay_command(replay.run_file, replay.episode, replay.draw, std::cout,
                                       std::cerr);
    if (*replay_cmd) return runfile::replay_command(replay, std::cout, std::cerr);
    if (*export_cmd && baselines::is_baseline_file(exp.run_file))
      throw std::runtime_error(exp.run_file + ": a baseline learner's run file; sbb export "
                               "--minari exports SBB's (read a baseline's test episodes from its "
                               "/episodes and /steps, docs/baselines.md)");
    if (*export_cmd && !minari)
      throw std::runtime_error("sbb export needs --minari, the one export format so far: sbb "
                               "export --minari " + exp.run_file + " " + exp.dir);
    if (*export_cmd) return runfile::export_minari_command(exp, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "sbb: error: " << e.what() << "\n";
    // Every HDF5 handle has been closed by its owner by now, except one whose
    // close failed (a full disk). HDF5 1.10 leaves such a file half freed, and
    // the C++ library's exit handler (H5::H5Library::termH5cpp, which
    // H5dont_atexit does not stop) calls H5close, which reads it: a crash
    // under ASan, a read of freed memory without. Leave without the exit
    // handlers then (stdout and stderr flushed first).
    if (H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) > 0) {
      std::cout.flush();
      std::cerr.flush();
      std::fflush(nullptr);
      std::_Exit(2);
    }
    return 2;
  }
  return 0;
}
