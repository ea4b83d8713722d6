// baselines/run/learner.cpp: [learner] kind, and the Sarsa and tree GP
// learners behind BaselineLearner (their [sarsa] and [treegp] tables).
#include "baselines/run/learner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>
#include <stdexcept>

#include "baselines/sarsa/sarsa.h"
#include "baselines/treegp/treegp.h"

namespace baselines {

std::string learner_kind(sbb::Config& cfg) {
  sbb::ConfigTable root = cfg.root();
  if (!root.has("learner")) return "sbb";
  sbb::ConfigTable t = root.table("learner");
  std::string kind = t.choice("kind", "sbb", kLearnerKinds);
  t.finish();
  return kind;
}

namespace {

int index_of(const std::vector<std::string>& v, const std::string& s) {
  return static_cast<int>(std::find(v.begin(), v.end(), s) - v.begin());
}

void print_progress(std::ostream* out, const char* line) {
  if (out) *out << line << std::flush;
}

// The named array `name` of a checkpoint, of `size` values (-1: any);
// std::runtime_error naming it otherwise.
template <class T>
const std::vector<T>& part(const std::map<std::string, std::vector<T>>& m, const std::string& name,
                           int64_t size = -1) {
  auto it = m.find(name);
  if (it == m.end()) throw std::runtime_error("checkpoint: no \"" + name + "\"");
  if (size >= 0 && static_cast<int64_t>(it->second.size()) != size)
    throw std::runtime_error("checkpoint: \"" + name + "\" holds " + std::to_string(it->second.size()) +
                             " values, not " + std::to_string(size));
  return it->second;
}

// --- Sarsa's checkpoint: its SarsaState as named arrays -------------------

LearnerCheckpoint pack(const sarsa::SarsaState& st) {
  LearnerCheckpoint c;
  c.done = st.episodes;
  c.reals["weights"] = st.weights;
  c.words["point_rng"] = {st.point_rng_state, st.point_rng_increment};
  c.words["action_rng"] = {st.action_rng_state, st.action_rng_increment};
  c.words["steps"] = {static_cast<uint64_t>(st.steps)};
  auto& ret = c.reals["curve_return"];
  auto& G = c.reals["curve_G"];
  auto& solved = c.reals["curve_solved"];
  auto& steps = c.reals["curve_steps"];
  auto& raw = c.reals["curve_raw_return"];
  auto& reason = c.reals["curve_reason"];
  for (const sarsa::TrainingEpisode& te : st.curve) {
    ret.push_back(te.ret);
    G.push_back(te.outcome.G);
    solved.push_back(te.outcome.solved ? 1.0 : 0.0);
    steps.push_back(te.outcome.steps);
    raw.push_back(te.outcome.raw_return);
    reason.push_back(te.outcome.reason);
  }
  return c;
}

sarsa::SarsaState unpack_sarsa(const LearnerCheckpoint& c) {
  sarsa::SarsaState st;
  st.episodes = c.done;
  st.weights = part(c.reals, "weights");
  const auto& pr = part(c.words, "point_rng", 2);
  const auto& ar = part(c.words, "action_rng", 2);
  st.point_rng_state = pr[0];
  st.point_rng_increment = pr[1];
  st.action_rng_state = ar[0];
  st.action_rng_increment = ar[1];
  st.steps = static_cast<int64_t>(part(c.words, "steps", 1)[0]);
  const auto& ret = part(c.reals, "curve_return", c.done);
  const auto& G = part(c.reals, "curve_G", c.done);
  const auto& solved = part(c.reals, "curve_solved", c.done);
  const auto& steps = part(c.reals, "curve_steps", c.done);
  const auto& raw = part(c.reals, "curve_raw_return", c.done);
  const auto& reason = part(c.reals, "curve_reason", c.done);
  for (size_t e = 0; e < ret.size(); ++e) {
    sarsa::TrainingEpisode te;
    te.ret = ret[e];
    te.outcome.G = G[e];
    te.outcome.solved = solved[e] != 0.0;
    te.outcome.steps = static_cast<int>(steps[e]);
    te.outcome.raw_return = raw[e];
    te.outcome.reason = static_cast<int>(reason[e]);
    st.curve.push_back(te);
  }
  return st;
}

// --- tree GP's checkpoint: its TreeGpState as named arrays ----------------

const char* const kTreeCurve[] = {"generation", "best_adjusted", "median_adjusted",
                                  "best_standardized", "mean_size", "steps", "seconds"};

LearnerCheckpoint pack(const treegp::TreeGpState& st) {
  LearnerCheckpoint c;
  c.done = st.generations;
  auto& programs = c.texts["population"];
  for (const treegp::Program& p : st.population) programs.push_back(treegp::to_string(p));
  c.reals["standardized"] = st.standardized;
  auto& ids = c.words["case_id"];
  auto& v = c.reals["case_v"];
  for (const sbb::Point& p : st.cases) {
    ids.push_back(static_cast<uint64_t>(p.id));
    v.insert(v.end(), p.v.begin(), p.v.end());
  }
  c.words["next_case"] = {static_cast<uint64_t>(st.next_case)};
  c.words["case_rng"] = {st.case_rng_state, st.case_rng_increment};
  c.words["rng"] = {st.rng_state, st.rng_increment};
  for (const char* k : kTreeCurve) c.reals[std::string("curve_") + k];
  for (const treegp::GenerationFigures& f : st.curve) {
    const double row[7] = {static_cast<double>(f.generation), f.best_adjusted, f.median_adjusted,
                           f.best_standardized, f.mean_size, static_cast<double>(f.steps), f.seconds};
    for (size_t k = 0; k < 7; ++k) c.reals[std::string("curve_") + kTreeCurve[k]].push_back(row[k]);
  }
  return c;
}

treegp::TreeGpState unpack_treegp(const LearnerCheckpoint& c) {
  treegp::TreeGpState st;
  st.generations = static_cast<int>(c.done);
  try {
    for (const std::string& text : part(c.texts, "population"))
      st.population.push_back(treegp::parse_program(text));
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(std::string("checkpoint: a stored program: ") + e.what());
  }
  st.standardized = part(c.reals, "standardized", static_cast<int64_t>(st.population.size()));
  const auto& ids = part(c.words, "case_id");
  const auto& v = part(c.reals, "case_v", static_cast<int64_t>(ids.size()) * sbb::kMaxPointDim);
  for (size_t i = 0; i < ids.size(); ++i) {
    sbb::Point p;
    p.id = static_cast<int64_t>(ids[i]);
    for (size_t j = 0; j < static_cast<size_t>(sbb::kMaxPointDim); ++j)
      p.v[j] = v[i * static_cast<size_t>(sbb::kMaxPointDim) + j];
    st.cases.push_back(p);
  }
  st.next_case = static_cast<int64_t>(part(c.words, "next_case", 1)[0]);
  const auto& cr = part(c.words, "case_rng", 2);
  const auto& r = part(c.words, "rng", 2);
  st.case_rng_state = cr[0];
  st.case_rng_increment = cr[1];
  st.rng_state = r[0];
  st.rng_increment = r[1];
  std::vector<const std::vector<double>*> cols;
  for (const char* k : kTreeCurve) cols.push_back(&part(c.reals, std::string("curve_") + k, c.done));
  for (int64_t g = 0; g < c.done; ++g) {
    const auto i = static_cast<size_t>(g);
    treegp::GenerationFigures f;
    f.generation = static_cast<int64_t>((*cols[0])[i]);
    f.best_adjusted = (*cols[1])[i];
    f.median_adjusted = (*cols[2])[i];
    f.best_standardized = (*cols[3])[i];
    f.mean_size = (*cols[4])[i];
    f.steps = static_cast<int64_t>((*cols[5])[i]);
    f.seconds = (*cols[6])[i];
    st.curve.push_back(f);
  }
  return st;
}

// --- Sarsa ----------------------------------------------------------------

class SarsaLearner final : public BaselineLearner {
 public:
  SarsaLearner(sbb::Config& cfg, const sbb::Task& task, uint64_t seed) {
    const sarsa::SarsaParams d;  // the defaults, declared once in sarsa.h
    sbb::ConfigTable t = cfg.root().table("sarsa");
    const int dim = task.state_dim();
    p_.basis = t.choice("basis", "fourier", {"fourier", "tiles"}) == "tiles"
                   ? sarsa::BasisKind::tiles
                   : sarsa::BasisKind::fourier;
    p_.alpha = t.number("alpha", d.alpha, 1e-12, 1.0);
    p_.gamma = t.number("gamma", d.gamma, 0.0, 1.0);
    p_.lambda = t.number("lambda", d.lambda, 0.0, 1.0);
    p_.epsilon = t.number("epsilon", d.epsilon, 0.0, 1.0);
    p_.episodes = t.integer("episodes", d.episodes, 0, INT64_MAX);
    p_.max_steps = static_cast<int>(t.integer("max_steps", d.max_steps, 0, 100000000));
    const std::vector<std::string> routines = task.point_routines();
    p_.point_routine = index_of(routines, t.choice("points", routines.at(0), routines));
    for (const char* key : {"lo", "hi"})
      if (!t.has(key))
        t.fail(key, std::string("expected an array of ") + std::to_string(dim) +
                        " numbers: the range of each observation variable");
    p_.lo = t.numbers("lo", {}, dim);
    p_.hi = t.numbers("hi", {}, dim);
    for (int j = 0; j < dim; ++j)
      if (!(p_.lo[static_cast<size_t>(j)] < p_.hi[static_cast<size_t>(j)]))
        t.fail("hi", "every hi must be above its lo");
    p_.fourier_order = static_cast<int>(t.integer("fourier_order", d.fourier_order, 0, 20));
    p_.tilings = static_cast<int>(t.integer("tilings", d.tilings, 1, 4096));
    p_.memory = static_cast<int>(t.integer("memory", d.memory, 1, 1 << 26));
    if (p_.basis == sarsa::BasisKind::tiles) {
      if (!t.has("tiles"))
        t.fail("tiles", "expected an array of " + std::to_string(dim) +
                            " tile counts (tiles across each range)");
      for (double v : t.numbers("tiles", {}, dim)) {
        if (v < 1 || v > 1e6 || v != std::floor(v)) t.fail("tiles", "expected whole numbers >= 1");
        p_.tiles.push_back(static_cast<int>(v));
      }
    }
    // Accumulating traces for the Fourier basis (real-valued features),
    // replacing for tile coding (binary features): docs/baselines.md.
    const std::string trace_default = p_.basis == sarsa::BasisKind::tiles ? "replacing" : "accumulating";
    p_.trace = t.choice("trace", trace_default, {"accumulating", "replacing"}) == "replacing"
                   ? sarsa::TraceKind::replacing
                   : sarsa::TraceKind::accumulating;
    p_.min_trace = t.number("min_trace", d.min_trace, 0.0, 0.5);
    const std::string reward = t.choice("reward", "domain", {"domain", "step_cost", "truck"});
    p_.reward = reward == "truck"       ? sarsa::RewardKind::truck
                : reward == "step_cost" ? sarsa::RewardKind::step_cost
                                        : sarsa::RewardKind::domain;
    p_.truck_c = t.number("truck_c", d.truck_c, -1e9, 1e9);
    // Training episodes between two checkpoints of the run file (0: none).
    checkpoint_every_ = t.integer("checkpoint_every", 1000, 0, INT64_MAX);
    p_.seed = seed;
    t.finish();
    try {
      sarsa::check_params(p_, task);
    } catch (const std::invalid_argument& e) {
      t.fail("basis", e.what());
    }
  }

  std::string kind() const override { return "sarsa"; }

  std::string describe_progress(int64_t done) const override {
    return "training episode " + std::to_string(done) + " of " + std::to_string(p_.episodes);
  }

  BaselineResult run(const sbb::Task& task, const sbb::EvaluationConfig& ev, int threads,
                     std::ostream* progress, const LearnerCheckpoint* from,
                     const CheckpointSink& checkpoint) override {
    std::optional<sarsa::SarsaState> start;
    if (from) start = unpack_sarsa(*from);
    const int64_t every = std::max<int64_t>(1, p_.episodes / 20);
    double window = 0.0;
    int64_t window_n = 0, solved = 0;
    auto t0 = std::chrono::steady_clock::now();
    sarsa::SarsaResult r =
        sarsa::train_sarsa(task, p_, [&](int64_t e, const sarsa::TrainingEpisode& te) {
          window += te.ret;
          solved += te.outcome.solved ? 1 : 0;
          ++window_n;
          if ((e + 1) % every == 0 || e + 1 == p_.episodes) {
            char line[200];
            std::snprintf(line, sizeof line,
                          "sarsa: episode %lld/%lld, mean return %.4g, solved %lld of the last "
                          "%lld, %.1f s\n",
                          static_cast<long long>(e + 1), static_cast<long long>(p_.episodes),
                          window / static_cast<double>(window_n), static_cast<long long>(solved),
                          static_cast<long long>(window_n),
                          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            print_progress(progress, line);
            window = 0.0;
            window_n = solved = 0;
          }
          return true;
        },
        start ? &*start : nullptr, checkpoint ? checkpoint_every_ : 0,
        [&](const sarsa::SarsaState& st) { checkpoint(pack(st)); });
    BaselineResult out;
    out.champion = r.policy;
    out.description = r.policy->describe();
    out.weights = r.policy->q().weights;
    out.steps = r.steps;
    out.curve.names = {"episode", "return", "G", "solved", "steps", "reason"};
    out.curve.columns.assign(6, {});
    for (size_t e = 0; e < r.curve.size(); ++e) {
      const sarsa::TrainingEpisode& te = r.curve[e];
      const double row[6] = {static_cast<double>(e), te.ret, te.outcome.G,
                             te.outcome.solved ? 1.0 : 0.0, static_cast<double>(te.outcome.steps),
                             static_cast<double>(te.outcome.reason)};
      for (size_t c = 0; c < 6; ++c) out.curve.columns[c].push_back(row[c]);
    }
    print_progress(progress, "sarsa: evaluating the greedy policy on the validation and test sets\n");
    out.validation_points = task.evaluation_set(sbb::PointSet::validation, ev.validation, ev.seed);
    out.test_points = task.evaluation_set(sbb::PointSet::test, ev.test, ev.seed);
    out.validation = evaluate(*r.policy, task, out.validation_points, task.evaluation_mode(), threads);
    out.test = evaluate(*r.policy, task, out.test_points, task.evaluation_mode(), threads);
    return out;
  }

  std::shared_ptr<const Policy> restore(const std::string&,
                                        const std::vector<double>& weights) const override {
    auto q = std::make_shared<sarsa::LinearQ>(sarsa::LinearQ{sarsa::FeatureMap(p_), 0, weights});
    q->actions = static_cast<int>(weights.size() / static_cast<size_t>(q->map.size()));
    if (weights.empty() || static_cast<size_t>(q->actions) * static_cast<size_t>(q->map.size()) != weights.size())
      throw std::runtime_error("sarsa: the stored weights do not fit the configured basis");
    return std::make_shared<sarsa::SarsaPolicy>(std::move(q));
  }

 private:
  sarsa::SarsaParams p_;
  int64_t checkpoint_every_ = 0;
};

// --- tree GP ----------------------------------------------------------------

class TreeGpLearner final : public BaselineLearner {
 public:
  TreeGpLearner(sbb::Config& cfg, const sbb::Task& task, uint64_t seed, int64_t generation_cap) {
    const treegp::TreeGpParams d;  // the defaults, declared once in treegp.h
    sbb::ConfigTable t = cfg.root().table("treegp");
    p_.population = static_cast<int>(t.integer("population", d.population, 2, 10000000));
    p_.generations = static_cast<int>(t.integer("generations", d.generations, 1, 1000000));
    if (generation_cap >= 0 && p_.generations > generation_cap) {
      p_.generations = static_cast<int>(std::max<int64_t>(1, generation_cap));
      t.set_integer("generations", p_.generations);
    }
    p_.crossover = t.number("crossover", d.crossover, 0.0, 1.0);
    p_.internal = t.number("internal", d.internal, 0.0, 1.0);
    p_.adfs = static_cast<int>(t.integer("adfs", d.adfs, 0, treegp::kMaxAdfs));
    p_.init_min_depth = static_cast<int>(t.integer("init_min_depth", d.init_min_depth, 1, 30));
    p_.init_max_depth = static_cast<int>(t.integer("init_max_depth", d.init_max_depth, 1, 30));
    p_.max_depth = static_cast<int>(t.integer("max_depth", d.max_depth, 1, 30));
    const std::string sel = t.choice("selection", "koza", {"koza", "proportionate", "tournament"});
    p_.selection = sel == "tournament"      ? treegp::Selection::tournament
                   : sel == "proportionate" ? treegp::Selection::proportionate
                                            : treegp::Selection::koza;
    p_.tournament_size = static_cast<int>(t.integer("tournament_size", d.tournament_size, 1, 10000000));
    p_.cases = static_cast<int>(t.integer("cases", d.cases, 1, 1000000));
    p_.pgap = static_cast<int>(t.integer("pgap", d.pgap, 0, 1000000));
    const std::vector<std::string> routines = task.point_routines();
    p_.point_routine = index_of(routines, t.choice("points", routines.at(0), routines));
    p_.saturation = t.number("saturation", d.saturation, 1e-9, 1e9);
    p_.jackknife_error = t.number("jackknife_error", d.jackknife_error, 0.0, 1e12);
    p_.ephemeral_constant = t.boolean("ephemeral_constant", d.ephemeral_constant);
    p_.champion_candidates =
        static_cast<int>(t.integer("champion_candidates", d.champion_candidates, 0, 10000000));
    p_.seed = seed;
    t.finish();
    try {
      treegp::check_params(p_, task);
    } catch (const std::invalid_argument& e) {
      t.fail("population", e.what());
    }
  }

  std::string kind() const override { return "treegp"; }

  std::string describe_progress(int64_t done) const override {
    return "generation " + std::to_string(done) + " of " + std::to_string(p_.generations);
  }

  BaselineResult run(const sbb::Task& task, const sbb::EvaluationConfig& ev, int threads,
                     std::ostream* progress, const LearnerCheckpoint* from,
                     const CheckpointSink& checkpoint) override {
    std::optional<treegp::TreeGpState> start;
    if (from) start = unpack_treegp(*from);
    treegp::TreeGpResult r =
        treegp::evolve(task, p_, threads, [&](const treegp::GenerationFigures& f) {
          char line[200];
          std::snprintf(line, sizeof line,
                        "treegp: generation %lld/%d, best adjusted %.4g (standardized %.6g), "
                        "median adjusted %.4g, mean size %.1f, %.1f s\n",
                        static_cast<long long>(f.generation + 1), p_.generations, f.best_adjusted,
                        f.best_standardized, f.median_adjusted, f.mean_size, f.seconds);
          print_progress(progress, line);
          return true;
        },
        start ? &*start : nullptr,
        checkpoint ? treegp::TreeGpCheckpoint([&](const treegp::TreeGpState& st) { checkpoint(pack(st)); })
                   : treegp::TreeGpCheckpoint());
    BaselineResult out;
    out.curve.names = {"generation", "best_adjusted", "median_adjusted", "best_standardized",
                       "mean_size", "steps", "seconds"};
    out.curve.columns.assign(7, {});
    for (const treegp::GenerationFigures& f : r.curve) {
      const double row[7] = {static_cast<double>(f.generation), f.best_adjusted, f.median_adjusted,
                             f.best_standardized, f.mean_size, static_cast<double>(f.steps),
                             f.seconds};
      for (size_t c = 0; c < 7; ++c) out.curve.columns[c].push_back(row[c]);
      out.steps += f.steps;
    }
    // Thesis A.0.2: no validation set; the champion is the candidate solving
    // most of the test set.
    out.test_points = task.evaluation_set(sbb::PointSet::test, ev.test, ev.seed);
    if (progress)
      *progress << "treegp: playing " << (p_.champion_candidates > 0 ? p_.champion_candidates : p_.population)
                << " candidates on the " << out.test_points.size() << " test points\n";
    treegp::TreeChampion c = treegp::select_champion(r, task, out.test_points, p_, threads);
    auto policy = std::make_shared<treegp::TreePolicy>(r.final_population[c.index], p_.saturation);
    out.champion = policy;
    out.description = policy->describe();
    out.policy_text = policy->describe();
    out.test = std::move(c.test);
    return out;
  }

  std::shared_ptr<const Policy> restore(const std::string& text,
                                        const std::vector<double>&) const override {
    try {
      treegp::Program prog = treegp::parse_program(text);
      if (static_cast<int>(prog.adfs.size()) != p_.adfs)
        throw std::invalid_argument("the stored program has another number of ADFs");
      return std::make_shared<treegp::TreePolicy>(std::move(prog), p_.saturation);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("treegp: stored champion: ") + e.what());
    }
  }

 private:
  treegp::TreeGpParams p_;
};

}  // namespace

std::unique_ptr<BaselineLearner> make_learner(const std::string& kind, sbb::Config& cfg,
                                              const sbb::Task& task, uint64_t seed,
                                              int64_t generation_cap) {
  if (kind == "sarsa") {
    if (generation_cap >= 0)
      throw sbb::ConfigError("--generations caps SBB phases and tree GP; for Sarsa set "
                             "sarsa.episodes (--set sarsa.episodes=N)");
    return std::make_unique<SarsaLearner>(cfg, task, seed);
  }
  if (kind == "treegp") return std::make_unique<TreeGpLearner>(cfg, task, seed, generation_cap);
  throw std::invalid_argument("no baseline learner \"" + kind + "\"");
}

}  // namespace baselines
