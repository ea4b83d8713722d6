// experiments/cli/progress.h: the terminal progress line of long runs
// (phase, generation, fitness, host size, symbionts, episodes per second,
// time left), at most about once a second and at every phase's end.
#pragma once

#include <chrono>
#include <cstdint>
#include <iosfwd>

#include "sbb/run.h"

namespace cli {

class Progress final : public sbb::RunObserver {
 public:
  Progress(const sbb::RunConfig& config, std::ostream& out, bool quiet);
  void on_phase_start(const sbb::RunState& state, const sbb::PhaseConfig& phase) override;
  void on_generation(const sbb::RunState& state, const sbb::GenerationStats& st) override;

 private:
  const sbb::RunConfig& config_;
  std::ostream& out_;
  bool quiet_;
  int64_t total_generations_ = 0;
  int64_t done_ = 0;
  double seconds_ = 0;
  int64_t episodes_ = 0;
  std::chrono::steady_clock::time_point last_print_{};
};

// "1h02m", "3m12s", "45s".
std::string format_duration(double seconds);

}  // namespace cli
