// experiments/runfile/recorder.cpp: RunRecorder and finish_run.
#include "experiments/runfile/recorder.h"

#include <stdexcept>

namespace runfile {

RunRecorder::RunRecorder(RunFile& file, const sbb::RunConfig& rc, sbb::RunObserver* next)
    : file_(file),
      checkpoint_every_(rc.checkpoint_every),
      log_training_every_(rc.log_training_every),
      next_(next) {}

void RunRecorder::on_phase_start(const sbb::RunState& s, const sbb::PhaseConfig& p) {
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

sbb::ChampionReport finish_run(RunFile& file, sbb::Learner& learner) {
  sbb::ChampionReport report = learner.select_champion();
  const sbb::Task& task = learner.task();
  const sbb::EvaluationConfig& ev = learner.config().evaluation;
  const std::vector<sbb::Point> validation =
      task.evaluation_set(sbb::PointSet::validation, ev.validation, ev.seed);
  const std::vector<sbb::Point> test = task.evaluation_set(sbb::PointSet::test, ev.test, ev.seed);
  const sbb::PolicyGraph graph = learner.graph();
  std::vector<sbb::Outcome> outcomes;
  std::vector<sbb::EpisodeTrace> traces = sbb::trace_set(
      graph, report.level, report.host, test, task.evaluation_mode(), learner.pool(), &outcomes);
  if (outcomes != report.test.outcomes)
    throw std::runtime_error("the champion's recorded test episodes do not reproduce its test "
                             "results: the domain is not deterministic");
  file.write_final(learner.state(), report, validation, test, traces);
  return report;
}

}  // namespace runfile
