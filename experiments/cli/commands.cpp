// experiments/cli/commands.cpp: sbb evaluate, replay and export --minari.
#include "experiments/cli/commands.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <map>
#include <ostream>
#include <span>
#include <stdexcept>
#include <tuple>

#include <nlohmann/json.hpp>

#include "base/fs.h"
#include "experiments/cli/video.h"
#include "runfile/episode_log.h"
#include "runfile/minari.h"
#include "runfile/state_io.h"
#include "sbb/evaluate.h"
#include "base/format.h"
#include "sbb/policy.h"

namespace runfile {

namespace fs = std::filesystem;

namespace {

// Shortest text that reads back as the same double.
std::string num(double v) { return sbb::format_number(v); }

bool same_bits(double a, double b) { return std::bit_cast<uint64_t>(a) == std::bit_cast<uint64_t>(b); }

std::string name_at(const std::vector<std::string>& names, size_t k) {
  return k < names.size() ? " (" + names[k] + ")" : "";
}

// The host with `id` among `levels`, searched from the top: (level, index),
// or (-1, -1).
std::pair<int, int> locate(const std::vector<sbb::Level>& levels, int64_t id) {
  for (int l = static_cast<int>(levels.size()) - 1; l >= 0; --l) {
    int h = sbb::find_host(levels[static_cast<size_t>(l)], id);
    if (h >= 0) return {l, h};
  }
  return {-1, -1};
}

const char* set_name(EpisodeSet s) {
  switch (s) {
    case EpisodeSet::training: return "training";
    case EpisodeSet::validation: return "validation";
    case EpisodeSet::test: return "test";
  }
  return "?";
}

std::string describe_point(const sbb::Point& p, const std::vector<std::string>& names) {
  std::string out = "point " + std::to_string(p.id) + " (";
  for (size_t k = 0; k < names.size() && k < p.v.size(); ++k)
    out += (k ? ", " : "") + names[k] + "=" + num(p.v[k]);
  return out + ")";
}

}  // namespace

namespace {

// Host ids as sorted runs: "3-5, 9, 12-14" (ids of a level are rarely
// contiguous: hosts die and their ids are not reused).
std::string id_ranges(std::vector<int64_t> ids) {
  std::sort(ids.begin(), ids.end());
  std::string out;
  for (size_t i = 0; i < ids.size();) {
    size_t j = i;
    while (j + 1 < ids.size() && ids[j + 1] == ids[j] + 1) ++j;
    out += (out.empty() ? "" : ", ") + std::to_string(ids[i]);
    if (j > i) out += (j == i + 1 ? ", " : "-") + std::to_string(ids[j]);
    i = j + 1;
  }
  return out;
}

}  // namespace

std::string describe_levels(const std::vector<sbb::Level>& levels) {
  std::string out;
  for (size_t l = 0; l < levels.size(); ++l) {
    const auto& hosts = levels[l].hosts;
    out += (l ? "; " : "") + std::string("level ") + std::to_string(l) + ": ";
    if (hosts.empty()) {
      out += "no hosts";
    } else {
      std::vector<int64_t> ids;
      for (const auto& h : hosts) ids.push_back(h.id);
      out += std::to_string(hosts.size()) + " hosts, ids " + id_ranges(std::move(ids));
    }
  }
  return out;
}

double Divergence::size() const {
  if (!std::isfinite(logged) || !std::isfinite(replayed))
    return std::numeric_limits<double>::infinity();
  return std::fabs(logged - replayed);
}

std::vector<sbb::Level> stored_levels(const RunFile& file, std::string* source) {
  if (file.info().complete) {
    if (source) *source = "final levels";
    return file.final_levels();
  }
  std::optional<sbb::RunState> s = file.load_checkpoint();
  if (!s) {
    if (source) *source = "no checkpoint yet";
    return {};
  }
  if (source) *source = "checkpoint after generation " + std::to_string(s->generation);
  std::vector<sbb::Level> out = std::move(s->frozen);
  if (!s->current.hosts.empty()) out.push_back(std::move(s->current));
  return out;
}

// --- evaluate ---------------------------------------------------------------

namespace {

// Where a task runs: its plant and world, for the header of evaluate.
std::string plant_and_world(const std::string& plant, const std::string& world) {
  std::string out = plant.empty() ? "no plant option" : "plant " + plant;
  return out + ", world " + (world.empty() ? "(none)" : world);
}

// The legend name of a drawn path's segment: the level top-1 host deciding
// (a run with meta actions) or the atomic action.
std::string decision_label(int top, int64_t key, const std::vector<std::string>& actions) {
  if (top >= 1) return "level-" + std::to_string(top - 1) + " host " + std::to_string(key) + " deciding";
  const auto a = static_cast<size_t>(key);
  return a < actions.size() ? actions[a] : std::to_string(key);
}

std::string file_name(const std::string& path) { return fs::path(path).filename().string(); }

// A traced episode's raw states labelled by the decision in use, as
// episode_trajectory labels a logged one: the level-(top-1) host the top
// level chose (by id), or the atomic action of a level-0 host.
physics::Trajectory decision_trajectory(const sbb::EpisodeTrace& trace,
                                        const std::vector<sbb::Level>& levels, int top,
                                        const sbb::Task& task) {
  physics::Trajectory t;
  const std::vector<std::string> actions = task.action_names();
  std::map<int64_t, int> label_of;
  for (const sbb::TraceStep& s : trace.steps) {
    int64_t key = s.decision.action;
    if (top >= 1 && s.decision.levels >= 2) {
      const int idx = s.decision.choices[1].host;  // the top level's choice, a level top-1 host
      key = levels[static_cast<size_t>(top - 1)].hosts[static_cast<size_t>(idx)].id;
    }
    auto [it, added] = label_of.emplace(key, static_cast<int>(label_of.size()));
    if (added) t.label_names.push_back(decision_label(top, key, actions));
    t.states.push_back(s.raw_state);
    t.labels.push_back(it->second);
  }
  t.states.push_back(trace.final_raw_state);
  t.labels.push_back(t.labels.empty() ? -1 : t.labels.back());
  return t;
}

}  // namespace

namespace {

// One `sbb evaluate`, step by step: what each step decides, for the next.
struct Evaluation {
  // The run as evolved, and the task it is evaluated on (the same one
  // unless --plant or --world names another).
  std::unique_ptr<RunSetup> own, other;
  const RunSetup* setup = nullptr;
  std::string own_world, target_world;
  bool transferred = false;
  // The host.
  std::string source;  // where its levels come from
  std::vector<sbb::Level> levels;
  std::optional<ChampionRecord> champion;
  int64_t host_id = -1;
  int level = -1, index = -1;
  bool is_champion = false;  // compared with the stored results
  // The points and the results.
  std::vector<sbb::Point> points;
  std::string what;  // what the points are
  size_t skipped = 0;
  std::vector<sbb::Outcome> results;
  int solved = 0;
  double mean_G = 0.0;
  std::string diff;  // the first difference from the stored results ("" for none)

  const sbb::Task& task() const { return *setup->task; }
  bool is_the_champion() const { return champion && champion->host_id == host_id; }
};

void rebuild_tasks(const RunFile& file, const EvaluateOptions& o, Evaluation& ev) {
  ev.own = rebuild_run(file);
  if (!o.target.empty()) ev.other = rebuild_run(file, o.target);
  ev.setup = ev.other ? ev.other.get() : ev.own.get();
  ev.own_world = file_name(file.world_name());
  ev.target_world = o.target.world.empty() ? ev.own_world : file_name(ev.setup->world_file);
  ev.transferred = ev.other && (ev.other->plant != ev.own->plant ||
                                ev.task().world_text() != ev.own->task->world_text());
}

// The host: --host ID, else the champion of a complete run.
void find_host(const RunFile& file, const EvaluateOptions& o, bool custom, Evaluation& ev) {
  ev.levels = stored_levels(file, &ev.source);
  if (ev.levels.empty())
    throw std::runtime_error(o.run_file + ": holds no hosts yet (" + ev.source + ")");
  if (file.info().complete) ev.champion = file.champion();
  ev.host_id = o.host_id;
  if (ev.host_id < 0) {
    if (!ev.champion)
      throw std::runtime_error(o.run_file + ": the run is not complete, so it has no champion; "
                               "name a host with --host ID (" + ev.source + ": " +
                               describe_levels(ev.levels) + ")");
    ev.host_id = ev.champion->host_id;
  }
  std::tie(ev.level, ev.index) = locate(ev.levels, ev.host_id);
  if (ev.level < 0)
    throw std::runtime_error("host " + std::to_string(ev.host_id) + " is not in " + o.run_file +
                             " (" + ev.source + ": " + describe_levels(ev.levels) + ")");
  // Only the stored sets, on the run's own plant and world, have stored
  // results to compare with.
  ev.is_champion = !custom && !ev.transferred && ev.is_the_champion();
}

// The run's validation or test set, drawn on the run's own world and
// carried onto the target's (points that are no valid start there skipped).
void stored_set_points(const EvaluateOptions& o, Evaluation& ev) {
  const bool on_test = o.points == "test";
  const sbb::PointSet which = on_test ? sbb::PointSet::test : sbb::PointSet::validation;
  const sbb::EvaluationConfig& sets = ev.own->rc.evaluation;
  const int count = on_test ? sets.test : sets.validation;
  const std::vector<sbb::Point> drawn = ev.own->task->evaluation_set(which, count, sets.seed);
  std::string first_skip;
  for (const sbb::Point& p : drawn) {
    std::string why;
    std::optional<sbb::Point> q = ev.other ? ev.task().carry_evaluation_point(p, &why) : p;
    if (q) {
      ev.points.push_back(*q);
    } else if (ev.skipped++ == 0) {
      first_skip = describe_point(p, ev.task().point_names()) + ": " + why;
    }
  }
  ev.what = o.points + " set: " + std::to_string(drawn.size()) + " points, seed " +
            std::to_string(sets.seed);
  if (ev.skipped == 0) return;
  ev.what += ", " + std::to_string(ev.skipped) + " skipped: not valid starts on " +
             ev.target_world + " (first: " + first_skip +
             "); --points N draws N fresh valid starts there";
  if (ev.points.empty())
    throw std::runtime_error("none of the " + std::to_string(drawn.size()) + " points of the " +
                             o.points + " set is a valid start on " + ev.target_world +
                             " (first: " + first_skip + "); evaluate on fresh valid "
                             "starts there with --points N");
}

// The one start's episode again, step by step (--draw, --log), checked
// against its evaluation.
sbb::EpisodeTrace trace_start(const sbb::PolicyGraph& graph, sbb::EpisodePool& pool,
                              const Evaluation& ev) {
  sbb::EpisodeTrace trace;
  const sbb::Outcome again = sbb::run_episode(graph, ev.level, ev.index, pool.at(0), ev.points[0],
                                              ev.task().evaluation_mode(), nullptr, &trace);
  if (!(again == ev.results[0]))
    throw std::logic_error("the traced episode differs from its evaluation");
  return trace;
}

// --log: the one start's episode added to a scratch log (a TEST episode
// of the host, played as the test set's are: evaluation mode, no context).
void log_evaluation(const EvaluateOptions& o, const RunInfo& info, const sbb::PolicyGraph& graph,
                    sbb::EpisodePool& pool, const Evaluation& ev, std::ostream& err) {
  std::vector<const sbb::Level*> levels;
  for (const sbb::Level& l : ev.levels) levels.push_back(&l);
  EpisodeBatch batch(info.state_dim, info.raw_dim, info.path_levels);
  EpisodeInfo e;
  e.set = EpisodeSet::test;
  e.generation = info.generations;
  e.level = ev.level;
  e.host = ev.index;
  e.host_id = ev.host_id;
  e.point = ev.points[0];
  e.seed = 0;
  e.mode = ev.task().evaluation_mode();
  e.outcome = ev.results[0];
  batch.add(e, trace_start(graph, pool, ev), levels);
  const int64_t total = add_to_episode_log(o.log, batch, o.run_file);
  err << "added the episode to " << o.log << " (episode " << total - 1 << "; " << total
      << " in it)\n";
}

// --draw: a map of the starts, each solved or not; or, for one start, the
// same episode again step by step, coloured by the decision in use.
void draw_evaluation(const EvaluateOptions& o, const RunInfo& info, const sbb::PolicyGraph& graph,
                     sbb::EpisodePool& pool, const Evaluation& ev, std::ostream& err) {
  const sbb::Task& task = ev.task();
  physics::Trajectory t;
  if (ev.points.size() > 1) {
    int solved_here = 0;
    for (size_t p = 0; p < ev.points.size(); ++p) {
      t.marks.push_back({ev.points[p].v[0], ev.points[p].v[1], ev.results[p].solved});
      solved_here += ev.results[p].solved ? 1 : 0;
    }
    t.title = "host " + std::to_string(ev.host_id) + ": " + std::to_string(solved_here) + " of " +
              std::to_string(ev.points.size()) + " starts solved; " + ev.what;
  } else {
    const sbb::EpisodeTrace trace = trace_start(graph, pool, ev);
    const sbb::Outcome& again = ev.results[0];
    t = decision_trajectory(trace, ev.levels, ev.level, task);
    t.title = "host " + std::to_string(ev.host_id) + " from " +
              describe_point(ev.points[0], task.point_names()) + ": G " + num(again.G) +
              (again.solved ? ", solved" : ", not solved");
  }
  physics::find_domain(info.domain).draw_world(ev.setup->world_file, o.draw, &t);
  err << "wrote " << o.draw << "\n";
}

// The totals, and the comparison with the stored champion's results.
void summarize_results(const EvaluateOptions& o, Evaluation& ev) {
  double sum_G = 0;
  for (const sbb::Outcome& r : ev.results) {
    ev.solved += r.solved ? 1 : 0;
    sum_G += r.G;
  }
  ev.mean_G = ev.points.empty() ? 0.0 : sum_G / static_cast<double>(ev.points.size());
  if (!ev.is_champion) return;
  const bool on_test = o.points == "test";
  const sbb::SetResult& stored = on_test ? ev.champion->test : ev.champion->validation;
  const std::vector<sbb::Point>& stored_points =
      on_test ? ev.champion->test_points : ev.champion->validation_points;
  if (stored.outcomes.size() != ev.results.size() || stored_points.size() != ev.points.size()) {
    ev.diff = "the stored set has " + std::to_string(stored.outcomes.size()) + " points";
    return;
  }
  for (size_t p = 0; p < ev.results.size() && ev.diff.empty(); ++p) {
    if (stored_points[p].id != ev.points[p].id || stored_points[p].v != ev.points[p].v)
      ev.diff = "point " + std::to_string(p) + " is not the stored one";
    else if (!(stored.outcomes[p] == ev.results[p]))
      ev.diff = "point " + std::to_string(ev.points[p].id) + ": stored G " +
                num(stored.outcomes[p].G) + ", now " + num(ev.results[p].G);
  }
}

// The name of end reason `r` of `task`.
std::string reason_name(const std::vector<std::string>& reasons, int32_t r) {
  return r >= 0 && static_cast<size_t>(r) < reasons.size() ? reasons[static_cast<size_t>(r)]
                                                            : std::to_string(r);
}

void print_json(const EvaluateOptions& o, const RunInfo& info, const Evaluation& ev,
                std::ostream& out) {
  const std::vector<std::string> point_names = ev.task().point_names();
  const std::vector<std::string> reasons = ev.task().end_reasons();
  nlohmann::ordered_json rows = nlohmann::json::array();
  for (size_t p = 0; p < ev.points.size(); ++p) {
    const sbb::Outcome& r = ev.results[p];
    nlohmann::ordered_json values = nlohmann::json::array();
    for (size_t k = 0; k < point_names.size(); ++k) values.push_back(ev.points[p].v[k]);
    rows.push_back({{"point", ev.points[p].id}, {"values", values}, {"solved", r.solved},
                    {"G", r.G}, {"steps", r.steps}, {"raw_return", r.raw_return},
                    {"reason", reason_name(reasons, r.reason)}});
  }
  const nlohmann::ordered_json j = {
      {"run_file", o.run_file},
      {"run_name", info.run_name},
      {"domain", info.domain},
      {"seed", info.seed},
      {"levels_from", ev.source},
      {"host", ev.host_id},
      {"level", ev.level},
      {"index", ev.index},
      {"champion", ev.is_the_champion()},
      {"evolved_on", {{"plant", ev.own->plant}, {"world", ev.own_world}}},
      {"evaluated_on", {{"plant", ev.setup->plant}, {"world", ev.target_world}}},
      {"transfer", ev.transferred},
      {"points", ev.what},
      {"point_names", point_names},
      {"evaluated", ev.points.size()},
      {"skipped", ev.skipped},
      {"solved", ev.solved},
      {"mean_G", ev.mean_G},
      {"matches_stored",
       ev.is_champion ? nlohmann::json(ev.diff.empty()) : nlohmann::json(nullptr)},
      {"outcomes", rows}};
  out << j.dump(1) << "\n";
}

void print_csv(const EvaluateOptions& o, const RunInfo& info, const Evaluation& ev,
               std::ostream& out) {
  const std::vector<std::string> point_names = ev.task().point_names();
  const std::vector<std::string> reasons = ev.task().end_reasons();
  out << "# " << o.run_file << ": run \"" << info.run_name << "\", domain " << info.domain
      << ", seed " << info.seed << " (" << ev.source << ")\n";
  out << "# host " << ev.host_id << ": level " << ev.level << ", index " << ev.index
      << (ev.is_the_champion() ? ", the champion" : "") << "\n";
  out << "# evolved on " << plant_and_world(ev.own->plant, ev.own_world) << "; evaluated on "
      << plant_and_world(ev.setup->plant, ev.target_world)
      << (ev.transferred ? " (a transfer)" : " (the run's own)") << "\n";
  out << "# " << ev.what << "\n";
  out << "point";
  for (const std::string& n : point_names) out << "," << n;
  out << ",solved,G,steps,raw_return,reason\n";
  for (size_t p = 0; p < ev.points.size(); ++p) {
    const sbb::Outcome& r = ev.results[p];
    out << ev.points[p].id;
    for (size_t k = 0; k < point_names.size(); ++k) out << "," << num(ev.points[p].v[k]);
    out << "," << (r.solved ? 1 : 0) << "," << num(r.G) << "," << r.steps << ","
        << num(r.raw_return) << "," << reason_name(reasons, r.reason) << "\n";
  }
  out << "# solved " << ev.solved << " of " << ev.points.size() << ", mean G " << num(ev.mean_G)
      << "\n";
  if (ev.is_champion)
    out << "# matches the stored champion " << o.points << " results: "
        << (ev.diff.empty() ? "yes" : "NO (" + ev.diff + ")") << "\n";
}

}  // namespace

int evaluate_command(const EvaluateOptions& o, std::ostream& out, std::ostream& err,
                     const PointSource& custom) {
  try {
    if (!custom && o.points != "validation" && o.points != "test")
      throw std::runtime_error("--points must be validation or test, not \"" + o.points + "\"");
    RunFile file = RunFile::open(o.run_file);
    const RunInfo& info = file.info();
    if (const std::string w = bid_math_warning(o.run_file, info.bid_math); !w.empty())
      err << w << "\n";
    Evaluation ev;
    rebuild_tasks(file, o, ev);
    find_host(file, o, static_cast<bool>(custom), ev);
    if (custom)
      ev.points = custom(ev.task(), ev.what);
    else
      stored_set_points(o, ev);
    if (!o.draw.empty()) {
      const std::string ext = fs::path(o.draw).extension().string();
      if (ext != ".png" && ext != ".svg")
        throw std::runtime_error("--draw " + o.draw + ": expected an .png or .svg file name");
    }
    sbb::EpisodePool pool(ev.task(), sbb::resolve_threads(o.threads));
    const sbb::Level none;
    const sbb::PolicyGraph graph(ev.levels, none, file.shape());
    ev.results = sbb::evaluate_set(graph, ev.level, {ev.index}, ev.points,
                                   ev.task().evaluation_mode(), pool)[0];
    if (!o.draw.empty()) draw_evaluation(o, info, graph, pool, ev, err);
    if (!o.log.empty()) log_evaluation(o, info, graph, pool, ev, err);
    summarize_results(o, ev);
    if (o.json)
      print_json(o, info, ev, out);
    else
      print_csv(o, info, ev, out);
    if (ev.is_champion && !ev.diff.empty()) {
      if (o.json)
        err << "sbb evaluate: the stored champion " << o.points << " results differ: " << ev.diff
            << "\n";
      return kExitDiffers;
    }
    return kExitOk;
  } catch (const std::exception& e) {
    err << "sbb evaluate: error: " << e.what() << "\n";
    return kExitError;
  }
}

// --- replay -----------------------------------------------------------------

ReplayResult replay_episode(const RunFile& file, const RunSetup& setup, int64_t n, bool policy) {
  Replayer replayer(file, setup);
  return replayer.replay(file.episode(n), n, policy);
}

namespace {

// The first value of `now` whose bits differ from row `t` of `logged` (`dim`
// values a row), or its size if that differs.
std::optional<Divergence> compare_row(int64_t t, std::span<const double> now,
                                      const std::vector<double>& logged, size_t dim,
                                      const char* what, const std::vector<std::string>& names) {
  if (now.size() != dim)
    return Divergence{t, std::string(what) + " size", static_cast<double>(dim),
                      static_cast<double>(now.size())};
  for (size_t k = 0; k < dim; ++k) {
    const double was = logged[static_cast<size_t>(t) * dim + k];
    if (!same_bits(now[k], was))
      return Divergence{t, std::string(what) + "[" + std::to_string(k) + "]" + name_at(names, k),
                        was, now[k]};
  }
  return std::nullopt;
}

// The first part of the re-made decision `d` at step `t` that is not the
// logged one: at each level from `level` down, the host, the winning
// symbiont and its bid; then the atomic action.
std::optional<Divergence> compare_decision(const LoggedEpisode& e, int64_t t, int level,
                                           const sbb::Decision& d,
                                           const std::vector<sbb::Level>& levels, int action) {
  const auto row = static_cast<size_t>(t), L = static_cast<size_t>(e.path_levels);
  for (int l = level; l >= 0; --l) {
    const sbb::LevelChoice& c = d.choices[static_cast<size_t>(level - l)];
    const size_t k = row * L + static_cast<size_t>(l);
    const std::string at = "decision at level " + std::to_string(l) + ": ";
    const int64_t host_id = levels[static_cast<size_t>(l)].hosts[static_cast<size_t>(c.host)].id;
    if (host_id != e.path_host_id[k])
      return Divergence{t, at + "host id", static_cast<double>(e.path_host_id[k]),
                        static_cast<double>(host_id)};
    if (c.symbiont_id != e.path_symbiont[k])
      return Divergence{t, at + "winning symbiont id", static_cast<double>(e.path_symbiont[k]),
                        static_cast<double>(c.symbiont_id)};
    if (!same_bits(c.bid, e.path_bid[k])) return Divergence{t, at + "bid", e.path_bid[k], c.bid};
  }
  if (d.action != action)
    return Divergence{t, "action", static_cast<double>(action), static_cast<double>(d.action)};
  return std::nullopt;
}

// Step `t`'s reward and end flags against the log, and whether it ended
// the episode where the log did.
std::optional<Divergence> compare_step(const LoggedEpisode& e, int64_t t, const sbb::Step& s) {
  const auto row = static_cast<size_t>(t);
  if (!same_bits(s.reward, e.rewards[row])) return Divergence{t, "reward", e.rewards[row], s.reward};
  if (s.terminated != (e.terminated[row] != 0))
    return Divergence{t, "terminated", static_cast<double>(e.terminated[row]),
                      s.terminated ? 1.0 : 0.0};
  if (s.truncated != (e.truncated[row] != 0))
    return Divergence{t, "truncated", static_cast<double>(e.truncated[row]),
                      s.truncated ? 1.0 : 0.0};
  const int64_t N = e.info.length;
  if ((s.terminated || s.truncated) != (t + 1 == N))
    return Divergence{t + 1, "length", static_cast<double>(N), static_cast<double>(t + 1)};
  return std::nullopt;
}

std::optional<Divergence> compare_outcome(int64_t N, const sbb::Outcome& now,
                                          const sbb::Outcome& was) {
  if (!same_bits(now.G, was.G)) return Divergence{N, "outcome G", was.G, now.G};
  if (now.solved != was.solved)
    return Divergence{N, "outcome solved", static_cast<double>(was.solved),
                      static_cast<double>(now.solved)};
  if (now.steps != was.steps)
    return Divergence{N, "outcome steps", static_cast<double>(was.steps),
                      static_cast<double>(now.steps)};
  if (!same_bits(now.raw_return, was.raw_return))
    return Divergence{N, "outcome raw_return", was.raw_return, now.raw_return};
  if (now.reason != was.reason)
    return Divergence{N, "outcome reason", static_cast<double>(was.reason),
                      static_cast<double>(now.reason)};
  return std::nullopt;
}

}  // namespace

ReplayResult Replayer::replay(const LoggedEpisode& e, int64_t n, bool policy) {
  const RunFile& file = file_;
  const EpisodeInfo& info = e.info;
  const sbb::Task& task = *setup_.task;
  ReplayResult r;
  r.logged_steps = info.length;

  // The logged host, for --policy, in the levels stored in the file (its
  // decisions use its own level and those below).
  std::optional<sbb::PolicyGraph> graph;
  const sbb::Level none;
  int host = -1;
  if (policy) {
    if (!levels_loaded_) {
      levels_ = stored_levels(file, &source_);
      levels_loaded_ = true;
    }
    if (info.level < static_cast<int>(levels_.size()))
      host = sbb::find_host(levels_[static_cast<size_t>(info.level)], info.host_id);
    if (host < 0)
      throw std::runtime_error("host " + std::to_string(info.host_id) + " (level " +
                               std::to_string(info.level) + ") of episode " + std::to_string(n) +
                               " is not stored in " + file.path() + " (" + source_ +
                               "): only hosts of frozen levels and of the final population can be "
                               "re-run; replay without --policy to use the logged actions");
    graph.emplace(levels_, none, file.shape());
  }

  sbb::HostContext context = info.context;
  sbb::HostContext* ctx = nullptr;
  if (info.set == EpisodeSet::training) {
    ctx = &context;
    if (!info.context_known)
      r.notes.push_back("the host's context before this training episode was not logged; "
                        "replaying with an empty context (a domain whose episodes depend on it, "
                        "such as pinball's evaluation budget, may diverge)");
  }

  const std::vector<std::string> obs_names = task.state_names();
  const std::vector<std::string> raw_names = task.raw_state_names();
  const auto sd = static_cast<size_t>(e.state_dim), rd = static_cast<size_t>(e.raw_dim);
  std::unique_ptr<sbb::Episode> episode = task.make_episode();
  episode->reset(info.point, info.mode, ctx);

  const int64_t N = info.length;
  for (int64_t t = 0; t < N; ++t) {
    std::span<const double> obs = episode->observation();
    r.divergence = compare_row(t, obs, e.observations, sd, "observation", obs_names);
    if (!r.divergence)
      r.divergence = compare_row(t, episode->raw_state(), e.raw_states, rd, "raw_state", raw_names);
    const int action = e.actions[static_cast<size_t>(t)];
    if (!r.divergence && graph)
      r.divergence = compare_decision(e, t, info.level, graph->decide(info.level, host, obs.data()),
                                      levels_, action);
    if (r.divergence) return r;
    const sbb::Step s = episode->step(action);
    r.replayed_steps = t + 1;
    r.divergence = compare_step(e, t, s);
    if (r.divergence) return r;
  }
  r.divergence =
      compare_row(N, episode->observation(), e.observations, sd, "final observation", obs_names);
  if (!r.divergence)
    r.divergence =
        compare_row(N, episode->raw_state(), e.raw_states, rd, "final raw_state", raw_names);
  if (r.divergence) return r;
  r.outcome = episode->finish(ctx);
  r.divergence = compare_outcome(N, r.outcome, info.outcome);
  return r;
}

physics::Trajectory episode_trajectory(const LoggedEpisode& e, const sbb::Task& task) {
  physics::Trajectory t;
  const auto rd = static_cast<size_t>(e.raw_dim), L = static_cast<size_t>(e.path_levels);
  const size_t N = static_cast<size_t>(e.info.length);
  const int top = e.info.level;
  const std::vector<std::string> actions = task.action_names();
  std::map<int64_t, int> label_of;  // meta action (host id) or atomic action -> label
  std::vector<int> step_label(N);
  for (size_t k = 0; k < N; ++k) {
    const int64_t key = top >= 1 ? e.path_host_id[k * L + static_cast<size_t>(top - 1)] : e.actions[k];
    auto [it, added] = label_of.emplace(key, static_cast<int>(label_of.size()));
    if (added) t.label_names.push_back(decision_label(top, key, actions));
    step_label[k] = it->second;
  }
  for (size_t k = 0; k <= N; ++k) {
    t.states.emplace_back(e.raw_states.begin() + static_cast<std::ptrdiff_t>(k * rd),
                          e.raw_states.begin() + static_cast<std::ptrdiff_t>((k + 1) * rd));
    t.labels.push_back(N == 0 ? -1 : step_label[std::min(k, N - 1)]);
  }
  return t;
}

namespace {

// --video and --draw: refused before anything is replayed if they cannot
// be made (a wrong extension, no world file to draw on, no encoder).
void check_replay_outputs(const ReplayOptions& o, const RunInfo& info, const RunSetup& setup) {
  if (!o.video.empty()) {
    const std::string ext = fs::path(o.video).extension().string();
    if (ext != ".mp4" && ext != ".gif")
      throw std::runtime_error("--video: expected an .mp4 or .gif file, got \"" + o.video + "\"");
    if (!(o.fps > 0.0 && o.fps <= 1000.0))
      throw std::runtime_error("--fps: expected a number in (0, 1000], got " + num(o.fps));
    if (setup.world_file.empty())
      throw std::runtime_error("--video: the " + info.domain + " domain has no world file to draw on");
    find_ffmpeg();  // no encoder: say so before replaying
  }
  if (!o.draw.empty()) {
    const std::string ext = fs::path(o.draw).extension().string();
    if (ext != ".png" && ext != ".svg")
      throw std::runtime_error("--draw: expected an .png or .svg file, got \"" + o.draw + "\"");
    if (setup.world_file.empty())
      throw std::runtime_error("--draw: the " + info.domain + " domain has no world file to "
                               "draw on (run files of world-less domains cannot be drawn)");
  }
}

// The verdict: reproduced bit for bit, or the first divergence.
void print_replay(const ReplayOptions& o, const RunFile& file, const RunSetup& setup,
                  const ReplayResult& r, std::ostream& out) {
  out << "replayed " << (o.policy ? "the logged host's decisions" : "the logged actions")
      << " on the logged world"
      << (setup.world_file.empty() ? "" : " (" + fs::path(file.world_name()).filename().string() + ")")
      << ": ";
  if (r.identical()) {
    out << "every logged state reproduced bit for bit (" << r.logged_steps << " steps, "
        << r.logged_steps + 1 << " states" << (o.policy ? ", every decision" : "")
        << "); outcome G " << num(r.outcome.G) << (r.outcome.solved ? ", solved" : ", not solved")
        << "\n";
  } else {
    const Divergence& d = *r.divergence;
    out << "DIVERGED at step " << d.step << ": " << d.what << ": logged " << num(d.logged)
        << ", replayed " << num(d.replayed) << " (difference " << num(d.size()) << ")\n";
  }
}

// --draw: the episode on its world, coloured by the meta action in use,
// titled with the run, episode, point and outcome ("; " breaks lines).
void draw_replay(const ReplayOptions& o, const RunInfo& info, const RunSetup& setup,
                 const LoggedEpisode& e, const physics::Domain& domain, std::ostream& out) {
  const EpisodeInfo& i = e.info;
  physics::Trajectory t = episode_trajectory(e, *setup.task);
  const std::vector<std::string> reasons = setup.task->end_reasons();
  const auto reason = static_cast<size_t>(i.outcome.reason);
  t.title = info.run_name + " seed " + std::to_string(info.seed) + ", episode " +
            std::to_string(o.episode) + " (" + set_name(i.set) + "); " +
            describe_point(i.point, setup.task->point_names()) + "; host " +
            std::to_string(i.host_id) + " (level " + std::to_string(i.level) + "); " +
            std::to_string(i.length) + " steps, G " + num(i.outcome.G) + ", " +
            (i.outcome.solved ? "solved" : "not solved") +
            (reason < reasons.size() ? " (" + reasons[reason] + ")" : "");
  domain.draw_world(setup.world_file, o.draw, &t);
  out << "wrote " << o.draw << "\n";
}

// --video: the episode's frames, encoded in a temporary folder.
void film_replay(const ReplayOptions& o, const RunInfo& info, const RunSetup& setup,
                 const LoggedEpisode& e, const physics::Domain& domain, std::ostream& out) {
  const EpisodeFilm film = episode_film(e, *setup.task, episode_heading(info, o.episode, e.info));
  const fs::path dir = base::make_temp_folder("sbb-video-");
  try {
    write_video(domain, setup.world_file, film, dir, o.video, o.fps);
  } catch (...) {
    std::error_code ec;
    fs::remove_all(dir, ec);
    throw;
  }
  fs::remove_all(dir);
  out << "wrote " << o.video << " (" << film.frames() << " frames at " << num(o.fps) << " a second)\n";
}

}  // namespace

int replay_command(const ReplayOptions& o, std::ostream& out, std::ostream& err) {
  try {
    RunFile file = RunFile::open(o.run_file);
    const RunInfo& info = file.info();
    if (const std::string w = bid_math_warning(o.run_file, info.bid_math); !w.empty())
      err << w << "\n";
    if (o.episode < 0 || o.episode >= info.episodes)
      throw std::runtime_error("episode " + std::to_string(o.episode) + " is out of range: " +
                               o.run_file + " holds " +
                               (info.episodes == 0 ? std::string("no episodes")
                                                   : "episodes 0.." + std::to_string(info.episodes - 1)));
    std::unique_ptr<RunSetup> setup = rebuild_run(file);
    const physics::Domain& domain = physics::find_domain(info.domain);
    check_replay_outputs(o, info, *setup);
    const LoggedEpisode e = file.episode(o.episode);
    const EpisodeInfo& i = e.info;
    out << "episode " << o.episode << " of " << o.run_file << ": " << set_name(i.set)
        << " episode of host " << i.host_id << " (level " << i.level << ")";
    if (i.set == EpisodeSet::training) out << " in generation " << i.generation;
    out << ", " << describe_point(i.point, setup->task->point_names()) << ", " << i.length
        << " steps, G " << num(i.outcome.G) << (i.outcome.solved ? ", solved" : ", not solved")
        << "\n";
    const ReplayResult r = replay_episode(file, *setup, o.episode, o.policy);
    for (const std::string& note : r.notes) err << "sbb replay: note: " << note << "\n";
    print_replay(o, file, *setup, r, out);
    if (!o.draw.empty()) draw_replay(o, info, *setup, e, domain, out);
    if (!o.video.empty()) film_replay(o, info, *setup, e, domain, out);
    return r.identical() ? kExitOk : kExitDiffers;
  } catch (const std::exception& e) {
    err << "sbb replay: error: " << e.what() << "\n";
    return kExitError;
  }
}

std::string episode_heading(const RunInfo& run, int64_t n, const EpisodeInfo& episode) {
  return run.run_name + " seed " + std::to_string(run.seed) + ", episode " + std::to_string(n) +
         " (" + set_name(episode.set) + ")";
}

// --- export -----------------------------------------------------------------

int export_minari_command(const ExportOptions& o, std::ostream& out, std::ostream& err) {
  try {
    RunFile file = RunFile::open(o.run_file);
    MinariSummary s = export_minari(file, o.dir, o.episodes);
    out << "wrote " << s.episodes << " episodes (" << s.steps << " steps) to " << o.dir
        << " as Minari dataset " << s.dataset_id << "\n";
    return kExitOk;
  } catch (const std::exception& e) {
    err << "sbb export: error: " << e.what() << "\n";
    return kExitError;
  }
}

}  // namespace runfile
