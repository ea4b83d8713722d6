// sbb/evaluate.cpp: episodes and their parallel evaluation (OpenMP).
#include "sbb/evaluate.h"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <stdexcept>

namespace sbb {

namespace {
std::vector<double> copy(std::span<const double> s) { return {s.begin(), s.end()}; }
}  // namespace

Outcome run_episode(const PolicyGraph& graph, int level, int host, Episode& episode,
                    const Point& point, Mode mode, HostContext* ctx, EpisodeTrace* trace) {
  episode.reset(point, mode, ctx);
  for (;;) {
    std::span<const double> obs = episode.observation();
    Decision d = graph.decide(level, host, obs.data());
    if (trace) {
      trace->steps.push_back({copy(obs), copy(episode.raw_state()), d, {}});
    }
    Step s = episode.step(d.action);
    if (trace) trace->steps.back().step = s;
    if (s.terminated || s.truncated) break;
  }
  if (trace) {
    trace->final_observation = copy(episode.observation());
    trace->final_raw_state = copy(episode.raw_state());
  }
  return episode.finish(ctx);
}

int64_t run_episodes_in_lanes(const PolicyGraph& graph, int level, int host, const Task& task,
                              std::span<Episode* const> episodes,
                              std::span<const Point* const> points, Mode mode, HostContext* ctx,
                              Outcome* results) {
  const int dim = graph.state_dim();
  const int n = static_cast<int>(std::min<size_t>(episodes.size(), kInFlight));
  double states[kMaxStateDim * kInFlight] = {};  // episode by episode
  // Each episode's contribution to the context (ctx only), by point; a
  // job's few dozen points make this the one allocation per job.
  std::vector<HostContext> added(ctx ? points.size() : 0);
  const HostContext zero;
  int point_of[kInFlight] = {};
  uint32_t active = 0;
  size_t next = 0;
  int64_t steps = 0;
  auto observe = [&](int e) {
    std::span<const double> obs = episodes[static_cast<size_t>(e)]->observation();
    std::copy_n(obs.data(), dim, states + e * dim);
  };
  auto start = [&](int e) {
    if (next >= points.size()) {
      active &= ~(1u << e);
      return;
    }
    point_of[e] = static_cast<int>(next);
    episodes[static_cast<size_t>(e)]->reset(*points[next], mode, ctx ? &zero : nullptr);
    ++next;
    active |= 1u << e;
    observe(e);
  };
  for (int e = 0; e < n; ++e) start(e);
  Decision d[kInFlight];
  int32_t actions[kInFlight] = {};
  Step st[kInFlight];
  while (active) {
    graph.decide_lanes(level, host, states, n, active, d);
    for (uint32_t now = active; now; now &= now - 1) {
      const int e = std::countr_zero(now);
      actions[e] = d[e].action;
    }
    task.step_all(episodes.first(static_cast<size_t>(n)), actions, active, st);
    for (uint32_t now = active; now; now &= now - 1) {
      const int e = std::countr_zero(now);
      Episode& ep = *episodes[static_cast<size_t>(e)];
      if (st[e].terminated || st[e].truncated) {
        const size_t k = static_cast<size_t>(point_of[e]);
        results[k] = ep.finish(ctx ? &added[k] : nullptr);
        steps += results[k].steps;
        start(e);
      } else {
        observe(e);
      }
    }
  }
  if (ctx)
    for (const HostContext& a : added) *ctx += a;
  return steps;
}

EpisodeLanes EpisodePool::lanes(int thread) {
  EpisodeLanes l;
  l.task = task_;
  for (int k = 0; k < kInFlight; ++k)
    l.episodes[static_cast<size_t>(k)] = episodes_[static_cast<size_t>(thread * kInFlight + k)].get();
  l.reset_reads_context = reset_reads_context_;
  return l;
}

EpisodePool::EpisodePool(const Task& task, int threads)
    : threads_(threads),
      task_(&task),
      reset_reads_context_(task.reset_reads_context()),
      episodes_(static_cast<size_t>(threads) * kInFlight) {
  if (threads < 1) throw std::invalid_argument("EpisodePool: threads must be >= 1");
  // Each thread makes its own simulator, so that its memory comes from that
  // thread's allocator arena: simulators of different threads never share a
  // cache line (false sharing cost 5-10 % of a two-thread generation). One
  // at a time, since engines may touch globals while building (Bullet counts
  // its bodies in a static).
#pragma omp parallel num_threads(threads)
  {
#pragma omp critical(sbb_make_episode)
    for (int k = 0; k < kInFlight; ++k)
      episodes_[static_cast<size_t>(omp_get_thread_num() * kInFlight + k)] = task.make_episode();
  }
  // OpenMP may give fewer threads (OMP_DYNAMIC, thread limits): make the rest here.
  for (auto& e : episodes_)
    if (!e) e = task.make_episode();
}

int64_t run_training_job(const PolicyGraph& graph, int level, TrainingJob& job, Mode mode,
                         const EpisodeLanes& lanes, bool record) {
  job.results.resize(job.points.size());
  if (graph.lanes() && !record && (!job.context || !lanes.reset_reads_context))
    return run_episodes_in_lanes(graph, level, job.host, *lanes.task, lanes.episodes, job.points, mode,
                                 job.context, job.results.data());
  Episode& episode = *lanes.episodes[0];
  if (record) {
    job.traces.assign(job.points.size(), {});
    job.contexts_before.assign(job.points.size(), {});
  }
  int64_t steps = 0;
  for (size_t k = 0; k < job.points.size(); ++k) {
    if (record && job.context) job.contexts_before[k] = *job.context;
    job.results[k] = run_episode(graph, level, job.host, episode, *job.points[k], mode,
                                 job.context, record ? &job.traces[k] : nullptr);
    steps += job.results[k].steps;
  }
  return steps;
}

void estimate_costs(const Level& level, std::vector<TrainingJob>& jobs) {
  double all_steps = 0, all_episodes = 0;
  for (const Host& h : level.hosts)
    for (const PointOutcome& o : h.outcomes) all_steps += o.outcome.steps;
  for (const Host& h : level.hosts) all_episodes += static_cast<double>(h.outcomes.size());
  const double level_mean = all_episodes > 0 ? all_steps / all_episodes : 1.0;
  for (TrainingJob& job : jobs) {
    const Host& h = level.hosts[static_cast<size_t>(job.host)];
    double mean = level_mean;
    if (!h.outcomes.empty()) {
      double s = 0;
      for (const PointOutcome& o : h.outcomes) s += o.outcome.steps;
      mean = s / static_cast<double>(h.outcomes.size());
    }
    job.expected_steps = mean * static_cast<double>(job.points.size());
  }
}

std::vector<int> longest_first(const std::vector<TrainingJob>& jobs) {
  std::vector<int> order(jobs.size());
  for (size_t i = 0; i < jobs.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return jobs[static_cast<size_t>(a)].expected_steps > jobs[static_cast<size_t>(b)].expected_steps;
  });
  return order;
}

void run_training_jobs(const PolicyGraph& graph, int level, std::vector<TrainingJob>& jobs,
                       Mode mode, EpisodePool& pool, bool record, int64_t& episodes,
                       int64_t& steps) {
  // Longest jobs first, so that dynamic scheduling balances the threads;
  // the order of work does not affect any result.
  const std::vector<int> order = longest_first(jobs);
  int64_t n_episodes = 0, n_steps = 0;
  const int n = static_cast<int>(order.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(pool.threads()) \
    reduction(+ : n_episodes, n_steps)
  for (int i = 0; i < n; ++i) {
    TrainingJob& job = jobs[static_cast<size_t>(order[static_cast<size_t>(i)])];
    n_steps += run_training_job(graph, level, job, mode, pool.lanes(omp_get_thread_num()), record);
    n_episodes += static_cast<int64_t>(job.points.size());
  }
  episodes += n_episodes;
  steps += n_steps;
}

std::vector<std::vector<Outcome>> evaluate_set(const PolicyGraph& graph, int level,
                                               const std::vector<int>& hosts,
                                               const std::vector<Point>& points, Mode mode,
                                               EpisodePool& pool) {
  std::vector<std::vector<Outcome>> out(hosts.size(), std::vector<Outcome>(points.size()));
  // Work items: a host and a chunk of kChunk points, played in lanes where
  // the graph has them (each lane refilled from the chunk as its episode
  // ends), else one after the other.
  constexpr int64_t kChunk = 2 * kInFlight;
  const int64_t np = static_cast<int64_t>(points.size());
  const int64_t chunks = (np + kChunk - 1) / kChunk;
  const int64_t total = static_cast<int64_t>(hosts.size()) * chunks;
#pragma omp parallel for schedule(dynamic, 1) num_threads(pool.threads())
  for (int64_t i = 0; i < total; ++i) {
    const size_t h = static_cast<size_t>(i / chunks);
    const int64_t first = (i % chunks) * kChunk, n = std::min(kChunk, np - first);
    const EpisodeLanes lanes = pool.lanes(omp_get_thread_num());
    if (graph.lanes()) {
      std::array<const Point*, kChunk> chunk{};
      for (int64_t k = 0; k < n; ++k) chunk[static_cast<size_t>(k)] = &points[static_cast<size_t>(first + k)];
      run_episodes_in_lanes(graph, level, hosts[h], *lanes.task, lanes.episodes,
                            {chunk.data(), static_cast<size_t>(n)}, mode, nullptr,
                            out[h].data() + first);
    } else {
      for (int64_t k = first; k < first + n; ++k)
        out[h][static_cast<size_t>(k)] = run_episode(graph, level, hosts[h], *lanes.episodes[0],
                                                     points[static_cast<size_t>(k)], mode, nullptr,
                                                     nullptr);
    }
  }
  return out;
}

std::vector<EpisodeTrace> trace_set(const PolicyGraph& graph, int level, int host,
                                    const std::vector<Point>& points, Mode mode,
                                    EpisodePool& pool, std::vector<Outcome>* outcomes) {
  std::vector<EpisodeTrace> traces(points.size());
  std::vector<Outcome> results(points.size());
  const int n = static_cast<int>(points.size());
#pragma omp parallel for schedule(dynamic, 1) num_threads(pool.threads())
  for (int p = 0; p < n; ++p) {
    Episode& episode = pool.at(omp_get_thread_num());
    results[p] = run_episode(graph, level, host, episode, points[p], mode, nullptr, &traces[p]);
  }
  if (outcomes) *outcomes = std::move(results);
  return traces;
}

}  // namespace sbb
