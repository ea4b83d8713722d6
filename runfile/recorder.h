// runfile/recorder.h: what `sbb run` does with its run file while
// the learner runs: RunRecorder, the observer that logs each generation (its
// figures, its training episodes when due, the checkpoint when due) in one
// transaction, and finish_run(), which picks the champion, records its test
// episodes and writes the final section.
#pragma once

#include <optional>
#include <vector>

#include "runfile/end_of_run.h"
#include "runfile/run_file.h"
#include "sbb/run.h"

namespace runfile {

// Logs a run as sbb::Learner::run() advances it:
//   - every generation: one row of /generations;
//   - every rc.log_training_every generations: that generation's training
//     episodes (the learner records them when generation % N == 0);
//   - every rc.checkpoint_every generations (counted in completed
//     generations): a checkpoint;
//   - when a phase freezes the level under evolution ([run]
//     record_training_points): that level's last training points and its
//     hosts' outcomes on them (RunFile::record_training_points), which the
//     learner clears as the next level starts.
// A generation's parts go into one transaction, so a checkpoint never
// precedes the episodes of the generation it follows. Other observers (the
// CLI's progress lines) can be chained through `next`.
class RunRecorder : public sbb::RunObserver {
 public:
  RunRecorder(RunFile& file, const sbb::RunConfig& rc, sbb::RunObserver* next = nullptr);

  void on_phase_start(const sbb::RunState& s, const sbb::PhaseConfig& p) override;
  void on_generation(const sbb::RunState& s, const sbb::GenerationStats& st) override;
  void on_training_records(const sbb::RunState& s,
                           const std::vector<sbb::TrainingRecord>& records) override;

  // Writes anything staged and a checkpoint of `s` now: call it when the run
  // stops early (SIGINT, SIGTERM), before exiting.
  void checkpoint_now(const sbb::RunState& s);

  // Transactions committed so far (for tests and progress).
  int64_t commits() const { return commits_; }

 private:
  RunFile& file_;
  int64_t checkpoint_every_;
  int64_t log_training_every_;
  bool record_training_points_;
  sbb::RunObserver* next_;
  std::optional<sbb::GenerationStats> staged_;  // waiting for its training episodes
  bool staged_checkpoint_ = false;
  int64_t commits_ = 0;
};

// After the last phase: selects the champion (Learner::select_champion),
// records its test episodes, checks they reproduce its test results, runs
// the analysis records [run] asks for (every host on the test set, every
// level's own champion, the final population's training points) and writes
// the final section (RunFile::write_final). Returns the report. Nothing is
// stored before the final transaction but the top level's training points,
// so work cut short is all done again by a resumed run (from the checkpoint
// the CLI writes after the last generation).
sbb::ChampionReport finish_run(RunFile& file, sbb::Learner& learner,
                               const EndOfRunProgress& progress = {});

}  // namespace runfile
