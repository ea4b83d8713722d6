// baselines/run/baseline_file.cpp: baseline run files (see baseline_file.h),
// through the project's HDF5 helpers (experiments/runfile/h5.h).
#include "baselines/run/baseline_file.h"

#include <chrono>
#include <ctime>
#include <filesystem>
#include <stdexcept>

#include "experiments/runfile/h5.h"
#include "experiments/runfile/layout.h"

namespace baselines {

namespace h5 = runfile::h5;

namespace {

constexpr int64_t kLayoutVersion = 1;  // SBB's layout version; the shared records are the same

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

// As SBB's: `id`, and `v` with all kMaxPointDim values of every point.
void write_points(hid_t g, const std::vector<sbb::Point>& points) {
  std::vector<int64_t> id;
  std::vector<double> v;
  for (const sbb::Point& p : points) {
    id.push_back(p.id);
    v.insert(v.end(), p.v.begin(), p.v.end());
  }
  h5::create(g, "id", id, 0, runfile::once());
  h5::create(g, "v", v, static_cast<hsize_t>(sbb::kMaxPointDim), runfile::once());
}

std::vector<sbb::Point> read_points(hid_t g) {
  std::vector<int64_t> id = h5::read_all<int64_t>(g, "id");
  std::vector<double> v = h5::read_all<double>(g, "v");
  std::vector<sbb::Point> out(id.size());
  const size_t dim = id.empty() ? 0 : v.size() / id.size();
  for (size_t i = 0; i < id.size(); ++i) {
    out[i].id = id[i];
    for (size_t j = 0; j < dim && j < static_cast<size_t>(sbb::kMaxPointDim); ++j)
      out[i].v[j] = v[i * dim + j];
  }
  return out;
}

// SBB's champion columns (run_file.cpp write_results): point_id, G, solved,
// steps, raw_return, reason; attributes solved_count, mean_G.
void write_results(hid_t g, const SetOutcomes& r, const std::vector<sbb::Point>& points) {
  std::vector<int64_t> id;
  std::vector<double> G, raw;
  std::vector<uint8_t> solved;
  std::vector<int32_t> steps, reason;
  for (size_t i = 0; i < r.outcomes.size(); ++i) {
    const sbb::Outcome& o = r.outcomes[i];
    id.push_back(i < points.size() ? points[i].id : -1);
    G.push_back(o.G);
    solved.push_back(o.solved ? 1 : 0);
    steps.push_back(o.steps);
    raw.push_back(o.raw_return);
    reason.push_back(o.reason);
  }
  h5::create(g, "point_id", id, 0, runfile::once());
  h5::create(g, "G", G, 0, runfile::once());
  h5::create_bools(g, "solved", solved, runfile::once());
  h5::create(g, "steps", steps, 0, runfile::once());
  h5::create(g, "raw_return", raw, 0, runfile::once());
  h5::create(g, "reason", reason, 0, runfile::once());
  h5::set_attr(g, "solved_count", static_cast<int64_t>(r.solved));
  h5::set_attr(g, "mean_G", r.mean_G);
}

SetOutcomes read_results(hid_t g) {
  SetOutcomes r;
  std::vector<double> G = h5::read_all<double>(g, "G");
  std::vector<uint8_t> solved = h5::read_bools(g, "solved", 0, G.size());
  std::vector<int32_t> steps = h5::read_all<int32_t>(g, "steps");
  std::vector<double> raw = h5::read_all<double>(g, "raw_return");
  std::vector<int32_t> reason = h5::read_all<int32_t>(g, "reason");
  double sum = 0.0;
  for (size_t i = 0; i < G.size(); ++i) {
    sbb::Outcome o;
    o.G = G[i];
    o.solved = solved[i] != 0;
    o.steps = steps[i];
    o.raw_return = raw[i];
    o.reason = reason[i];
    r.outcomes.push_back(o);
    r.solved += o.solved ? 1 : 0;
    sum += o.G;
  }
  r.mean_G = G.empty() ? 0.0 : sum / static_cast<double>(G.size());
  return r;
}

}  // namespace

void write_baseline_file(const std::string& path, const BaselineFile& f, const sbb::Task& task,
                         const std::string& version) {
  if (std::filesystem::exists(path))
    throw std::runtime_error(path + ": exists; a run file is never overwritten");
  const std::string partial = path + ".partial";
  std::filesystem::remove(partial);
  const int point_dim = static_cast<int>(task.point_names().size());
  try {
    h5::Handle file = h5::create_file(partial);
    const hid_t root = file.id();
    h5::set_attr(root, "layout_version", kLayoutVersion);
    h5::set_attr(root, "program", "sbb-testbed");
    h5::set_attr(root, "program_version", version);
    h5::set_attr(root, "created_utc", utc_now());
    h5::set_attr(root, "run_name", f.run_name);
    h5::set_attr(root, "domain", f.domain);
    h5::set_attr(root, "seed", f.seed);
    h5::set_attr(root, "learner", f.learner);
    h5::set_bool_attr(root, "complete", true);
    {
      h5::Handle g = h5::create_group(root, "config");
      h5::write_string(g.id(), "toml", f.config_toml);
    }
    {
      h5::Handle g = h5::create_group(root, "world");
      h5::write_string(g.id(), "text", f.world_text);
      h5::set_attr(g.id(), "name", f.world_name);
    }
    {
      // As SBB's /task (registers 0: no programs).
      h5::Handle g = h5::create_group(root, "task");
      h5::set_attr(g.id(), "state_dim", static_cast<int64_t>(task.state_dim()));
      h5::set_attr(g.id(), "raw_dim", static_cast<int64_t>(task.raw_state_names().size()));
      h5::set_attr(g.id(), "point_dim", static_cast<int64_t>(point_dim));
      h5::set_attr(g.id(), "num_actions", static_cast<int64_t>(task.num_actions()));
      h5::set_attr(g.id(), "registers", int64_t{0});
      h5::write_strings(g.id(), "state_names", task.state_names());
      h5::write_strings(g.id(), "raw_state_names", task.raw_state_names());
      h5::write_strings(g.id(), "action_names", task.action_names());
      h5::write_strings(g.id(), "point_names", task.point_names());
      h5::write_strings(g.id(), "end_reasons", task.end_reasons());
    }
    // SBB's per-generation table does not apply: an empty /generations.
    h5::create_group(root, "generations");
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
    {
      h5::Handle g = h5::create_group(fin.id(), "validation_points");
      write_points(g.id(), f.validation_points);
    }
    {
      h5::Handle g = h5::create_group(fin.id(), "test_points");
      write_points(g.id(), f.test_points);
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
  } catch (const std::exception& e) {
    std::filesystem::remove(partial);
    throw std::runtime_error(path + ": cannot write the run file: " + e.what());
  }
  std::filesystem::rename(partial, path);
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
    {
      h5::Handle g = h5::open_group(root, "config");
      f.config_toml = h5::read_string(g.id(), "toml");
    }
    {
      h5::Handle g = h5::open_group(root, "world");
      f.world_text = h5::read_string(g.id(), "text");
      f.world_name = h5::attr_string(g.id(), "name");
    }
    {
      h5::Handle g = h5::open_group(root, "training_curve");
      f.curve.names = h5::links(g.id());
      for (const std::string& n : f.curve.names) f.curve.columns.push_back(h5::read_all<double>(g.id(), n));
    }
    h5::Handle fin = h5::open_group(root, "final");
    f.steps = h5::attr_int(fin.id(), "steps");
    f.seconds = h5::attr_double(fin.id(), "seconds");
    {
      h5::Handle g = h5::open_group(fin.id(), "validation_points");
      f.validation_points = read_points(g.id());
    }
    {
      h5::Handle g = h5::open_group(fin.id(), "test_points");
      f.test_points = read_points(g.id());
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
    throw std::runtime_error(path + ": not a complete baseline run file: " + e.what());
  }
  return f;
}

}  // namespace baselines
