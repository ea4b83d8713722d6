// experiments/cli/cmd_export.cpp: `sbb export --minari RUN.h5 DIR`: a run's
// logged episodes in Farama Minari's layout (runfile/minari.h).
#include <iostream>
#include <memory>
#include <stdexcept>

#include "experiments/cli/commands.h"
#include "experiments/cli/subcommands.h"
#include "runfile/baseline_file.h"

namespace cli {

namespace {

struct ExportCli {
  runfile::ExportOptions export_options;
  bool minari = false;  // --minari, the one format so far
};

int export_episodes(const ExportCli& o) {
  const runfile::ExportOptions& e = o.export_options;
  if (baselines::is_baseline_file(e.run_file))
    throw std::runtime_error(e.run_file +
                             ": a baseline learner's run file; sbb export "
                             "--minari exports SBB's (read a baseline's test episodes from its "
                             "/episodes and /steps, docs/baselines.md)");
  if (!o.minari)
    throw std::runtime_error(
        "sbb export needs --minari, the one export format so far: sbb "
        "export --minari " +
        e.run_file + " " + e.dir);
  return runfile::export_minari_command(e, std::cout, std::cerr);
}

}  // namespace

Subcommand add_export(CLI::App& app) {
  auto options = std::make_shared<ExportCli>();
  ExportCli& o = *options;
  CLI::App* cmd = app.add_subcommand("export", "Export a run's logged episodes");
  cmd->add_flag("--minari", o.minari,
                "Farama Minari's dataset layout (required: the one "
                "format so far)");
  cmd->add_option("run_file", o.export_options.run_file, "Run file (.h5)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("dir", o.export_options.dir, "Output folder (must not exist)")->required();
  cmd->add_option("--episodes", o.export_options.episodes, "Which episodes")
      ->check(CLI::IsMember({"all", "training", "test"}))
      ->capture_default_str();
  return {cmd, [options](int&, char**&) { return export_episodes(*options); }};
}

}  // namespace cli
