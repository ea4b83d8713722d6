// runfile/baseline_file.cpp: baseline run files (see baseline_file.h),
// through the project's HDF5 helpers (runfile/h5.h).
#include "runfile/baseline_file.h"

#include <hdf5.h>
#include <filesystem>
#include <limits>
#include <optional>
#include <stdexcept>

#include "base/fs.h"
#include "runfile/episode_log.h"
#include "runfile/h5.h"
#include "runfile/layout.h"
#include "runfile/records.h"
#include "runfile/run_file.h"
#include "runfile/state_io.h"

namespace baselines {

namespace h5 = runfile::h5;
constexpr hsize_t kStepChunk = runfile::kStepChunkRows;

namespace {

// SBB's champion results (run_file.cpp): the point_outcome columns of
// records.h, attributes solved_count and mean_G.
void write_results(hid_t g, const SetOutcomes& r, const std::vector<sbb::Point>& points) {
  std::vector<sbb::PointOutcome> rows;
  for (size_t i = 0; i < r.outcomes.size(); ++i)
    rows.push_back({i < points.size() ? points[i].id : -1, r.outcomes[i]});
  runfile::write_table(g, runfile::point_outcome_columns(), runfile::Shape{}, rows, runfile::once());
  h5::set_attr(g, "solved_count", static_cast<int64_t>(r.solved));
  h5::set_attr(g, "mean_G", r.mean_G);
}

SetOutcomes read_results(hid_t g) {
  SetOutcomes r;
  for (const sbb::PointOutcome& p : runfile::read_table(g, runfile::point_outcome_columns()))
    r.outcomes.push_back(p.outcome);
  r.solved = static_cast<int>(h5::attr_int(g, "solved_count"));
  r.mean_G = h5::attr_double(g, "mean_G");
  return r;
}

// /checkpoint: attribute `done`, groups reals/, words/, texts/ with one
// dataset per named array.
void write_checkpoint(hid_t root, const LearnerCheckpoint& c) {
  h5::Handle g = h5::create_group(root, "checkpoint");
  h5::set_attr(g.id(), "done", c.done);
  h5::Handle r = h5::create_group(g.id(), "reals");
  for (const auto& [name, v] : c.reals) h5::create(r.id(), name, v, 0, runfile::once());
  h5::Handle w = h5::create_group(g.id(), "words");
  for (const auto& [name, v] : c.words) h5::create(w.id(), name, v, 0, runfile::once());
  h5::Handle t = h5::create_group(g.id(), "texts");
  for (const auto& [name, v] : c.texts) h5::write_strings(t.id(), name, v);
}

LearnerCheckpoint read_checkpoint(hid_t root) {
  LearnerCheckpoint c;
  h5::Handle g = h5::open_group(root, "checkpoint");
  c.done = h5::attr_int(g.id(), "done");
  h5::Handle r = h5::open_group(g.id(), "reals");
  for (const std::string& n : h5::links(r.id())) c.reals[n] = h5::read_all<double>(r.id(), n);
  h5::Handle w = h5::open_group(g.id(), "words");
  for (const std::string& n : h5::links(w.id())) c.words[n] = h5::read_all<uint64_t>(w.id(), n);
  h5::Handle t = h5::open_group(g.id(), "texts");
  for (const std::string& n : h5::links(t.id())) c.texts[n] = h5::read_strings(t.id(), n);
  return c;
}

// The champion's test episodes in the run files' episode log (one level:
// the decision path is the atomic action alone, hosts -1); a continuous
// action is logged as action -1 with its value in /steps/continuous_action.
void write_episode_log(hid_t root, const BaselineFile& f, const sbb::Task& task,
                       const sbb::EvaluationConfig& ev) {
  const int state_dim = task.state_dim();
  const int raw_dim = static_cast<int>(task.raw_state_names().size());
  runfile::create_episode_log(root, state_dim, raw_dim, 1, task.observation_is_raw_state());
  if (f.test_episodes.empty()) return;
  runfile::EpisodeBatch batch(state_dim, raw_dim, 1);
  std::vector<double> continuous;
  bool any_continuous = false;
  for (const TracedEpisode& te : f.test_episodes) {
    sbb::EpisodeTrace trace;
    for (const PlayedStep& ps : te.steps) {
      sbb::TraceStep ts;
      ts.observation = ps.observation;
      ts.raw_state = ps.raw_state;
      ts.decision.action = ps.action.continuous ? -1 : ps.action.index;
      ts.decision.levels = 1;
      ts.decision.choices[0] = {-1, -1, std::numeric_limits<double>::quiet_NaN()};
      ts.step = ps.step;
      trace.steps.push_back(std::move(ts));
      continuous.push_back(ps.action.continuous ? ps.action.value
                                                : std::numeric_limits<double>::quiet_NaN());
      any_continuous = any_continuous || ps.action.continuous;
    }
    trace.final_observation = te.final_observation;
    trace.final_raw_state = te.final_raw_state;
    runfile::EpisodeInfo info;
    info.set = runfile::EpisodeSet::test;
    info.generation = f.trained;
    info.level = 0;
    info.host = -1;
    info.host_id = -1;
    info.point = f.test_points.at(te.point);
    info.seed = ev.seed;
    info.mode = task.evaluation_mode();
    info.outcome = f.test.outcomes.at(te.point);
    batch.add(info, trace, {});
  }
  batch.append_to(root);
  if (any_continuous) {
    h5::Handle st = h5::open_group(root, "steps");
    h5::create(st.id(), "continuous_action", continuous, 0, {kStepChunk, runfile::kDeflateLevel});
    const std::optional<sbb::ContinuousAction> ca = task.continuous_action();
    h5::set_attr(st.id(), "continuous_action_name", ca ? ca->name : std::string("value"));
    h5::set_attr(st.id(), "continuous_action_unit", ca ? ca->unit : std::string(""));
  }
}

}  // namespace

namespace {

// What every version of the file holds: the root attributes, /config,
// /world, /task (as SBB's, with no registers: no programs) and an empty
// /generations (SBB's per-generation table does not apply).
void write_header(hid_t root, const BaselineFile& f, const sbb::Task& task,
                  const std::string& version) {
  h5::set_attr(root, "layout_version", runfile::kLayoutVersion);
  h5::set_attr(root, "program", runfile::kProgramName);
  h5::set_attr(root, "program_version", version);
  h5::set_attr(root, "created_utc", runfile::utc_now());
  runfile::write_provenance(root, task.engines());
  h5::set_attr(root, "run_name", f.run_name);
  h5::set_attr(root, "domain", f.domain);
  h5::set_attr(root, "seed", f.seed);
  h5::set_attr(root, "learner", f.learner);
  h5::set_bool_attr(root, "complete", f.complete);
  {
    h5::Handle g = h5::create_group(root, "config");
    h5::write_string(g.id(), "toml", f.config_toml);
  }
  {
    h5::Handle g = h5::create_group(root, "world");
    h5::write_string(g.id(), "text", f.world_text);
    h5::set_attr(g.id(), "name", f.world_name);
  }
  runfile::write_task(root, task, 0);  // as SBB's, with no registers: no programs
  h5::create_group(root, "generations");
}

// A complete run's /training_curve and /final: the sets, the champion's
// results and its policy.
void write_final_part(hid_t root, const BaselineFile& f) {
  {
    // The x axis first, then the series, in creation order.
    h5::Handle g = h5::create_group(root, "training_curve");
    for (size_t c = 0; c < f.curve.names.size(); ++c)
      h5::create(g.id(), f.curve.names[c], f.curve.columns[c], 0, runfile::once());
  }
  h5::Handle fin = h5::create_group(root, "final");
  h5::set_attr(fin.id(), "levels", int64_t{0});
  h5::create_group(fin.id(), "levels");
  h5::set_attr(fin.id(), "steps", f.steps);
  h5::set_attr(fin.id(), "seconds", f.seconds);
  h5::set_attr(fin.id(), "trained", f.trained);
  {
    h5::Handle g = h5::create_group(fin.id(), "validation_points");
    runfile::write_points(g.id(), f.validation_points);
  }
  {
    h5::Handle g = h5::create_group(fin.id(), "test_points");
    runfile::write_points(g.id(), f.test_points);
  }
  {
    h5::Handle c = h5::create_group(fin.id(), "champion");
    h5::set_attr(c.id(), "level", int64_t{-1});
    h5::set_attr(c.id(), "host", int64_t{-1});
    h5::set_attr(c.id(), "host_id", int64_t{-1});
    h5::Handle v = h5::create_group(c.id(), "validation");
    write_results(v.id(), f.validation, f.validation_points);
    h5::Handle t = h5::create_group(c.id(), "test");
    write_results(t.id(), f.test, f.test_points);
  }
  {
    h5::Handle g = h5::create_group(fin.id(), "policy");
    h5::set_attr(g.id(), "learner", f.learner);
    h5::write_string(g.id(), "description", f.description);
    h5::write_string(g.id(), "program", f.policy_text);
    h5::set_attr(g.id(), "actions", static_cast<int64_t>(f.actions));
    h5::create(g.id(), "weights", f.weights, 0, runfile::once());
  }
}

}  // namespace

void write_baseline_file(const std::string& path, const BaselineFile& f, const sbb::Task& task,
                         const sbb::EvaluationConfig& ev, const std::string& version) {
  const std::string partial = path + ".partial";
  std::filesystem::remove(partial);
  try {
    h5::Handle file = h5::create_file(partial);
    const hid_t root = file.id();
    write_header(root, f, task, version);
    if (f.checkpoint && !f.complete) write_checkpoint(root, *f.checkpoint);
    if (!f.complete) {
      runfile::create_episode_log(root, task.state_dim(),
                                  static_cast<int>(task.raw_state_names().size()), 1,
                                  task.observation_is_raw_state());
    } else {
      write_final_part(root, f);
      write_episode_log(root, f, task, ev);
    }
    file.close("close " + partial);
  } catch (const std::exception& e) {
    std::filesystem::remove(partial);
    throw std::runtime_error(path + ": cannot write the run file: " + e.what());
  }
  base::rename_durably(partial, path);
}

bool is_baseline_file(const std::string& path) {
  if (!h5::is_hdf5(path)) return false;
  h5::Handle file = h5::open_file(path, false);
  if (!h5::has_attr(file.id(), "learner")) return false;
  return h5::attr_string(file.id(), "learner") != "sbb";
}

BaselineFile read_baseline_file(const std::string& path) {
  BaselineFile f;
  try {
    h5::Handle file = h5::open_file(path, false);
    const hid_t root = file.id();
    f.learner = h5::attr_string(root, "learner");
    f.run_name = h5::attr_string(root, "run_name");
    f.domain = h5::attr_string(root, "domain");
    f.seed = h5::attr_uint(root, "seed");
    f.bid_math = runfile::stored_bid_math(root);
    const int64_t version = h5::attr_int(root, "layout_version");
    if (version != runfile::kLayoutVersion)
      throw std::runtime_error("run file layout version " + std::to_string(version) +
                               "; this build reads version " +
                               std::to_string(runfile::kLayoutVersion) + " only");
    f.complete = h5::attr_bool(root, "complete");
    {
      h5::Handle g = h5::open_group(root, "config");
      f.config_toml = h5::read_string(g.id(), "toml");
    }
    {
      h5::Handle g = h5::open_group(root, "world");
      f.world_text = h5::read_string(g.id(), "text");
      f.world_name = h5::attr_string(g.id(), "name");
    }
    if (!f.complete) {
      if (h5::exists(root, "checkpoint")) f.checkpoint = read_checkpoint(root);
      return f;
    }
    {
      h5::Handle g = h5::open_group(root, "training_curve");
      f.curve.names = h5::links(g.id());
      for (const std::string& n : f.curve.names) f.curve.columns.push_back(h5::read_all<double>(g.id(), n));
    }
    h5::Handle fin = h5::open_group(root, "final");
    f.steps = h5::attr_int(fin.id(), "steps");
    f.seconds = h5::attr_double(fin.id(), "seconds");
    f.trained = h5::attr_int(fin.id(), "trained");
    {
      h5::Handle g = h5::open_group(fin.id(), "validation_points");
      f.validation_points = runfile::read_points(g.id());
    }
    {
      h5::Handle g = h5::open_group(fin.id(), "test_points");
      f.test_points = runfile::read_points(g.id());
    }
    {
      h5::Handle v = h5::open_group(fin.id(), "champion/validation");
      f.validation = read_results(v.id());
      h5::Handle t = h5::open_group(fin.id(), "champion/test");
      f.test = read_results(t.id());
    }
    {
      h5::Handle g = h5::open_group(fin.id(), "policy");
      f.description = h5::read_string(g.id(), "description");
      f.policy_text = h5::read_string(g.id(), "program");
      f.actions = static_cast<int>(h5::attr_int(g.id(), "actions"));
      f.weights = h5::read_all<double>(g.id(), "weights");
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": not a baseline run file of this build: " + e.what());
  }
  return f;
}

std::vector<double> read_continuous_actions(const std::string& path, int64_t first,
                                            int64_t count) {
  h5::Handle f = h5::open_file(path, false);
  if (!h5::exists(f.id(), "steps/continuous_action")) return {};
  h5::Handle st = h5::open_group(f.id(), "steps");
  return h5::read_rows<double>(st.id(), "continuous_action", static_cast<hsize_t>(first),
                               static_cast<hsize_t>(count));
}

}  // namespace baselines
