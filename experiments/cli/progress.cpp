// experiments/cli/progress.cpp: the progress printer.
#include "experiments/cli/progress.h"

#include <cstdio>
#include <ostream>
#include <string>

namespace cli {

std::string format_duration(double seconds) {
  char buf[64];
  auto s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

Progress::Progress(const sbb::RunConfig& config, std::ostream& out, bool quiet)
    : config_(config), out_(out), quiet_(quiet) {
  for (const auto& p : config.phases) total_generations_ += p.generations;
}

void Progress::on_phase_start(const sbb::RunState& state, const sbb::PhaseConfig& phase) {
  if (quiet_) return;
  const char* what = phase.level == sbb::PhaseConfig::LevelAction::load ? "load levels"
                     : phase.level == sbb::PhaseConfig::LevelAction::new_level ? "new level"
                                                                               : "continue level";
  out_ << "phase " << state.phase + 1 << "/" << config_.phases.size() << ": " << what;
  if (phase.level == sbb::PhaseConfig::LevelAction::load)
    out_ << " from " << phase.load_from << "\n";
  else
    out_ << ", " << phase.generations << " generations, points \"" << phase.points
         << "\", reward \"" << phase.reward << "\"\n";
  out_.flush();
}

void Progress::on_generation(const sbb::RunState& state, const sbb::GenerationStats& st) {
  done_ += 1;
  seconds_ += st.seconds;
  episodes_ += st.episodes;
  if (quiet_) return;
  auto now = std::chrono::steady_clock::now();
  const bool phase_end = state.phase_generation == 0;  // the schedule just moved on
  if (!phase_end && done_ > 1 && now - last_print_ < std::chrono::seconds(1)) return;
  last_print_ = now;
  const double per_gen = seconds_ / static_cast<double>(done_);
  const double left = per_gen * static_cast<double>(total_generations_ - done_);
  // After the last generation comes the end-of-run work, which has its own
  // lines: "left 0s" would promise the end.
  const std::string left_text =
      done_ >= total_generations_ ? "evolution done, end-of-run work next" : "left " + format_duration(left);
  char line[256];
  std::snprintf(line, sizeof line,
                "phase %d level %d gen %lld/%lld  fitness max %.3f mean %.3f  G max %.3f  "
                "solved %.0f%%  size %.1f  symbionts %lld  %.0f ep/s  %s",
                st.phase + 1, st.level, static_cast<long long>(st.phase_generation + 1),
                static_cast<long long>(config_.phases[static_cast<size_t>(st.phase)].generations),
                st.shared_max, st.shared_mean, st.raw_max, 100.0 * st.solved_max,
                st.mean_host_size, static_cast<long long>(st.symbionts),
                seconds_ > 0 ? static_cast<double>(episodes_) / seconds_ : 0.0,
                left_text.c_str());
  out_ << line << "\n";
  out_.flush();
}

void Progress::on_end_of_run(const std::vector<runfile::EndOfRunStep>& plan, size_t next) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (next == 0) {
    end_start_ = now;
    end_done_ = 0;
  } else if (next <= plan.size()) {
    end_done_ += plan[next - 1].episodes;
  }
  const double elapsed = std::chrono::duration<double>(now - end_start_).count();
  if (next >= plan.size()) {
    out_ << "end of run done in " << format_duration(elapsed) << "\n";
    out_.flush();
    return;
  }
  int64_t remaining = 0;
  for (size_t i = next; i < plan.size(); ++i) remaining += plan[i].episodes;
  // Seconds per episode: measured here once some have been played, else
  // the training's (which has the same episodes, if not the same lengths).
  const double per_episode = end_done_ > 0 && elapsed > 0 ? elapsed / static_cast<double>(end_done_)
                             : episodes_ > 0             ? seconds_ / static_cast<double>(episodes_)
                                                         : 0.0;
  const std::string left = per_episode > 0 || remaining == 0
                               ? format_duration(per_episode * static_cast<double>(remaining))
                               : std::string("unknown");
  out_ << "end of run " << next + 1 << "/" << plan.size() << ": " << plan[next].what;
  if (plan[next].episodes > 0) out_ << " (" << plan[next].episodes << " episodes)";
  out_ << "  left " << left << "\n";
  out_.flush();
}

}  // namespace cli
