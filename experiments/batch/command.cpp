// experiments/batch/command.cpp: `sbb batch`'s options and dispatch.
#include "experiments/batch/command.h"

#include <unistd.h>

#include <climits>
#include <iostream>
#include <stdexcept>

namespace batch {

CLI::App* add_subcommand(CLI::App& app, BatchCli& cli) {
  BatchOptions& o = cli.options;
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Run every (config, seed) pair as a trial (`sbb run`), N at a time, into DIR with a "
      "manifest (DIR/batch.toml); the same command again continues the batch. Under "
      "`mpirun -np N` the trials spread over the ranks.");
  cmd->add_option("-c,--config", o.configs, "Experiment TOML file (repeatable)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--seeds", o.seeds, "Seed list: 5, 1-60, 1,3,9 or a mix (1-3,7)");
  cmd->add_option("--dir", o.dir, "Folder of the batch: run files, logs/, batch.toml");
  cmd->add_option("--jobs", o.jobs,
                  "Trials at once (per rank under MPI) (default: one per core, " +
                      std::to_string(default_jobs()) + " here)");
  cmd->add_option("--threads", o.threads,
                  "Threads per trial (default: cores / jobs, at least 1)");
  cmd->add_option("--set", o.sets, "Override a key of every config: KEY=VALUE (repeatable)");
  cmd->add_option("--generations", o.generations,
                  "Cap every phase at N generations (default: no cap)");
  cmd->add_flag("--dry-run", o.dry_run, "Check the batch and print what each trial would do");
  cmd->add_flag("-q,--quiet", o.quiet, "No progress line, only the final table");
  cmd->add_option("--status", cli.status_dir, "Print the manifest of the batch in DIR as a table");
  cmd->add_flag("--json", cli.json, "With --status: print it as JSON");
  return cmd;
}

namespace {

std::string self_program() {
  char buf[PATH_MAX + 1];
  ssize_t n = ::readlink("/proc/self/exe", buf, PATH_MAX);
  if (n <= 0) throw std::runtime_error("cannot find the sbb program (/proc/self/exe)");
  return std::string(buf, static_cast<size_t>(n));
}

}  // namespace

int run_subcommand(BatchCli& cli, int argc, char** argv, Transport* transport) {
  if (transport && transport->rank() > 0) return batch_worker(*transport, cli.options.jobs, std::cerr);
  if (!cli.status_dir.empty()) {
    if (!cli.options.configs.empty() || !cli.options.seeds.empty() || !cli.options.dir.empty())
      throw std::runtime_error("--status DIR prints a batch; give it alone (with --json)");
    return status_command(cli.status_dir, cli.json, std::cout);
  }
  if (cli.json) throw std::runtime_error("--json goes with --status DIR");
  if (cli.options.seeds.empty()) throw std::runtime_error("sbb batch needs --seeds (e.g. 1-60)");
  BatchOptions o = cli.options;
  o.program = self_program();
  o.command.clear();
  for (int i = 0; i < argc; ++i) o.command += (i ? " " : "") + std::string(argv[i]);
  return batch_command(o, transport, std::cout, std::cerr);
}

}  // namespace batch
