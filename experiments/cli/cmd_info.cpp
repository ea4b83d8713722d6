// experiments/cli/cmd_info.cpp: `sbb info RUN.h5`: a run file on one screen
// (experiments/cli/info.h, either kind of run file).
#include <iostream>
#include <memory>
#include <string>

#include "experiments/cli/info.h"
#include "experiments/cli/subcommands.h"

namespace cli {

Subcommand add_info(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "info",
      "Summarise a run file on one screen: experiment, phases, progress, champion, "
      "what is logged, size");
  cmd->add_option("run_file", *file, "Run file (.h5)")->required()->check(CLI::ExistingFile);
  return {cmd, [file](int&, char**&) { return info_command(*file, std::cout); }};
}

}  // namespace cli
