// runfile/summary.h: what a run file says about its trial, read the same way
// whichever learner wrote it: SBB's run files (run_file.h) and the
// baselines' (baseline_file.h). `sbb batch` plans and checks its trials from
// it; `sbb info` prints the whole of either kind (experiments/cli/info.h).
#pragma once

#include <cstdint>
#include <string>

namespace runfile {

// The champion's results on one evaluation set.
struct SetSummary {
  int solved = 0;
  int points = 0;  // 0: not evaluated (tree GP has no validation set)
  double mean_G = 0.0;
};

struct RunSummary {
  std::string learner;      // "sbb", or the baseline's: "sarsa", "treegp"
  std::string run_name;     // [run] name
  std::string domain;
  uint64_t seed = 0;        // [run] seed
  std::string config_toml;  // the effective configuration
  bool complete = false;    // the run finished and its champion is stored
  // Training done: SBB's generations (at the latest checkpoint, 0 if none,
  // while incomplete), a baseline's training units (Sarsa: episodes; tree
  // GP: generations) likewise.
  int64_t done = 0;
  // A complete run's champion: SBB's host id (-1 for a baseline), its results.
  int64_t champion_host = -1;
  SetSummary validation, test;
  // Why a complete run's champion cannot be used: it cannot be read, or it
  // has no test results (SBB's: or no validation results). "" if it can.
  std::string champion_problem;
};

// The summary of run file `path`, of either kind. Throws std::runtime_error
// if it is not a readable run file (a baseline's is read whole, so any
// damage there throws; an SBB run file's damaged champion is
// champion_problem).
RunSummary summarize(const std::string& path);

}  // namespace runfile
