// experiments/cli/progress.h: the terminal progress line of long runs
// (phase, generation, fitness, host size, symbionts, episodes per second,
// time left), at most about once a second and at every phase's end; then
// one line per step of the end-of-run work (runfile::finish_run), each with
// the time the end-of-run work has left.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>

#include <string>
#include <vector>

#include "runfile/end_of_run.h"
#include "sbb/run.h"

namespace cli {

class Progress final : public sbb::RunObserver {
 public:
  Progress(const sbb::RunConfig& config, std::ostream& out, bool quiet);
  void on_phase_start(const sbb::RunState& state, const sbb::PhaseConfig& phase) override;
  void on_generation(const sbb::RunState& state, const sbb::GenerationStats& st) override;
  // A runfile::EndOfRunProgress: "end of run 2/4: ...  left 12s". The time
  // left is the episodes still to play at the rate measured so far in the
  // end-of-run work (at first, the training's rate).
  void on_end_of_run(const std::vector<runfile::EndOfRunStep>& plan, size_t next);

 private:
  const sbb::RunConfig& config_;
  std::ostream& out_;
  bool quiet_;
  int64_t total_generations_ = 0;
  int64_t done_ = 0;
  double seconds_ = 0;
  int64_t episodes_ = 0;
  std::chrono::steady_clock::time_point last_print_{};
  std::chrono::steady_clock::time_point end_start_{};  // the end-of-run work's start
  int64_t end_done_ = 0;                                // its episodes played so far
};

// "1h02m", "3m12s", "45s".
std::string format_duration(double seconds);

}  // namespace cli
