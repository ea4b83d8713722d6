// experiments/cli/cmd_evaluate.cpp: `sbb evaluate RUN.h5`: a stored host
// (default: the champion) run again on the run's validation or test set,
// on fresh starts, on points of a CSV file or from one start; for SBB's run
// files (experiments/cli/commands.h) and the baselines' (baselines/run/).
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "baselines/run/commands.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/evaluate_points.h"
#include "experiments/cli/subcommands.h"
#include "runfile/baseline_file.h"
#include "base/config.h"
#include "sbb/evaluate.h"
#include "sbb/run.h"

namespace cli {

namespace {

// The options as parsed: integers kept as typed and checked by their rule
// (sbb::parse_integer_option), as `sbb run`'s shorthands are.
struct EvaluateCli {
  runfile::EvaluateOptions eval;
  std::optional<std::string> host, seed, threads;
  std::string start;
};

// A baseline learner's run file: evaluated on its own plant and world.
int evaluate_baseline(const EvaluateCli& o, uint64_t seed) {
  const runfile::EvaluateOptions& e = o.eval;
  if (!e.target.empty() || e.json || !o.start.empty() || !e.draw.empty() || !e.log.empty())
    throw std::runtime_error(e.run_file +
                             ": --plant, --world, --json, --start, --draw and --log "
                             "are for SBB run files; a baseline learner's file is evaluated on "
                             "its own plant and world");
  return baselines::evaluate_command(
      e.run_file, e.points, e.threads,
      custom_points(e.points) ? point_source(e.points, seed) : baselines::PointSource{}, std::cout,
      std::cerr);
}

int evaluate(EvaluateCli& o) {
  runfile::EvaluateOptions& e = o.eval;
  uint64_t seed = 1;
  if (o.host) e.host_id = sbb::parse_integer_option("--host " + *o.host, *o.host, 0, INT64_MAX);
  if (o.seed)
    seed = static_cast<uint64_t>(sbb::parse_integer_option("--seed " + *o.seed, *o.seed, 0,
                                                           INT64_MAX));  // the rule of run.seed
  if (o.threads)
    e.threads = static_cast<int>(sbb::parse_integer_option("--threads " + *o.threads, *o.threads, 0,
                                                           sbb::kMaxThreads));  // run.threads'
  if (baselines::is_baseline_file(e.run_file)) return evaluate_baseline(o, seed);
  if (!e.log.empty() && o.start.empty())
    throw std::runtime_error("--log " + e.log + " adds the episode from one start to a log: "
                             "give it with --start");
  if (!o.start.empty()) {
    if (e.points != "test")
      throw std::runtime_error("--start " + o.start +
                               " is the one point evaluated: give it "
                               "without --points");
    return runfile::evaluate_command(e, std::cout, std::cerr, start_point_source(o.start));
  }
  return custom_points(e.points) ? evaluate_points_command(e, seed, std::cout, std::cerr)
                                 : runfile::evaluate_command(e, std::cout, std::cerr);
}

}  // namespace

Subcommand add_evaluate(CLI::App& app) {
  auto options = std::make_shared<EvaluateCli>();
  EvaluateCli& o = *options;
  CLI::App* cmd = app.add_subcommand(
      "evaluate",
      "Run a stored host (default: the champion) again on the run's validation or "
      "test set, on N fresh starts (--points N --seed S) or on your own points "
      "(--points FILE.csv); print one CSV row per point and a summary");
  cmd->add_option("run_file", o.eval.run_file, "Run file (.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--host", o.host, "Host id (default: the champion)");
  cmd->add_option("--points", o.eval.points,
                  "validation or test (the run's sets), N (N fresh valid starts drawn "
                  "from --seed) or FILE.csv (a header naming the point's values, one "
                  "point a line)")
      ->capture_default_str();
  cmd->add_option("--start", o.start,
                  "Evaluate from this one start instead: the point's values, comma-separated "
                  "(pinball x,y[,exit_x,exit_y]: the exit defaults to the maze's; truck "
                  "x,y,theta_c,theta_s)");
  cmd->add_option("--draw", o.eval.draw,
                  "Also draw on the world (OUT.png or OUT.svg): with --start, the host's "
                  "path coloured by the decision in use; else a map of the points, each "
                  "solved or not");
  cmd->add_option("--log", o.eval.log,
                  "With --start, also add the episode (every step, its decisions and bids) "
                  "to this HDF5 episode log, made if it does not exist, so that episodes from "
                  "several starts can be read together (h5py; docs/hdf5-layout.md)");
  cmd->add_option("--seed", o.seed,
                  "Seed of the fresh points of --points N, 0 or more (default: 1)");
  cmd->add_option(
      "--threads", o.threads,
      "Threads, 0 = all cores, at most " + std::to_string(sbb::kMaxThreads) + " (default: 0)");
  cmd->add_option("--plant", o.eval.target.plant,
                  "Evaluate under this plant of the run's domain instead of its own "
                  "(pinball: box2d, reference; truck: kinematic, dynamic)");
  cmd->add_option("--world", o.eval.target.world,
                  "Evaluate on this world file of the run's domain instead of the logged "
                  "one; the run's set keeps only the points that are valid starts there");
  cmd->add_flag("--json", o.eval.json, "Print the results as one JSON object instead of CSV rows");
  cmd->footer(
      "Transfer between plants and worlds (docs/analyses.md, \"Transfer\"): the run is rebuilt "
      "from its file with [domain] plant or world replaced, as --set would, so the domain's "
      "rules check them. The output names the plant and world the run was evolved on and "
      "those it was evaluated on. Examples:\n"
      "  sbb evaluate run.h5 --plant box2d\n"
      "  sbb evaluate run.h5 --world data/worlds/pinball_simple.maze --points 100\n"
      "  sbb evaluate run.h5 --plant reference --points test --json\n"
      "The champion from a start of your own, drawn:\n"
      "  sbb evaluate run.h5 --start 0.06,0.95 --draw path.png --log chosen.h5\n"
      "Where the champion generalises, a map of the test starts:\n"
      "  sbb evaluate run.h5 --points test --draw map.png");
  return {cmd, [options](int&, char**&) { return evaluate(*options); }};
}

}  // namespace cli
