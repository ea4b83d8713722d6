// experiments/cli/main.cpp: the `sbb` program: its options and the dispatch
// to its subcommands, each in its own file (cmd_<name>.cpp,
// experiments/cli/subcommands.h) that parses into an options struct,
// validates it and calls one function of the libraries. `sbb --help` and
// `sbb SUBCOMMAND --help` list every option with its default.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "experiments/cli/subcommands.h"
#include "experiments/cli/version.h"
#include "runfile/run_file.h"

namespace {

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
  // No HDF5 clean-up at exit (it crashes on a failed close); before any
  // other HDF5 call.
  runfile::skip_hdf5_exit_cleanup();
  CLI::App app{"sbb: hierarchical Symbiotic Bid-Based GP against engine physics.\n"
               "See README.md and docs/ for the experiments, file formats and examples."};
  app.set_version_flag("--version", std::string("sbb ") + sbb_version());
  app.set_help_all_flag("--help-all", "Print every subcommand with every option and its default");
  app.require_subcommand(1);
  app.get_formatter()->column_width(36);

  // In the order --help lists them.
  std::vector<cli::Subcommand> subcommands = {cli::add_run(app), cli::add_step(app)};
  for (cli::Subcommand& s : cli::add_world(app)) subcommands.push_back(std::move(s));
  for (auto add : {cli::add_evaluate, cli::add_replay, cli::add_export, cli::add_info,
                   cli::add_batch, cli::add_domains})
    subcommands.push_back(add(app));

  if (int code = parse_command_line(app, argc, argv); code >= 0) return code;
  try {
    for (cli::Subcommand& s : subcommands)
      if (*s.app) return s.run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "sbb: error: " << e.what() << "\n";
    // Every HDF5 handle has been closed by its owner by now, except one whose
    // close failed (a full disk). HDF5 1.10 leaves such a file half freed,
    // and an exit handler that calls H5close (libhdf5_cpp's did, which
    // H5dont_atexit does not stop; the program no longer links it) reads
    // it: a crash under ASan, a read of freed memory without. Leave without
    // the exit handlers then (stdout and stderr flushed first).
    if (runfile::hdf5_objects_open()) {
      std::cout.flush();
      std::cerr.flush();
      std::fflush(nullptr);
      std::_Exit(2);
    }
    return 2;
  }
  return 0;
}
