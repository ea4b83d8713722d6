// experiments/cli/subcommands.h: the subcommands of `sbb`, one file each
// (cmd_<name>.cpp). Each adds itself to the program's CLI11 app with its
// options (held by the returned run function) and says how it runs; main.cpp
// parses the command line and runs the one given.
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace physics {
struct Domain;
}

namespace cli {

struct Subcommand {
  CLI::App* app = nullptr;  // given on the command line if *app
  // Runs it once the command line is parsed; returns the exit code. Throws
  // on refused input (main prints "sbb: error: ..." and exits 2). `argc`
  // and `argv` are the program's (MPI may take its own arguments from them).
  std::function<int(int& argc, char**& argv)> run;
};

Subcommand add_run(CLI::App& app);                 // cmd_run.cpp
Subcommand add_step(CLI::App& app);                // cmd_step.cpp
std::vector<Subcommand> add_world(CLI::App& app);  // cmd_world.cpp: world check, world draw
Subcommand add_evaluate(CLI::App& app);            // cmd_evaluate.cpp
Subcommand add_replay(CLI::App& app);              // cmd_replay.cpp
Subcommand add_export(CLI::App& app);              // cmd_export.cpp
Subcommand add_info(CLI::App& app);                // cmd_info.cpp
Subcommand add_batch(CLI::App& app);               // cmd_batch.cpp
Subcommand add_domains(CLI::App& app);             // cmd_domains.cpp

// The domain of a world file for `sbb step` and `sbb world`: `domain` if
// given (--domain), else the one `world`'s file name says (cmd_world.cpp).
const physics::Domain& domain_for(const std::string& world, const std::string& domain);

}  // namespace cli
