// baselines/run/commands.h: `sbb run`, `sbb evaluate` and `sbb replay` for
// the baseline learners. The CLI (experiments/cli/main.cpp) calls these
// when [learner] kind is not "sbb", or when the run file is a baseline's
// (is_baseline_file); everything else is as for SBB. Exit codes as
// experiments/cli/commands.h: 0 done (and reproduced), 1 ran but did not
// reproduce what the file holds, 2 error.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <functional>
#include <string>

#include "baselines/policy.h"
#include "base/config.h"
#include "sbb/run.h"

namespace baselines {

struct RunCommandOptions {
  int64_t generation_cap = -1;  // sbb run --generations (tree GP only)
  bool quiet = false;
  bool dry_run = false;
  bool overwrite = false;
  std::string config_name;      // for the configuration echo
  std::string version;          // program version, for the run file
};

// Trains the learner `kind` configured by `cfg` (overrides already applied),
// writes the run file ([run] out: at the start, at every checkpoint, at the
// end) and prints the summary. `remove_existing`
// is the CLI's --overwrite (it refuses a file in use).
int run_command(sbb::Config cfg, const std::string& kind, const RunCommandOptions& options,
                void (*remove_existing)(const std::string& path), std::ostream& out,
                std::ostream& err);

struct ResumeOptions {
  int threads = -1;             // sbb run --threads (-1: as stored)
  bool quiet = false;
  std::string version;          // program version, for the run file
};

// `sbb run --resume PATH` of a baseline run: continues the interrupted run
// from its latest checkpoint (from the start if it has none) and ends with
// the same run file an uninterrupted run writes (but for `seconds`).
int resume_command(const std::string& path, const ResumeOptions& options, std::ostream& out,
                   std::ostream& err);

// The points of `sbb evaluate --points N|FILE.csv`, made from the rebuilt
// task, with what they are said in `what` (cli::point_source makes them;
// the same type as runfile::PointSource).
using PointSource = std::function<std::vector<sbb::Point>(const sbb::Task&, std::string& what)>;

// Plays the stored champion again on the run's validation or test set,
// prints one CSV row per point and a summary, and checks the results
// against the stored ones. With `custom`, on its points instead (a '#'
// line says which), with nothing stored to compare.
int evaluate_command(const std::string& run_file, const std::string& points, int threads,
                     const PointSource& custom,
                     std::ostream& out, std::ostream& err);

// Plays the champion again from logged test episode `episode` (a row of
// /episodes) and checks every step, the final state and the outcome against
// the log bit for bit; with `draw`, draws the world and the
// trajectory (labelled by atomic action, or "steering" for a continuous one).
int replay_command(const std::string& run_file, int64_t episode, const std::string& draw,
                   std::ostream& out, std::ostream& err);

// `sbb info RUN.h5` of a baseline run file: what ran, how far it got (the
// checkpoint), the champion's results, what is logged.
int info_command(const std::string& run_file, std::ostream& out);

// --- for `sbb batch` (experiments/batch) -----------------------------------

// Reads [run] and [evaluation] of a baseline configuration of learner `kind`
// and writes its learner table's defaults back, as `sbb run` does before it
// writes the effective configuration. Throws sbb::ConfigError.
sbb::RunConfig read_run_config(sbb::Config& cfg, const std::string& kind, const sbb::Task& task,
                               int64_t generation_cap);

}  // namespace baselines
