// tests/runfile/runfile_worker.cpp: a child process for the
// SIGKILL test: `runfile_worker CONFIG.toml RUN.h5` runs the experiment into
// RUN.h5, resuming it if the file exists (as `sbb run --resume` would), and
// exits 0 when the run is complete.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "tests/support/run_support.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: runfile_worker CONFIG.toml RUN.h5\n";
    return 2;
  }
  try {
    const std::string run = argv[2];
    if (std::filesystem::exists(run)) {
      if (runfile::RunFile::open(run).info().complete) return 0;
      runfile::testing::resume_recorded(run);
    } else {
      std::ifstream in(argv[1]);
      std::stringstream text;
      text << in.rdbuf();
      runfile::testing::Experiment e(text.str());
      runfile::testing::run_recorded(e, run);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "runfile_worker: " << e.what() << "\n";
    return 1;
  }
}
