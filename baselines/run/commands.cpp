// baselines/run/commands.cpp: the baseline learners' subcommands (see
// commands.h).
#include "baselines/run/commands.h"

#include <algorithm>
#include <chrono>
#include <cstring>
#include <optional>
#include <span>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "base/fs.h"
#include "baselines/run/learner.h"
#include "physics/registry.h"
#include "runfile/baseline_file.h"
#include "runfile/episode_log.h"
#include "runfile/run_file.h"
#include "sbb/run.h"

namespace baselines {

namespace {

void summary(const char* what, const SetOutcomes& r, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line, "%s: %d/%zu solved, mean G %.4f\n", what, r.solved,
                r.outcomes.size(), r.mean_G);
  out << line;
}

// A run rebuilt from a baseline run file: its configuration, with the
// logged world written to a temporary folder, its task and learner.
struct Rebuilt {
  BaselineFile file;
  sbb::Config cfg = sbb::Config::from_string("", "empty");
  std::unique_ptr<sbb::Task> task;
  std::unique_ptr<BaselineLearner> learner;
  std::shared_ptr<const Policy> champion;
  sbb::RunConfig rc;
  std::filesystem::path dir;
  ~Rebuilt() {
    if (!dir.empty()) std::filesystem::remove_all(dir);
  }
};

// The configuration of a stored run with its logged world written to a
// temporary folder `dir` (removed by the caller); `world_name` keeps the
// original file name.
sbb::Config stored_config(const BaselineFile& f, const std::string& path,
                          std::filesystem::path& dir) {
  sbb::Config cfg = sbb::Config::from_string(f.config_toml, path + ":/config/toml");
  if (!f.world_text.empty()) {
    dir = base::make_temp_folder("sbb-baseline-");
    const std::filesystem::path world = dir / std::filesystem::path(f.world_name).filename();
    std::ofstream(world) << f.world_text;
    cfg.set("domain.world=" + base::toml_string(world.string()));
  }
  return cfg;
}

std::unique_ptr<Rebuilt> rebuild(const std::string& path) {
  auto r = std::make_unique<Rebuilt>();
  r->file = read_baseline_file(path);
  if (!r->file.complete)
    throw std::runtime_error(path + ": the run is not complete (continue it with sbb run --resume " +
                             path + ")");
  r->cfg = stored_config(r->file, path, r->dir);
  r->task = physics::make_task(r->cfg);
  sbb::read_run_and_evaluation(r->cfg, *r->task, r->rc);
  learner_kind(r->cfg);
  r->learner = make_learner(r->file.learner, r->cfg, *r->task, r->file.seed);
  r->champion = r->learner->restore(r->file.policy_text, r->file.weights);
  return r;
}

// The one writer of a baseline run file: an exclusive flock on PATH.lock,
// the lock SBB's run files and `sbb run --overwrite` take
// (runfile::remove_run_file), held while the run writes its file.
// No lock for a run without a file (`path` empty).
class FileLock {
 public:
  explicit FileLock(const std::string& path) {
    if (path.empty()) return;
    lock_.emplace(path + ".lock", /*remove_when_released=*/true);
    if (!lock_->held())
      throw std::runtime_error(path + ": in use by another writer (it holds " + lock_->path() + ")");
  }

 private:
  std::optional<base::FileLock> lock_;
};

// The champion's test episodes on the first rc.test_episodes test points
// (all for -1), step by step, each checked against its stored result.
std::vector<TracedEpisode> trace_test_episodes(const Policy& champion, const sbb::Task& task,
                                               const std::vector<sbb::Point>& test,
                                               const SetOutcomes& results, int test_episodes) {
  const size_t n = test_episodes < 0 ? test.size()
                                     : std::min(test.size(), static_cast<size_t>(test_episodes));
  std::vector<TracedEpisode> out(n);
  std::unique_ptr<sbb::Episode> ep = task.make_episode();
  std::unique_ptr<Actor> actor = champion.actor();
  for (size_t i = 0; i < n; ++i) {
    TracedEpisode& te = out[i];
    te.point = i;
    const sbb::Outcome o = play(*actor, *ep, test[i], task.evaluation_mode(), &te.steps);
    std::span<const double> obs = ep->observation(), raw = ep->raw_state();
    te.final_observation.assign(obs.begin(), obs.end());
    te.final_raw_state.assign(raw.begin(), raw.end());
    if (!(o == results.outcomes.at(i)))
      throw std::logic_error("the champion's traced test episode " + std::to_string(i) +
                             " differs from its evaluated result");
  }
  return out;
}

// Trains `learner` (from `from`, if given) with checkpoints into `path`,
// then writes the finished run file. `header` holds the file's identity.
int train_and_write(const BaselineFile& header, const std::string& path, const sbb::Task& task,
                    const sbb::RunConfig& rc, BaselineLearner& learner,
                    const LearnerCheckpoint* from, bool quiet, const std::string& version,
                    std::ostream& out, std::ostream& err) {
  auto t0 = std::chrono::steady_clock::now();
  CheckpointSink sink;
  if (!path.empty())
    sink = [&](const LearnerCheckpoint& c) {
      BaselineFile f = header;
      f.checkpoint = c;
      write_baseline_file(path, f, task, rc.evaluation, version);
    };
  BaselineResult r = learner.run(task, rc.evaluation, rc.threads, quiet ? nullptr : &err, from, sink);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.validation.outcomes.empty()) summary("champion: validation", r.validation, out);
  summary("test", r.test, out);
  out << "run \"" << rc.name << "\" seed " << rc.seed << " (" << header.learner << ", "
      << r.description.substr(0, r.description.find('\n')) << ") took " << seconds << " s\n";
  if (!path.empty()) {
    BaselineFile f = header;
    f.complete = true;
    f.validation_points = r.validation_points;
    f.test_points = r.test_points;
    f.validation = r.validation;
    f.test = r.test;
    f.curve = r.curve;
    f.description = r.description;
    f.policy_text = r.policy_text;
    f.weights = r.weights;
    f.actions = task.num_actions();
    f.steps = r.steps;
    f.seconds = seconds;
    f.trained = r.curve.columns.empty() ? 0 : static_cast<int64_t>(r.curve.columns[0].size());
    f.test_episodes = trace_test_episodes(*r.champion, task, r.test_points, r.test, rc.test_episodes);
    write_baseline_file(path, f, task, rc.evaluation, version);
    out << "run file: " << path << "\n";
  }
  return 0;
}

}  // namespace

int run_command(sbb::Config cfg, const std::string& kind, const RunCommandOptions& o,
                void (*remove_existing)(const std::string&), std::ostream& out,
                std::ostream& err) {
  if (learner_kind(cfg) != kind)
    throw std::invalid_argument("baselines::run_command: [learner] kind is not \"" + kind + "\"");
  std::unique_ptr<sbb::Task> task = physics::make_task(cfg);
  sbb::RunConfig rc;
  sbb::read_run_and_evaluation(cfg, *task, rc);
  std::unique_ptr<BaselineLearner> learner =
      make_learner(kind, cfg, *task, rc.seed, o.generation_cap);
  cfg.root().finish();
  if (o.dry_run) {
    out << cfg.to_toml() << "\n";
    return 0;
  }
  const std::string path = sbb::expand_run_pattern(rc.out, rc.name, rc.seed);
  if (!path.empty()) {
    if (std::filesystem::exists(path)) {
      if (!o.overwrite)
        throw std::runtime_error(runfile::existing_run_file_error(path));
      remove_existing(path);
    }
    std::filesystem::path parent = std::filesystem::path(path).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
  }
  if (!o.quiet) {
    out << "# effective configuration of " << o.config_name << "\n" << cfg.to_toml() << "\n\n";
    out.flush();
    err << "running \"" << rc.name << "\" (" << kind << ") on " << sbb::resolve_threads(rc.threads)
        << " thread(s)" << (path.empty() ? std::string() : ", run file " + path) << "\n";
  }
  BaselineFile header;
  header.learner = kind;
  header.run_name = rc.name;
  header.domain = std::string(task->domain());
  header.seed = rc.seed;
  header.config_toml = cfg.to_toml();
  header.world_text = task->world_text();
  header.world_name = task->world_name();
  FileLock lock(path);
  // The run's start: an incomplete file without a checkpoint (a resume of
  // it starts afresh).
  if (!path.empty()) write_baseline_file(path, header, *task, rc.evaluation, o.version);
  return train_and_write(header, path, *task, rc, *learner, nullptr, o.quiet, o.version, out, err);
}

int resume_command(const std::string& path, const ResumeOptions& o, std::ostream& out,
                   std::ostream& err) {
  FileLock lock(path);
  BaselineFile header = read_baseline_file(path);
  if (header.complete)
    throw std::runtime_error(path + ": the run is complete; there is nothing to resume "
                             "(evaluate or replay it, or start a new run)");
  runfile::check_same_bid_math(path, header.bid_math);
  std::optional<LearnerCheckpoint> from = header.checkpoint;
  header.checkpoint.reset();
  std::filesystem::path dir;
  struct Cleanup {
    std::filesystem::path& d;
    ~Cleanup() {
      std::error_code ec;
      if (!d.empty()) std::filesystem::remove_all(d, ec);
    }
  } cleanup{dir};
  sbb::Config cfg = stored_config(header, path, dir);
  std::unique_ptr<sbb::Task> task = physics::make_task(cfg);
  // The task holds the world now: the copy goes before the long training, so
  // that a killed resume leaves nothing in $TMPDIR.
  if (!dir.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
    dir.clear();
  }
  sbb::RunConfig rc;
  sbb::read_run_and_evaluation(cfg, *task, rc);
  if (learner_kind(cfg) != header.learner)
    throw std::runtime_error(path + ": its configuration's [learner] kind is not \"" +
                             header.learner + "\" (damaged file)");
  std::unique_ptr<BaselineLearner> learner = make_learner(header.learner, cfg, *task, rc.seed);
  if (o.threads >= 0) rc.threads = o.threads;
  if (!o.quiet)
    err << "resuming " << path << " (" << header.learner << ") after "
        << learner->describe_progress(from ? from->done : 0) << "\n";
  return train_and_write(header, path, *task, rc, *learner, from ? &*from : nullptr, o.quiet,
                         o.version, out, err);
}

int evaluate_command(const std::string& path, const std::string& points, int threads,
                     const PointSource& custom, std::ostream& out, std::ostream& err) {
  std::unique_ptr<Rebuilt> r = rebuild(path);
  if (const std::string w = runfile::bid_math_warning(path, r->file.bid_math); !w.empty())
    err << w << "\n";
  const bool test = points != "validation";
  const sbb::EvaluationConfig& ev = r->rc.evaluation;
  std::string what;
  std::vector<sbb::Point> set =
      custom ? custom(*r->task, what)
             : r->task->evaluation_set(test ? sbb::PointSet::test : sbb::PointSet::validation,
                                       test ? ev.test : ev.validation, ev.seed);
  SetOutcomes o = evaluate(*r->champion, *r->task, set, r->task->evaluation_mode(), threads);
  const std::vector<std::string> reasons = r->task->end_reasons();
  if (custom) out << "# " << what << "\n";
  out << "point,G,solved,steps,reason\n";
  for (size_t i = 0; i < set.size(); ++i) {
    char line[160];
    const sbb::Outcome& e = o.outcomes[i];
    std::snprintf(line, sizeof line, "%lld,%.17g,%d,%d,%s\n", static_cast<long long>(set[i].id),
                  e.G, e.solved ? 1 : 0, e.steps,
                  e.reason >= 0 && static_cast<size_t>(e.reason) < reasons.size()
                      ? reasons[static_cast<size_t>(e.reason)].c_str() : "?");
    out << line;
  }
  summary(custom ? "points" : test ? "test" : "validation", o, out);
  if (custom) {
    err << "(" << what << ": no stored results to compare with)\n";
    return 0;
  }
  const SetOutcomes& stored = test ? r->file.test : r->file.validation;
  if (stored.outcomes.empty()) {
    err << "(" << r->file.learner << " stores no " << points << " results to compare with)\n";
    return 0;
  }
  if (stored.outcomes != o.outcomes) {
    err << path << ": the " << points << " results differ from those stored\n";
    return 1;
  }
  err << "reproduced the stored " << points << " results of the champion\n";
  return 0;
}

namespace {

// The first difference between a logged episode and the same episode
// played again ("" if none): every step's observation, raw state, action,
// reward, ends, the final state and the outcome, bit for bit.
std::string first_difference(const runfile::LoggedEpisode& e, const std::vector<double>& logged_values,
                             const std::vector<PlayedStep>& trace, std::span<const double> final_obs,
                             std::span<const double> final_raw, const sbb::Outcome& o) {
  auto same = [](double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; };
  auto at = [](int64_t t, const char* what) {
    return "step " + std::to_string(t) + ": " + what;
  };
  const auto sd = static_cast<size_t>(e.state_dim), rd = static_cast<size_t>(e.raw_dim);
  if (static_cast<int64_t>(trace.size()) != e.info.length)
    return "length: logged " + std::to_string(e.info.length) + " steps, replayed " +
           std::to_string(trace.size());
  for (size_t t = 0; t < trace.size(); ++t) {
    const PlayedStep& s = trace[t];
    const auto it = static_cast<int64_t>(t);
    if (s.observation.size() != sd || s.raw_state.size() != rd) return at(it, "state sizes");
    for (size_t j = 0; j < sd; ++j)
      if (!same(e.observations[t * sd + j], s.observation[j])) return at(it, "observation");
    for (size_t j = 0; j < rd; ++j)
      if (!same(e.raw_states[t * rd + j], s.raw_state[j])) return at(it, "raw state");
    if (e.actions[t] != (s.action.continuous ? -1 : s.action.index)) return at(it, "action");
    if (s.action.continuous && (t >= logged_values.size() || !same(logged_values[t], s.action.value)))
      return at(it, "continuous action");
    if (!same(e.rewards[t], s.step.reward)) return at(it, "reward");
    if ((e.terminated[t] != 0) != s.step.terminated || (e.truncated[t] != 0) != s.step.truncated)
      return at(it, "terminated/truncated");
  }
  const size_t n = trace.size();
  for (size_t j = 0; j < sd; ++j)
    if (!same(e.observations[n * sd + j], final_obs[j])) return "final observation";
  for (size_t j = 0; j < rd; ++j)
    if (!same(e.raw_states[n * rd + j], final_raw[j])) return "final raw state";
  if (!(o == e.info.outcome)) return "outcome";
  return "";
}

}  // namespace

int replay_command(const std::string& path, int64_t episode, const std::string& draw,
                   std::ostream& out, std::ostream& err) {
  std::unique_ptr<Rebuilt> r = rebuild(path);
  runfile::EpisodeReader log(path);
  runfile::LoggedEpisode e;
  try {
    e = log.read(episode);
  } catch (const std::out_of_range& x) {
    throw std::out_of_range(path + ": " + x.what() + " (the champion's test episodes on the first " +
                            "[run] test_episodes test points are logged)");
  }
  // A continuous action's logged values (tree GP's steering).
  const std::vector<double> values = read_continuous_actions(path, e.info.start, e.info.length);
  std::unique_ptr<sbb::Episode> ep = r->task->make_episode();
  std::unique_ptr<Actor> actor = r->champion->actor();
  std::vector<PlayedStep> trace;
  const sbb::Outcome o = play(*actor, *ep, e.info.point, e.info.mode, &trace);
  out << "episode " << episode << " (champion, test point " << e.info.point.id << "): " << o.steps
      << " steps, G " << o.G << (o.solved ? ", solved" : "") << "\n";
  if (!draw.empty()) {
    physics::Trajectory t;
    const bool continuous = !trace.empty() && trace.front().action.continuous;
    t.label_names = continuous ? std::vector<std::string>{"steering"} : r->task->action_names();
    for (const PlayedStep& s : trace) {
      t.states.push_back(s.raw_state);
      t.labels.push_back(continuous ? 0 : s.action.index);
    }
    std::span<const double> last = ep->raw_state();
    t.states.emplace_back(last.begin(), last.end());
    t.labels.push_back(t.labels.empty() ? -1 : t.labels.back());
    const physics::Domain& d = physics::find_domain(std::string(r->task->domain()));
    d.draw_world(r->cfg.root().table("domain").string("world", ""), draw, &t);
    out << "wrote " << draw << "\n";
  }
  const std::string diff = first_difference(e, values, trace, ep->observation(), ep->raw_state(), o);
  if (!diff.empty()) {
    err << path << ": episode " << episode << " did not reproduce the log: " << diff << "\n";
    return 1;
  }
  out << "reproduced bit for bit (" << trace.size() << " steps)\n";
  return 0;
}

int info_command(const std::string& path, std::ostream& out) {
  const BaselineFile f = read_baseline_file(path);
  out << path << ": \"" << f.run_name << "\" seed " << f.seed << ", " << f.learner << " on "
      << f.domain << (f.world_name.empty() ? std::string() : " (" + f.world_name + ")") << ", "
      << (f.complete ? "complete" : "not complete") << "\n";
  if (!f.complete) {
    const char* unit = f.learner == "sarsa" ? "training episodes" : "generations";
    out << (f.checkpoint ? "checkpoint after " + std::to_string(f.checkpoint->done) + " " + unit
                         : std::string("no checkpoint yet"))
        << "; continue with sbb run --resume " << path << "\n";
    return 0;
  }
  out << "champion: " << f.description.substr(0, f.description.find('\n')) << "\n";
  if (!f.validation.outcomes.empty()) summary("validation", f.validation, out);
  summary("test", f.test, out);
  out << "training: " << f.trained << (f.learner == "sarsa" ? " episodes, " : " generations, ")
      << f.steps << " steps, " << f.seconds << " s\n";
  runfile::EpisodeReader log(path);
  out << "logged: " << log.episodes() << " test episodes, " << log.steps() << " steps\n";
  return 0;
}

sbb::RunConfig read_run_config(sbb::Config& cfg, const std::string& kind, const sbb::Task& task,
                               int64_t generation_cap) {
  if (learner_kind(cfg) != kind)
    throw std::invalid_argument("baselines::read_run_config: [learner] kind is not \"" + kind + "\"");
  sbb::RunConfig rc;
  sbb::read_run_and_evaluation(cfg, task, rc);
  make_learner(kind, cfg, task, rc.seed, generation_cap);
  return rc;
}

}  // namespace baselines
