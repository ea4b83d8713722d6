// baselines/policy.cpp: playing and evaluating a baseline policy.
#include "baselines/policy.h"

#include <omp.h>

#include <algorithm>

namespace baselines {

sbb::Outcome play(Actor& actor, sbb::Episode& episode, const sbb::Point& point, sbb::Mode mode,
                  std::vector<PlayedStep>* trace) {
  episode.reset(point, mode, nullptr);
  while (true) {
    std::span<const double> obs = episode.observation();
    Action a = actor.act(obs);
    if (trace) {
      PlayedStep ps;
      ps.observation.assign(obs.begin(), obs.end());
      std::span<const double> raw = episode.raw_state();
      ps.raw_state.assign(raw.begin(), raw.end());
      ps.action = a;
      trace->push_back(std::move(ps));
    }
    sbb::Step s = a.continuous ? episode.step_continuous(a.value) : episode.step(a.index);
    if (trace) trace->back().step = s;
    if (s.terminated || s.truncated) break;
  }
  return episode.finish(nullptr);
}

SetOutcomes evaluate(const Policy& policy, const sbb::Task& task,
                     const std::vector<sbb::Point>& points, sbb::Mode mode, int threads) {
  if (threads <= 0) threads = omp_get_num_procs();
  threads = std::max(1, std::min<int>(threads, static_cast<int>(points.size())));
  SetOutcomes out;
  out.outcomes.resize(points.size());
  const auto n = static_cast<int64_t>(points.size());
#pragma omp parallel num_threads(threads)
  {
    std::unique_ptr<sbb::Episode> episode;
    std::unique_ptr<Actor> actor;
    // As sbb/evaluate.cpp: a domain's make_episode need not be thread-safe.
#pragma omp critical(sbb_make_episode)
    {
      episode = task.make_episode();
      actor = policy.actor();
    }
#pragma omp for schedule(dynamic, 4)
    for (int64_t i = 0; i < n; ++i)
      out.outcomes[static_cast<size_t>(i)] =
          play(*actor, *episode, points[static_cast<size_t>(i)], mode);
  }
  double sum = 0.0;
  for (const sbb::Outcome& o : out.outcomes) {
    out.solved += o.solved ? 1 : 0;
    sum += o.G;
  }
  out.mean_G = points.empty() ? 0.0 : sum / static_cast<double>(points.size());
  return out;
}

}  // namespace baselines
