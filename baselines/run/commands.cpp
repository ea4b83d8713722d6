// baselines/run/commands.cpp: the baseline learners' subcommands (see
// commands.h).
#include "baselines/run/commands.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <ostream>

#include "baselines/run/baseline_file.h"
#include "baselines/run/learner.h"
#include "physics/registry.h"
#include "sbb/run.h"

namespace baselines {

namespace {

// A TOML basic string holding `s`.
std::string toml_string(const std::string& s) {
  std::string o = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    o += c;
  }
  return o + "\"";
}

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

std::unique_ptr<Rebuilt> rebuild(const std::string& path) {
  auto r = std::make_unique<Rebuilt>();
  r->file = read_baseline_file(path);
  r->cfg = sbb::Config::from_string(r->file.config_toml, path + ":/config/toml");
  if (!r->file.world_text.empty()) {
    char tmpl[] = "/tmp/sbb-baseline-XXXXXX";
    if (!::mkdtemp(tmpl)) throw std::runtime_error("cannot create a temporary folder");
    r->dir = tmpl;
    const std::filesystem::path world =
        r->dir / std::filesystem::path(r->file.world_name).filename();
    std::ofstream(world) << r->file.world_text;
    r->cfg.set("domain.world=" + toml_string(world.string()));
  }
  r->task = physics::make_task(r->cfg);
  sbb::read_run_and_evaluation(r->cfg, *r->task, r->rc);
  learner_kind(r->cfg);
  r->learner = make_learner(r->file.learner, r->cfg, *r->task, r->file.seed);
  r->champion = r->learner->restore(r->file.policy_text, r->file.weights);
  return r;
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
        throw std::runtime_error(path + " exists: give another --out, or --overwrite it (a "
                                 "baseline run is not resumable)");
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
  auto t0 = std::chrono::steady_clock::now();
  BaselineResult r = learner->run(*task, rc.evaluation, rc.threads, o.quiet ? nullptr : &err);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.validation.outcomes.empty()) summary("champion: validation", r.validation, out);
  summary("test", r.test, out);
  out << "run \"" << rc.name << "\" seed " << rc.seed << " (" << kind << ", " << r.description.substr(0, r.description.find('\n'))
      << ") took " << seconds << " s\n";
  if (!path.empty()) {
    BaselineFile f;
    f.learner = kind;
    f.run_name = rc.name;
    f.domain = std::string(task->domain());
    f.seed = rc.seed;
    f.config_toml = cfg.to_toml();
    f.world_text = task->world_text();
    f.world_name = task->world_name();
    f.validation_points = r.validation_points;
    f.test_points = r.test_points;
    f.validation = r.validation;
    f.test = r.test;
    f.curve = r.curve;
    f.description = r.description;
    f.policy_text = r.policy_text;
    f.weights = r.weights;
    f.actions = task->num_actions();
    f.steps = r.steps;
    f.seconds = seconds;
    write_baseline_file(path, f, *task, o.version);
    out << "run file: " << path << "\n";
  }
  return 0;
}

int evaluate_command(const std::string& path, const std::string& points, int threads,
                     std::ostream& out, std::ostream& err) {
  std::unique_ptr<Rebuilt> r = rebuild(path);
  const bool test = points != "validation";
  const sbb::EvaluationConfig& ev = r->rc.evaluation;
  std::vector<sbb::Point> set = r->task->evaluation_set(
      test ? sbb::PointSet::test : sbb::PointSet::validation, test ? ev.test : ev.validation, ev.seed);
  SetOutcomes o = evaluate(*r->champion, *r->task, set, r->task->evaluation_mode(), threads);
  const std::vector<std::string> reasons = r->task->end_reasons();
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
  summary(test ? "test" : "validation", o, out);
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

int replay_command(const std::string& path, int64_t episode, const std::string& draw,
                   std::ostream& out, std::ostream& err) {
  std::unique_ptr<Rebuilt> r = rebuild(path);
  if (episode < 0 || static_cast<size_t>(episode) >= r->file.test_points.size())
    throw std::out_of_range(path + ": a baseline run file holds its champion's " +
                            std::to_string(r->file.test_points.size()) +
                            " test episodes; no episode " + std::to_string(episode));
  const auto n = static_cast<size_t>(episode);
  std::unique_ptr<sbb::Episode> ep = r->task->make_episode();
  std::unique_ptr<Actor> actor = r->champion->actor();
  std::vector<PlayedStep> trace;
  sbb::Outcome o = play(*actor, *ep, r->file.test_points[n], r->task->evaluation_mode(), &trace);
  const sbb::Outcome& logged = r->file.test.outcomes[n];
  out << "episode " << episode << " (champion, test point " << r->file.test_points[n].id << "): "
      << o.steps << " steps, G " << o.G << (o.solved ? ", solved" : "") << "\n";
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
  if (!(o == logged)) {
    err << path << ": episode " << episode << " did not reproduce the stored outcome (G "
        << logged.G << " -> " << o.G << ", steps " << logged.steps << " -> " << o.steps << ")\n";
    return 1;
  }
  out << "reproduced bit for bit\n";
  return 0;
}

}  // namespace baselines
