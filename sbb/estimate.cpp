// sbb/estimate.cpp: the trial-time estimate of `sbb run` (see estimate.h).
#include "sbb/estimate.h"

#include <time.h>

#include <algorithm>
#include <cstdio>
#include <memory>

#include "base/rng.h"

namespace sbb {

namespace {

double thread_cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

std::string duration(double seconds) {
  char buf[64];
  const auto s = static_cast<long>(seconds + 0.5);
  if (s >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", s / 3600, (s % 3600) / 60);
  else if (s >= 60) std::snprintf(buf, sizeof buf, "%ldm%02lds", s / 60, s % 60);
  else std::snprintf(buf, sizeof buf, "%lds", s);
  return buf;
}

}  // namespace

int64_t training_episodes(const RunConfig& rc) {
  const LearnerParams& p = rc.params;
  const int64_t first = static_cast<int64_t>(p.hsize) * p.psize;
  const int64_t later = static_cast<int64_t>(p.hgap) * p.psize +
                        static_cast<int64_t>(p.hsize - p.hgap) * p.pgap;
  int64_t n = 0;
  for (const PhaseConfig& ph : rc.phases) {
    if (ph.level == PhaseConfig::LevelAction::load || ph.generations < 1) continue;
    n += first + (ph.generations - 1) * later;
  }
  return n;
}

double measure_step_seconds(const Task& task, double cpu_seconds) {
  std::unique_ptr<Episode> ep = task.make_episode();
  Rng rng(20240601, 7);
  const Mode mode = task.evaluation_mode();
  const uint32_t actions = static_cast<uint32_t>(task.num_actions());
  int64_t steps = 0;
  const double t0 = thread_cpu_seconds();
  double t = t0;
  ep->reset(task.sample_point(0, rng), mode, nullptr);
  while (t - t0 < cpu_seconds || steps < 1000) {
    for (int k = 0; k < 64; ++k) {
      Step s = ep->step(static_cast<int>(rng.below(actions)));
      ++steps;
      if (s.terminated || s.truncated) {
        ep->finish(nullptr);
        ep->reset(task.sample_point(0, rng), mode, nullptr);
      }
    }
    t = thread_cpu_seconds();
  }
  return (t - t0) / static_cast<double>(steps);
}

double TrialEstimate::seconds() const {
  return static_cast<double>(episodes) * episode_steps * step_seconds / std::max(threads, 1);
}

std::string TrialEstimate::line() const {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "expected plant time of the training: about %s on %d thread(s) (the %s plant "
                "takes %.2f us a step here x %.3g M episodes x ~%.0f steps, the domain's "
                "thesis-scale mean); the learner's own time and the end-of-run work come on top",
                duration(seconds()).c_str(), threads, plant.c_str(), step_seconds * 1e6,
                static_cast<double>(episodes) / 1e6, episode_steps);
  return buf;
}

std::optional<TrialEstimate> estimate_trial(const Task& task, const RunConfig& rc, int threads) {
  TrialEstimate e;
  e.plant = task.engine_plant();
  e.episode_steps = task.typical_episode_steps();
  if (e.plant.empty() || !(e.episode_steps > 0.0)) return std::nullopt;
  e.episodes = training_episodes(rc);
  if (e.episodes == 0) return std::nullopt;
  e.threads = std::max(threads, 1);
  e.step_seconds = measure_step_seconds(task, 0.2);
  return e;
}

}  // namespace sbb
