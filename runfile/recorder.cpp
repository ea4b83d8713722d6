// runfile/recorder.cpp: RunRecorder and finish_run.
#include "runfile/recorder.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "runfile/state_io.h"

namespace runfile {

RunRecorder::RunRecorder(RunFile& file, const sbb::RunConfig& rc, sbb::RunObserver* next)
    : file_(file),
      checkpoint_every_(rc.checkpoint_every),
      log_training_every_(rc.log_training_every),
      record_training_points_(rc.record_training_points),
      next_(next) {}

void RunRecorder::on_phase_start(const sbb::RunState& s, const sbb::PhaseConfig& p) {
  // A new level freezes the current one, whose outcomes the learner is
  // about to clear. (Only the first phase may load levels: nothing evolved
  // is lost to a load.)
  if (record_training_points_ && p.level == sbb::PhaseConfig::LevelAction::new_level &&
      !s.current.hosts.empty()) {
    file_.record_training_points(s.level(), s.current, s.points);
    ++commits_;
  }
  if (next_) next_->on_phase_start(s, p);
}

void RunRecorder::on_generation(const sbb::RunState& s, const sbb::GenerationStats& st) {
  if (staged_) {  // training episodes that never came: write what we have
    file_.commit_generation(&*staged_, s, nullptr, staged_checkpoint_);
    ++commits_;
    staged_.reset();
  }
  const bool checkpoint = checkpoint_every_ > 0 && s.generation % checkpoint_every_ == 0;
  const bool records_follow = log_training_every_ > 0 && st.generation % log_training_every_ == 0;
  if (records_follow) {
    staged_ = st;
    staged_checkpoint_ = checkpoint;
  } else {
    file_.commit_generation(&st, s, nullptr, checkpoint);
    ++commits_;
  }
  if (next_) next_->on_generation(s, st);
}

void RunRecorder::on_training_records(const sbb::RunState& s,
                                      const std::vector<sbb::TrainingRecord>& records) {
  if (staged_ || !records.empty()) {
    file_.commit_generation(staged_ ? &*staged_ : nullptr, s, &records, staged_checkpoint_);
    ++commits_;
  }
  staged_.reset();
  staged_checkpoint_ = false;
  if (next_) next_->on_training_records(s, records);
}

void RunRecorder::checkpoint_now(const sbb::RunState& s) {
  file_.commit_generation(staged_ ? &*staged_ : nullptr, s, nullptr, true);
  ++commits_;
  staged_.reset();
  staged_checkpoint_ = false;
}

namespace {

// The steps finish_run takes, with the episodes each plays.
std::vector<EndOfRunStep> end_of_run_plan(const sbb::Learner& learner, size_t traced) {
  const sbb::RunConfig& rc = learner.config();
  const sbb::EvaluationConfig& ev = rc.evaluation;
  const std::vector<const sbb::Level*> levels = policy_levels(learner.state());
  std::vector<int64_t> hosts;
  for (const sbb::Level* l : levels) hosts.push_back(static_cast<int64_t>(l->hosts.size()));
  const int64_t top = hosts.empty() ? 0 : hosts.back();
  std::vector<EndOfRunStep> plan;
  plan.push_back({"selecting the champion from " + std::to_string(top) + " hosts on " +
                      std::to_string(ev.validation) + " validation points, then testing it",
                  top * ev.validation + ev.test});
  plan.push_back({"recording the champion's " + std::to_string(traced) + " test episodes",
                  static_cast<int64_t>(traced)});
  if (rc.record_host_tests) {
    int64_t all = 0;
    for (int64_t h : hosts) all += h;
    plan.push_back({"every host of every level on the test set, for [run] record_host_tests", all * ev.test});
  }
  if (rc.record_level_champions && hosts.size() > 1) {
    int64_t others = 0;
    for (size_t l = 0; l + 1 < hosts.size(); ++l) others += hosts[l];
    plan.push_back({"each lower level's champion on the validation set, for [run] record_level_champions",
                    others * ev.validation});
  }
  plan.push_back({"writing the final section of the run file", 0});
  return plan;
}

}  // namespace

sbb::ChampionReport finish_run(RunFile& file, sbb::Learner& learner,
                               const EndOfRunProgress& progress) {
  const sbb::Task& task = learner.task();
  const sbb::RunConfig& rc = learner.config();
  const sbb::EvaluationConfig& ev = rc.evaluation;
  const size_t traced_count =
      rc.test_episodes < 0 ? static_cast<size_t>(ev.test)
                           : std::min(static_cast<size_t>(ev.test), static_cast<size_t>(rc.test_episodes));
  const std::vector<EndOfRunStep> plan = end_of_run_plan(learner, traced_count);
  size_t step = 0;
  auto next_step = [&] {
    if (progress) progress(plan, step);
    ++step;
  };
  next_step();
  sbb::ChampionReport report = learner.select_champion();
  const std::vector<sbb::Point> validation =
      task.evaluation_set(sbb::PointSet::validation, ev.validation, ev.seed);
  const std::vector<sbb::Point> test = task.evaluation_set(sbb::PointSet::test, ev.test, ev.seed);
  const sbb::PolicyGraph graph = learner.graph();
  // The champion's step-level test episodes: the first test_episodes points.
  const size_t traced = rc.test_episodes < 0 ? test.size()
                                             : std::min(test.size(), static_cast<size_t>(rc.test_episodes));
  const std::vector<sbb::Point> traced_points(test.begin(), test.begin() + static_cast<std::ptrdiff_t>(traced));
  std::vector<sbb::Outcome> outcomes;
  next_step();
  std::vector<sbb::EpisodeTrace> traces =
      sbb::trace_set(graph, report.level, report.host, traced_points, task.evaluation_mode(),
                     learner.pool(), &outcomes);
  if (!std::equal(outcomes.begin(), outcomes.end(), report.test.outcomes.begin()))
    throw std::runtime_error("the champion's recorded test episodes do not reproduce its test "
                             "results: the domain is not deterministic");
  AnalysisRecords analysis;
  analysis.policy_tree = rc.record_policy_tree;
  if (rc.record_host_tests) {
    next_step();
    // Every host of every level, alone, on every test point.
    const std::vector<const sbb::Level*> levels = policy_levels(learner.state());
    for (size_t l = 0; l < levels.size(); ++l) {
      std::vector<int> hosts(levels[l]->hosts.size());
      std::iota(hosts.begin(), hosts.end(), 0);
      const std::vector<std::vector<sbb::Outcome>> r = sbb::evaluate_set(
          graph, static_cast<int>(l), hosts, test, task.evaluation_mode(), learner.pool());
      std::vector<HostPointOutcome> rows;
      for (size_t h = 0; h < r.size(); ++h)
        for (size_t p = 0; p < r[h].size(); ++p)
          rows.push_back({static_cast<int32_t>(h), static_cast<int32_t>(p), r[h][p]});
      analysis.host_tests.push_back(std::move(rows));
    }
  }
  if (rc.record_level_champions) {
    // Each level's own champion, by the same rule on the same set.
    const size_t levels = policy_levels(learner.state()).size();
    if (levels > 1) next_step();
    for (size_t l = 0; l < levels; ++l) {
      if (static_cast<int>(l) != report.level) {
        analysis.level_validation.push_back(learner.validate_level(static_cast<int>(l)));
        continue;
      }
      sbb::LevelValidation v;  // the champion's level: select_champion's own figures
      for (size_t h = 0; h < report.validation_solved.size(); ++h)
        v.hosts.push_back({{}, report.validation_solved[h], report.validation_mean_G[h]});
      v.champion = report.host;
      analysis.level_validation.push_back(std::move(v));
    }
  }
  next_step();
  const sbb::RunState& s = learner.state();
  if (rc.record_training_points && !s.current.hosts.empty())
    file.record_training_points(s.level(), s.current, s.points);
  file.write_final(s, report, validation, test, traces, analysis);
  next_step();  // all done
  return report;
}

}  // namespace runfile
