// baselines/treegp/treegp.cpp: the generational loop of tree GP (see treegp.h).
#include "baselines/treegp/treegp.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace baselines::treegp {

namespace {

constexpr uint64_t kCaseStream = 0x5452454543ULL;       // "TREEC": fitness cases
constexpr uint64_t kVariationStream = 0x5452454556ULL;  // "TREEV": creation, selection, crossover

// Koza 1992, 6.9: group I of over-selection holds this many individuals
// (32 % of 1000, 16 % of 2000, 8 % of 4000), and 80 % of draws come from it.
constexpr int kOverselectionGroup = 320;
constexpr double kOverselectionShare = 0.8;
constexpr int kOverselectionMinPopulation = 1000;

void need(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("treegp: " + what);
}

class TreeActor final : public Actor {
 public:
  explicit TreeActor(const TreePolicy& p) : p_(p) {}
  Action act(std::span<const double> obs) override { return {true, 0, p_.steering(obs)}; }

 private:
  const TreePolicy& p_;
};

int resolve(int threads) { return threads > 0 ? threads : omp_get_num_procs(); }

// Fitness-proportionate draw among `order[lo..hi)` weighted by `w`.
size_t proportionate(const std::vector<size_t>& order, size_t lo, size_t hi,
                     const std::vector<double>& w, sbb::Rng& rng) {
  double total = 0.0;
  for (size_t i = lo; i < hi; ++i) total += w[order[i]];
  double r = rng.uniform() * total;
  for (size_t i = lo; i < hi; ++i) {
    r -= w[order[i]];
    if (r < 0.0) return order[i];
  }
  return order[hi - 1];
}

}  // namespace

void check_params(const TreeGpParams& p, const sbb::Task& task) {
  need(p.population >= 2 && p.population <= 10000000, "population must be in [2, 1e7]");
  need(p.generations >= 1, "generations must be >= 1");
  need(p.crossover >= 0.0 && p.crossover <= 1.0, "crossover must be in [0, 1]");
  need(p.internal >= 0.0 && p.internal <= 1.0, "internal must be in [0, 1]");
  need(p.adfs >= 0 && p.adfs <= kMaxAdfs, "adfs must be in [0, 4]");
  need(p.init_min_depth >= 1 && p.init_min_depth <= p.init_max_depth,
       "need 1 <= init_min_depth <= init_max_depth");
  need(p.init_max_depth <= p.max_depth && p.max_depth <= 30, "need init_max_depth <= max_depth <= 30");
  need(p.tournament_size >= 1 && p.tournament_size <= p.population,
       "tournament_size must be in [1, population]");
  need(p.cases >= 1 && p.pgap >= 0 && p.pgap <= p.cases, "need cases >= 1 and 0 <= pgap <= cases");
  need(p.point_routine >= 0 && p.point_routine < static_cast<int>(task.point_routines().size()),
       "no such point routine");
  need(p.saturation > 0.0, "saturation must be > 0");
  need(p.champion_candidates >= 0, "champion_candidates must be >= 0");
  need(p.jackknife_error >= 0.0, "jackknife_error must be >= 0");
  need(task.continuous_action().has_value(), "the domain has no continuous action");
  need(task.state_dim() >= 4, "the domain needs the 4 truck state variables");
}

double case_error(std::span<const double> o) {
  return o[0] * o[0] + o[1] * o[1] + o[3] * o[3] + 1.0;
}

std::unique_ptr<Actor> TreePolicy::actor() const { return std::make_unique<TreeActor>(*this); }

double TreePolicy::steering(std::span<const double> obs) const {
  const double v = evaluate(program_, obs);
  if (std::isnan(v)) return 0.0;
  return std::clamp(v, -saturation_, saturation_);
}

std::vector<double> fitness(const std::vector<Program>& programs, const sbb::Task& task,
                            const std::vector<sbb::Point>& cases, double saturation, int threads,
                            int64_t* steps, double jackknife_error) {
  std::vector<double> out(programs.size(), 0.0);
  const std::vector<std::string> reasons = task.end_reasons();
  const int jackknife =
      static_cast<int>(std::find(reasons.begin(), reasons.end(), "jackknife") - reasons.begin());
  std::vector<int64_t> used(programs.size(), 0);
  const sbb::Mode mode{0, task.evaluation_mode().reward};
  const auto n = static_cast<int64_t>(programs.size());
#pragma omp parallel num_threads(resolve(threads))
  {
    std::unique_ptr<sbb::Episode> episode;
#pragma omp critical(sbb_make_episode)
    episode = task.make_episode();
#pragma omp for schedule(dynamic, 8)
    for (int64_t i = 0; i < n; ++i) {
      TreePolicy policy(programs[static_cast<size_t>(i)], saturation);
      TreeActor actor(policy);
      double sum = 0.0;
      for (const sbb::Point& c : cases) {
        sbb::Outcome o = play(actor, *episode, c, mode);
        sum += case_error(episode->observation());
        if (o.reason == jackknife) sum += jackknife_error;
        used[static_cast<size_t>(i)] += o.steps;
      }
      out[static_cast<size_t>(i)] = sum;
    }
  }
  if (steps) *steps = std::accumulate(used.begin(), used.end(), int64_t{0});
  return out;
}

namespace {

// A checkpoint `from` that does not fit the parameters `p` is refused.
void check_checkpoint(const TreeGpState& from, const TreeGpParams& p) {
  if (from.generations < 1 || from.generations > p.generations ||
      static_cast<int>(from.population.size()) != p.population ||
      from.standardized.size() != from.population.size() ||
      static_cast<int>(from.cases.size()) != p.cases ||
      static_cast<int>(from.curve.size()) != from.generations)
    throw std::invalid_argument("treegp: a checkpoint after " + std::to_string(from.generations) +
                                " generations does not fit these parameters");
}

// The next generation, bred from `pop` by its standardized fitness `s`
// (lower is better): crossovers of selected parents first, then selected
// copies (Koza's overselection for large populations, or tournaments).
std::vector<Program> breed(const std::vector<Program>& pop, const std::vector<double>& s,
                           const TreeGpParams& p, sbb::Rng& rng) {
  std::vector<double> adjusted(s.size());
  for (size_t i = 0; i < s.size(); ++i) adjusted[i] = 1.0 / (1.0 + s[i]);
  std::vector<size_t> order(s.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s[a] < s[b]; });
  const size_t n = order.size();
  const bool over = p.selection == Selection::koza && p.population >= kOverselectionMinPopulation;
  auto select = [&]() -> size_t {
    switch (p.selection) {
      case Selection::tournament: {
        size_t best = rng.below(static_cast<uint32_t>(n));
        for (int k = 1; k < p.tournament_size; ++k) {
          size_t c = rng.below(static_cast<uint32_t>(n));
          if (s[c] < s[best] || (s[c] == s[best] && c < best)) best = c;
        }
        return best;
      }
      default:
        if (over) {
          const size_t group = std::min<size_t>(kOverselectionGroup, n);
          return rng.chance(kOverselectionShare) ? proportionate(order, 0, group, adjusted, rng)
                                                 : proportionate(order, group, n, adjusted, rng);
        }
        return proportionate(order, 0, n, adjusted, rng);
    }
  };
  const auto crossovers = static_cast<int>(std::lround(p.crossover * p.population));
  std::vector<Program> next;
  next.reserve(pop.size());
  for (int i = 0; i < p.population; ++i) {
    if (i < crossovers) {
      const size_t a = select();
      const size_t b = select();
      next.push_back(crossover(pop[a], pop[b], p.internal, p.max_depth, rng));
    } else {
      next.push_back(pop[select()]);
    }
  }
  return next;
}

// Generation `g`'s figures from its fitness `s` (all but steps and seconds).
GenerationFigures figures(int g, const std::vector<double>& s, const std::vector<Program>& pop) {
  GenerationFigures fig;
  fig.generation = g;
  std::vector<double> sorted = s;
  std::sort(sorted.begin(), sorted.end());
  fig.best_standardized = sorted.front();
  fig.best_adjusted = 1.0 / (1.0 + sorted.front());
  // Median adjusted fitness (the mean of the middle two for an even count).
  const size_t m = sorted.size();
  const double mid = m % 2 ? sorted[m / 2] : 0.5 * (sorted[m / 2 - 1] + sorted[m / 2]);
  fig.median_adjusted = m % 2 ? 1.0 / (1.0 + mid)
                              : 0.5 * (1.0 / (1.0 + sorted[m / 2 - 1]) + 1.0 / (1.0 + sorted[m / 2]));
  double nodes = 0.0;
  for (const Program& q : pop) {
    nodes += static_cast<double>(q.rpb.size());
    for (const Branch& f : q.adfs) nodes += static_cast<double>(f.size());
  }
  fig.mean_size = nodes / static_cast<double>(pop.size());
  return fig;
}

}  // namespace

TreeGpResult evolve(const sbb::Task& task, const TreeGpParams& p, int threads,
                    const TreeGpProgress& progress, const TreeGpState* from,
                    const TreeGpCheckpoint& checkpoint) {
  check_params(p, task);
  sbb::Rng case_rng(sbb::derive_seed(p.seed, kCaseStream), kCaseStream);
  sbb::Rng rng(sbb::derive_seed(p.seed, kVariationStream), kVariationStream);

  std::vector<sbb::Point> cases;
  int64_t next_case = 0;
  auto new_case = [&] {
    sbb::Point c = task.sample_point(p.point_routine, case_rng);
    c.id = next_case++;
    return c;
  };
  std::vector<Program> pop;
  TreeGpResult result;
  std::vector<double> s;
  int first = 0;
  if (from) {
    check_checkpoint(*from, p);
    pop = from->population;
    s = from->standardized;
    cases = from->cases;
    next_case = from->next_case;
    case_rng.restore(from->case_rng_state, from->case_rng_increment);
    rng.restore(from->rng_state, from->rng_increment);
    result.curve = from->curve;
    first = from->generations;
  } else {
    for (int i = 0; i < p.cases; ++i) cases.push_back(new_case());
    pop.reserve(static_cast<size_t>(p.population));
    for (int i = 0; i < p.population; ++i)
      pop.push_back(make_ramped(i, p.adfs, p.init_min_depth, p.init_max_depth, p.ephemeral_constant, rng));
  }

  for (int g = first; g < p.generations; ++g) {
    auto t0 = std::chrono::steady_clock::now();
    if (g > 0) {
      // Pgap cases removed with equal probability, Pgap new ones drawn.
      for (int k = 0; k < p.pgap; ++k) {
        auto victim = rng.below(static_cast<uint32_t>(cases.size()));
        cases.erase(cases.begin() + victim);
      }
      for (int k = 0; k < p.pgap; ++k) cases.push_back(new_case());
      // Breed the next generation from the last one's fitness.
      pop = breed(pop, s, p, rng);
    }
    int64_t steps = 0;
    s = fitness(pop, task, cases, p.saturation, threads, &steps, p.jackknife_error);
    GenerationFigures fig = figures(g, s, pop);
    fig.steps = steps;
    fig.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.curve.push_back(fig);
    if (progress && !progress(fig)) break;
    if (checkpoint && g + 1 < p.generations) {
      TreeGpState st;
      st.generations = g + 1;
      st.population = pop;
      st.standardized = s;
      st.cases = cases;
      st.next_case = next_case;
      st.case_rng_state = case_rng.state();
      st.case_rng_increment = case_rng.increment();
      st.rng_state = rng.state();
      st.rng_increment = rng.increment();
      st.curve = result.curve;
      checkpoint(st);
    }
  }
  result.final_population = std::move(pop);
  result.final_standardized = std::move(s);
  return result;
}

TreeChampion select_champion(const TreeGpResult& r, const sbb::Task& task,
                             const std::vector<sbb::Point>& test, const TreeGpParams& p,
                             int threads) {
  const std::vector<double>& s = r.final_standardized;
  std::vector<size_t> order(s.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s[a] < s[b]; });
  if (p.champion_candidates > 0 && static_cast<size_t>(p.champion_candidates) < order.size())
    order.resize(static_cast<size_t>(p.champion_candidates));
  TreeChampion c;
  c.candidates = order;
  // Every candidate on every test point, parallel over (candidate, point)
  // pairs through evaluate() one candidate at a time.
  int best_solved = -1;
  for (size_t k = 0; k < order.size(); ++k) {
    TreePolicy policy(r.final_population[order[k]], p.saturation);
    SetOutcomes o = evaluate(policy, task, test, task.evaluation_mode(), threads);
    c.candidate_solved.push_back(o.solved);
    if (o.solved > best_solved) {
      best_solved = o.solved;
      c.index = order[k];
      c.test = std::move(o);
    }
  }
  return c;
}

}  // namespace baselines::treegp
