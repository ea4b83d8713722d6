// tests/support/run_support.h: what the run-file tests share:
// small corridor experiments built as the CLI builds them, running a
// learner with a run file, temporary folders, and field-by-field state
// comparison with readable failures.
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "runfile/recorder.h"
#include "runfile/run_file.h"
#include "base/config.h"
#include "sbb/run.h"
#include "tests/support/scratch.h"

namespace runfile::testing {

// Two phases on the corridor (level 0 with goal diversity, then a level-1
// phase of meta actions), small populations, checkpoints every generation,
// training episodes every second generation.
extern const char* const kCorridorConfig;

// An experiment built from TOML text as `sbb run` builds it: the domain's
// task from [domain], then the learner's configuration; `toml` is the
// effective configuration.
struct Experiment {
  explicit Experiment(const std::string& text, const std::vector<std::string>& sets = {});
  sbb::Config cfg;
  std::unique_ptr<sbb::Task> task;
  sbb::RunConfig rc;
  std::string toml;
};

// A fresh temporary folder (tests/support/scratch.h), removed with
// everything in it at destruction.
class TempDir : public sbb::testing::ScratchDir {
 public:
  TempDir() : ScratchDir("sbb-runfile-test") {}
};

// What a finished run leaves behind.
struct Finished {
  sbb::RunState state;
  sbb::ChampionReport report;
  std::vector<sbb::GenerationStats> stats;          // as the learner returned them
  std::vector<sbb::TrainingRecord> records;         // every training record logged
};

// Runs `e` from the start with a new run file at `path` to the end (or,
// with stop_after >= 0, until that many generations are complete, without
// the final section; `report` is then empty). A stopped run checkpoints on
// stopping, as `sbb run` does on SIGINT, when `checkpoint_on_stop`.
Finished run_recorded(const Experiment& e, const std::string& path, int64_t stop_after = -1,
                      bool checkpoint_on_stop = true);

// Resumes the run file at `path` (RunFile::resume, rebuilding the run from
// the file alone) and runs it to the end.
Finished resume_recorded(const std::string& path);

// Copies `from` to `to` (overwriting).
void copy_file(const std::string& from, const std::string& to);
// The file's bytes.
std::string read_bytes(const std::string& path);

// Field-by-field comparisons (EXPECT_*), naming the first differences.
void expect_same_level(const sbb::Level& a, const sbb::Level& b, const std::string& where);
void expect_same_state(const sbb::RunState& a, const sbb::RunState& b);
void expect_same_report(const sbb::ChampionReport& a, const sbb::ChampionReport& b);
// Generation rows, ignoring `seconds` (wall time) when `with_seconds` is false.
void expect_same_stats(const std::vector<sbb::GenerationStats>& a,
                       const std::vector<sbb::GenerationStats>& b, bool with_seconds);
// Every logged episode of two run files, field by field.
void expect_same_episodes(const RunFile& a, const RunFile& b);

// The end-of-run records of two complete run files, level by level: every
// host's outcomes on the level's last training points (and the points), and
// every host's validation results with the level's champion. Both must hold
// them (`levels` levels).
void expect_same_final_records(const std::string& a, const std::string& b, size_t levels);

// True if `part` occurs in `s`.
inline bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

}  // namespace runfile::testing
