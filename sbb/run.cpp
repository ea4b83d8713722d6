// sbb/run.cpp: the generation loop (thesis 3.2: add points and children,
// evaluate new pairs, share fitness, remove the worst), the phase schedule,
// and champion selection (thesis 5.1). The configuration it runs is read by
// run_config.cpp.
#include "sbb/run.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <numeric>
#include <stdexcept>

#include "sbb/selection.h"
#include "sbb/variation.h"

namespace sbb {

int resolve_threads(int threads) { return threads > 0 ? threads : omp_get_num_procs(); }

// --- the learner -------------------------------------------------------------

namespace {

RunState fresh_state(uint64_t seed) {
  RunState s;
  s.point_rng = Rng(derive_seed(seed, 1), 1);
  s.variation_rng = Rng(derive_seed(seed, 2), 2);
  return s;
}

}  // namespace

Learner::Learner(const Task& task, RunConfig config)
    : Learner(task, config, fresh_state(config.seed)) {}

Learner::Learner(const Task& task, RunConfig config, RunState state)
    : task_(task),
      config_(std::move(config)),
      state_(std::move(state)),
      pool_(task, resolve_threads(config_.threads)) {
  if (config_.phases.empty()) throw std::invalid_argument("a run needs at least one phase");
  if (task.state_dim() < 1 || task.state_dim() > kMaxStateDim)
    throw std::invalid_argument("task state_dim out of range");
}

bool Learner::finished() const {
  return state_.phase >= static_cast<int>(config_.phases.size());
}

int Learner::top_level() const {
  if (!state_.current.hosts.empty()) return state_.level();
  return state_.level() - 1;
}

PolicyGraph Learner::graph() const {
  return PolicyGraph(state_.frozen, state_.current, {config_.params.registers, task_.state_dim()},
                     config_.params.compiled_bids ? BidEngine::compiled : BidEngine::interpreter,
                     config_.params.episode_lanes, config_.params.lane_width);
}

void Learner::start_phase() {
  const PhaseConfig& ph = config_.phases[static_cast<size_t>(state_.phase)];
  if (ph.level == PhaseConfig::LevelAction::load) {
    if (!loader_) throw std::runtime_error("a load phase needs a level loader (run files)");
    state_.frozen = loader_(ph.load_from, ph.load_levels);
    state_.current = Level{};
    // Ids stay unique over the whole run (docs/hdf5-layout.md): the levels
    // evolved from here number their hosts and symbionts after the loaded
    // ones.
    for (Level& l : state_.frozen) {
      for (Host& h : l.hosts) {
        h.outcomes.clear();
        h.context = {};
        state_.next_host_id = std::max(state_.next_host_id, h.id + 1);
      }
      for (const Symbiont& s : l.symbionts)
        state_.next_symbiont_id = std::max(state_.next_symbiont_id, s.id + 1);
    }
    state_.phase_started = true;
    return;
  }
  const bool new_level =
      ph.level == PhaseConfig::LevelAction::new_level || state_.current.hosts.empty();
  if (new_level && !state_.current.hosts.empty()) {
    // Freeze the current level: its hosts become the next level's actions.
    Level frozen = std::move(state_.current);
    for (Host& h : frozen.hosts) {
      h.outcomes.clear();
      h.context = {};
    }
    state_.frozen.push_back(std::move(frozen));
    state_.current = Level{};
  }
  if (state_.level() >= kMaxLevels)
    throw std::runtime_error("the hierarchy would exceed " + std::to_string(kMaxLevels) + " levels");
  // A new phase is a new ecology: fresh points, outcomes and contexts.
  state_.points.clear();
  for (Host& h : state_.current.hosts) {
    h.outcomes.clear();
    h.context = {};
  }
  if (new_level) {
    VariationContext vc;
    vc.params = &config_.params;
    vc.shape = {config_.params.registers, task_.state_dim()};
    vc.num_actions = state_.level() == 0
                         ? task_.num_actions()
                         : static_cast<int>(state_.frozen.back().hosts.size());
    vc.generation = state_.generation;
    initialise_level(state_.current, state_, vc);
  }
  state_.phase_started = true;
}

void Learner::fill_points() {
  const PhaseConfig& ph = config_.phases[static_cast<size_t>(state_.phase)];
  while (static_cast<int>(state_.points.size()) < config_.params.psize) {
    Point p = task_.sample_point(ph.mode.points, state_.point_rng);
    p.id = state_.next_point_id++;
    state_.points.push_back(p);
  }
}

std::vector<std::vector<double>> Learner::sample_states() {
  // The start observations of the newest points: recent states on which
  // new symbionts must bid differently from existing ones.
  std::vector<std::vector<double>> out;
  if (!config_.params.distinct_bids) return out;
  const PhaseConfig& ph = config_.phases[static_cast<size_t>(state_.phase)];
  Episode& e = pool_.at(0);
  const int n = std::min<int>(config_.params.distinct_sample, static_cast<int>(state_.points.size()));
  for (int i = static_cast<int>(state_.points.size()) - n; i < static_cast<int>(state_.points.size()); ++i) {
    e.reset(state_.points[static_cast<size_t>(i)], ph.mode, nullptr);
    auto obs = e.observation();
    out.emplace_back(obs.begin(), obs.end());
  }
  return out;
}

namespace {

// Step 2 of a generation: one job per host that lacks the outcome of some
// point, its points in ascending id (its context depends on that order).
std::vector<TrainingJob> missing_outcomes(Level& level, const std::vector<Point>& points) {
  std::vector<TrainingJob> jobs;
  for (size_t h = 0; h < level.hosts.size(); ++h) {
    Host& host = level.hosts[h];
    TrainingJob job;
    job.host = static_cast<int>(h);
    job.context = &host.context;
    size_t k = 0;
    for (const Point& p : points) {
      while (k < host.outcomes.size() && host.outcomes[k].point_id < p.id) ++k;
      if (k < host.outcomes.size() && host.outcomes[k].point_id == p.id) continue;
      job.points.push_back(&p);
    }
    if (!job.points.empty()) jobs.push_back(std::move(job));
  }
  return jobs;
}

// The played jobs' outcomes into their hosts (kept sorted by point id),
// and, when `records`, the training records of generation `generation`.
void store_outcomes(Level& level, std::vector<TrainingJob>& jobs, int64_t generation,
                    std::vector<TrainingRecord>* records) {
  for (TrainingJob& job : jobs) {
    Host& host = level.hosts[static_cast<size_t>(job.host)];
    for (size_t k = 0; k < job.points.size(); ++k) {
      host.outcomes.push_back({job.points[k]->id, job.results[k]});
      if (records)
        records->push_back({generation, host.id, job.contexts_before[k], *job.points[k],
                             job.results[k], std::move(job.traces[k])});
    }
    std::sort(host.outcomes.begin(), host.outcomes.end(),
              [](const PointOutcome& a, const PointOutcome& b) { return a.point_id < b.point_id; });
  }
}

// Step 3: shared fitness (Eq. 3.1) of every host, returned, and the
// generation's figures of the level into `st`.
std::vector<double> fitness_and_figures(const Level& level, const std::vector<Point>& points,
                                        GenerationStats& st) {
  std::vector<std::vector<double>> G = outcome_matrix(level, points);
  std::vector<double> s = shared_fitness(G);
  const double nh = static_cast<double>(level.hosts.size());
  st.shared_max = *std::max_element(s.begin(), s.end());
  st.shared_min = *std::min_element(s.begin(), s.end());
  st.shared_mean = std::accumulate(s.begin(), s.end(), 0.0) / nh;
  st.raw_max = -1e300;
  st.raw_min = 1e300;
  st.raw_median_max = -1e300;
  double raw_sum = 0, size_sum = 0;
  for (size_t h = 0; h < level.hosts.size(); ++h) {
    double mean = std::accumulate(G[h].begin(), G[h].end(), 0.0) / static_cast<double>(G[h].size());
    st.raw_median_max = std::max(st.raw_median_max, median(G[h]));
    int solved = 0;
    for (const PointOutcome& o : level.hosts[h].outcomes) solved += o.outcome.solved ? 1 : 0;
    st.solved_max = std::max(st.solved_max, static_cast<double>(solved) / static_cast<double>(G[h].size()));
    st.raw_max = std::max(st.raw_max, mean);
    st.raw_min = std::min(st.raw_min, mean);
    raw_sum += mean;
    size_sum += static_cast<double>(level.hosts[h].members.size());
  }
  st.raw_mean = raw_sum / nh;
  for (const Host& h : level.hosts) st.host_ids.push_back(h.id);
  st.host_shared = s;
  st.mean_host_size = size_sum / nh;
  return s;
}

// Step 4: breeder replacement: the worst Hgap hosts, Pgap random points,
// and the symbionts no host references any more.
void replace_worst(Level& level, const std::vector<double>& shared, const LearnerParams& P,
             RunState& state, GenerationStats& st) {
  remove_hosts(level, worst_hosts(level, shared, P.hgap));
  remove_points(state.points, level, P.pgap, state.point_rng);
  remove_orphans(level);
  st.symbionts = static_cast<int64_t>(level.symbionts.size());
  double len = 0;
  for (const Symbiont& sym : level.symbionts) len += static_cast<double>(sym.program.effective.size());
  st.mean_effective_length = level.symbionts.empty() ? 0.0 : len / static_cast<double>(level.symbionts.size());
}

// Step 5: the schedule after a generation of phase `ph`.
void advance_schedule(const PhaseConfig& ph, RunState& state) {
  state.generation += ph.level == PhaseConfig::LevelAction::load ? 0 : 1;
  state.phase_generation += 1;
  if (state.phase_generation >= ph.generations) {
    state.phase += 1;
    state.phase_generation = 0;
    state.phase_started = false;
  }
}

}  // namespace

GenerationStats Learner::run_generation(std::vector<TrainingRecord>* records) {
  if (finished()) throw std::logic_error("run_generation: the run is finished");
  auto t0 = std::chrono::steady_clock::now();
  if (!state_.phase_started) start_phase();
  const PhaseConfig& ph = config_.phases[static_cast<size_t>(state_.phase)];
  GenerationStats st;
  st.phase = state_.phase;
  st.level = state_.level();
  st.phase_generation = state_.phase_generation;
  st.generation = state_.generation;

  if (ph.level != PhaseConfig::LevelAction::load) {
    const LearnerParams& P = config_.params;
    Level& level = state_.current;

    // 1. New points, then children of the survivors.
    fill_points();
    VariationContext vc;
    vc.params = &P;
    vc.shape = {P.registers, task_.state_dim()};
    vc.num_actions = state_.level() == 0 ? task_.num_actions()
                                         : static_cast<int>(state_.frozen.back().hosts.size());
    vc.generation = state_.generation;
    vc.sample_states = sample_states();
    make_children(level, state_, vc);

    // 2. Evaluate every (host, point) pair without an outcome.
    PolicyGraph graph = this->graph();
    std::vector<TrainingJob> jobs = missing_outcomes(level, state_.points);
    estimate_costs(level, jobs);
    if (backend_)
      backend_->run_training_jobs(state_, graph, state_.level(), jobs, ph.mode, pool_,
                                  records != nullptr, st.episodes, st.steps);
    else
      run_training_jobs(graph, state_.level(), jobs, ph.mode, pool_, records != nullptr,
                        st.episodes, st.steps);
    store_outcomes(level, jobs, state_.generation, records);

    // 3. Shared fitness and the generation's figures; 4. replacement.
    const std::vector<double> s = fitness_and_figures(level, state_.points, st);
    replace_worst(level, s, P, state_, st);
  }

  // 5. Advance the schedule.
  advance_schedule(ph, state_);
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return st;
}

bool Learner::run(RunObserver& observer, const std::atomic<bool>* stop) {
  while (!finished()) {
    if (stop && stop->load()) return false;
    if (!state_.phase_started)
      observer.on_phase_start(state_, config_.phases[static_cast<size_t>(state_.phase)]);
    const bool record = config_.log_training_every > 0 &&
                        state_.generation % config_.log_training_every == 0;
    std::vector<TrainingRecord> records;
    GenerationStats st = run_generation(record ? &records : nullptr);
    if (config_.phases[static_cast<size_t>(st.phase)].level != PhaseConfig::LevelAction::load)
      observer.on_generation(state_, st);
    if (record) observer.on_training_records(state_, records);
  }
  return true;
}

namespace {
SetResult summarise(std::vector<Outcome> outcomes) {
  SetResult s;
  for (const Outcome& o : outcomes) {
    s.solved += o.solved ? 1 : 0;
    s.mean_G += o.G;
  }
  if (!outcomes.empty()) s.mean_G /= static_cast<double>(outcomes.size());
  s.outcomes = std::move(outcomes);
  return s;
}

// Level `l` of the hierarchy: a frozen one, or the one under evolution.
const Level& level_at(const RunState& state, int l) {
  if (l >= 0 && static_cast<size_t>(l) < state.frozen.size()) return state.frozen[static_cast<size_t>(l)];
  if (l == state.level()) return state.current;
  throw std::logic_error("the run has no level " + std::to_string(l));
}
}  // namespace

LevelValidation Learner::validate_level(int level_index) {
  const Level& level = level_at(state_, level_index);
  if (level.hosts.empty())
    throw std::logic_error("validate_level: level " + std::to_string(level_index) + " has no hosts");
  std::vector<Point> validation =
      task_.evaluation_set(PointSet::validation, config_.evaluation.validation, config_.evaluation.seed);
  std::vector<int> hosts(level.hosts.size());
  std::iota(hosts.begin(), hosts.end(), 0);
  LevelValidation r;
  for (auto& row : evaluate_set(graph(), level_index, hosts, validation, task_.evaluation_mode(), pool_))
    r.hosts.push_back(summarise(std::move(row)));
  // The champion: most solved (ties: mean G) or highest mean G (ties: most
  // solved); remaining ties go to the lower host index.
  int best = 0;
  const bool by_solved = task_.champion_rule() == ChampionRule::most_solved;
  for (int h = 1; h < static_cast<int>(r.hosts.size()); ++h) {
    const SetResult& a = r.hosts[static_cast<size_t>(h)];
    const SetResult& b = r.hosts[static_cast<size_t>(best)];
    bool better = by_solved ? (a.solved > b.solved || (a.solved == b.solved && a.mean_G > b.mean_G))
                            : (a.mean_G > b.mean_G || (a.mean_G == b.mean_G && a.solved > b.solved));
    if (better) best = h;
  }
  r.champion = best;
  return r;
}

ChampionReport Learner::select_champion() {
  ChampionReport r;
  r.level = top_level();
  if (r.level < 0) throw std::logic_error("select_champion: the run has no hosts");
  LevelValidation v = validate_level(r.level);
  for (const SetResult& s : v.hosts) {
    r.validation_solved.push_back(s.solved);
    r.validation_mean_G.push_back(s.mean_G);
  }
  r.host = v.champion;
  r.host_id = level_at(state_, r.level).hosts[static_cast<size_t>(r.host)].id;
  r.validation = std::move(v.hosts[static_cast<size_t>(r.host)]);
  std::vector<Point> test =
      task_.evaluation_set(PointSet::test, config_.evaluation.test, config_.evaluation.seed);
  std::vector<std::vector<Outcome>> t =
      evaluate_set(graph(), r.level, {r.host}, test, task_.evaluation_mode(), pool_);
  r.test = summarise(std::move(t[0]));
  return r;
}

}  // namespace sbb
