// experiments/batch/command.h: the `sbb batch` subcommand's options on the
// command line (CLI11), kept here so that experiments/cli/main.cpp only
// registers it and calls it.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "experiments/batch/batch.h"

namespace batch {

struct BatchCli {
  BatchOptions options;
  std::string status_dir;  // --status DIR
  bool json = false;       // --json (with --status)
};

// Adds `sbb batch` to `app`, its options filling `cli`.
CLI::App* add_subcommand(CLI::App& app, BatchCli& cli);

// Runs the parsed subcommand (`argv` is the program's, for the manifest),
// as rank 0 or a worker when `transport` is an MPI job of more than one
// rank. Returns the exit code; throws std::runtime_error on refused input.
int run_subcommand(BatchCli& cli, int argc, char** argv, Transport* transport);

}  // namespace batch
