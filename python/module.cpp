// python/module.cpp: sbb_testbed._core, the pybind11 module under the Python
// package (docs/python.md). It re-implements nothing: every object wraps the
// project's own C++ code.
//
//   Task      a task built from a configuration's [domain] table by the
//             registry (physics::make_task), the way `sbb run` builds it;
//   Episode   one simulator of a Task (sbb::Episode): reset to a point, step
//             atomic or continuous actions, draw the current frame with the
//             domain's own drawing code (Domain::draw_world);
//   Batch     n simulators of one Task stepped together in C++ threads,
//             numpy arrays in and out, with Gymnasium's next-step autoreset;
//   Policy    a stored host of a run file (by default the champion) deciding
//             through sbb::PolicyGraph, as `sbb replay --policy` does.
//
// Errors: the C++ exceptions (sbb::ConfigError, worlds::WorldError,
// std::runtime_error) reach Python as RuntimeError with the CLI's message;
// an action outside the space is a ValueError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cairo.h>
#include <omp.h>

#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/fs.h"
#include "experiments/cli/commands.h"
#include "experiments/cli/run_setup.h"
#include "experiments/cli/video.h"
#include "physics/registry.h"
#include "runfile/run_file.h"
#include "base/config.h"
#include "sbb/environment.h"
#include "base/format.h"
#include "sbb/policy.h"
#include "sbb/population.h"
#include "base/rng.h"

namespace py = pybind11;
namespace fs = std::filesystem;

namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Array to_array(std::span<const double> v) {
  Array a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

// "0 = +x, 1 = +y, ..." : the meanings `sbb step` prints with a bad action.
std::string action_meanings(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i)
    s += (i ? ", " : "") + std::to_string(i) + " = " + names[i];
  return s;
}

// A fresh scratch folder under the system's temporary folder (TMPDIR).
fs::path scratch_dir() {
  return base::make_temp_folder("sbb-render-");
}

// Reads a PNG written by the drawing code into an H x W x 3 uint8 array.
py::array_t<uint8_t> png_to_rgb(const fs::path& png) {
  cairo_surface_t* s = cairo_image_surface_create_from_png(png.c_str());
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    throw std::runtime_error("cannot read the drawn frame " + png.string());
  }
  cairo_surface_flush(s);
  const int w = cairo_image_surface_get_width(s), h = cairo_image_surface_get_height(s);
  const int stride = cairo_image_surface_get_stride(s);
  const unsigned char* data = cairo_image_surface_get_data(s);
  py::array_t<uint8_t> out({h, w, 3});
  auto o = out.mutable_unchecked<3>();
  for (int y = 0; y < h; ++y) {
    const auto* row = reinterpret_cast<const uint32_t*>(data + static_cast<ptrdiff_t>(y) * stride);
    for (int x = 0; x < w; ++x) {
      // CAIRO_FORMAT_RGB24 / ARGB32: native-endian 0xAARRGGBB (the drawings
      // are opaque: alpha is 255, so the colours are not premultiplied).
      const uint32_t p = row[x];
      o(y, x, 0) = static_cast<uint8_t>((p >> 16) & 0xff);
      o(y, x, 1) = static_cast<uint8_t>((p >> 8) & 0xff);
      o(y, x, 2) = static_cast<uint8_t>(p & 0xff);
    }
  }
  cairo_surface_destroy(s);
  return out;
}

// --- Task ------------------------------------------------------------------

class Task {
 public:
  // `toml`: a configuration with a [domain] table; `source` names it in
  // errors. `world_file` is the world the drawing code loads ("" if none).
  Task(const std::string& toml, const std::string& source, std::string world_file)
      : world_file_(std::move(world_file)) {
    sbb::Config cfg = sbb::Config::from_string(toml, source);
    task_ = physics::make_task(cfg);
    domain_ = &physics::find_domain(task_->domain());
  }
  const sbb::Task& task() const { return *task_; }
  const physics::Domain& domain() const { return *domain_; }
  const std::string& world_file() const { return world_file_; }

  std::optional<py::tuple> continuous() const {
    std::optional<sbb::ContinuousAction> c = task_->continuous_action();
    if (!c) return std::nullopt;
    return py::make_tuple(c->name, c->unit, c->lo, c->hi);
  }
  int routine_index(const std::string& name) const { return index_of(task_->point_routines(), name, "point routine"); }
  int reward_index(const std::string& name) const { return index_of(task_->reward_modes(), name, "reward mode"); }

  // A training point of routine `routine`, drawn from `rng`: its values.
  std::vector<double> sample_point(int routine, sbb::Rng& rng) const {
    sbb::Point p = task_->sample_point(routine, rng);
    return {p.v.begin(), p.v.begin() + static_cast<ptrdiff_t>(task_->point_names().size())};
  }
  // The fixed validation or test set of `count` points under `seed`.
  std::vector<std::vector<double>> evaluation_set(const std::string& which, int count,
                                                  uint64_t seed) const {
    if (which != "validation" && which != "test")
      throw py::value_error("evaluation_set: expected \"validation\" or \"test\", got \"" + which + "\"");
    std::vector<std::vector<double>> out;
    const size_t d = task_->point_names().size();
    for (const sbb::Point& p : task_->evaluation_set(
             which == "validation" ? sbb::PointSet::validation : sbb::PointSet::test, count, seed))
      out.emplace_back(p.v.begin(), p.v.begin() + static_cast<ptrdiff_t>(d));
    return out;
  }

  sbb::Point make_point(const std::vector<double>& v) const {
    const size_t d = task_->point_names().size();
    if (v.size() != d) {
      std::string names;
      for (const std::string& n : task_->point_names()) names += (names.empty() ? "" : ", ") + n;
      throw py::value_error("a " + std::string(task_->domain()) + " point has " + std::to_string(d) +
                            " values (" + names + "), got " + std::to_string(v.size()));
    }
    sbb::Point p;
    std::copy(v.begin(), v.end(), p.v.begin());
    return p;
  }

  // Throws ValueError unless `action` is one of 0..n-1, with the message
  // `sbb step` gives for it: the domain's own check (Domain::step, run on
  // the episode's start `at` with the one action, stops at that check),
  // without its "--actions: entry 1: " prefix.
  void check_action(int64_t action, const sbb::Point& at) const {
    const int n = task_->num_actions();
    if (action >= 0 && action < n) return;
    std::string message = "action " + std::to_string(action) + " is not one of 0.." +
                          std::to_string(n - 1) + " (" + action_meanings(task_->action_names()) + ")";
    if (!world_file_.empty() && action >= INT32_MIN && action <= INT32_MAX) {
      physics::StepOptions o;
      o.world = world_file_;
      o.start = cli_start(at);
      o.actions = {static_cast<int>(action)};
      try {
        std::ostringstream sink;
        domain_->step(o, sink, sink);
      } catch (const std::exception& e) {
        const std::string what = e.what();
        const std::string prefix = "--actions: entry 1: ";
        if (what.rfind(prefix, 0) == 0) message = what.substr(prefix.size());
      }
    }
    throw py::value_error(message);
  }

  // A point as `sbb step --start` takes it (docs/pinball.md, docs/truck.md).
  std::vector<double> cli_start(const sbb::Point& p) const {
    if (task_->domain() == "truck") return {p.v[0], p.v[1], p.v[3], p.v[2]};  // x, y, theta_s, theta_c
    if (task_->domain() == "pinball") return {p.v[0], p.v[1]};
    return {p.v.begin(), p.v.begin() + static_cast<ptrdiff_t>(task_->point_names().size())};
  }

 private:
  static int index_of(const std::vector<std::string>& names, const std::string& name,
                      const std::string& what) {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == name) return static_cast<int>(i);
    std::string known;
    for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
    throw py::value_error("unknown " + what + " \"" + name + "\" (expected one of " + known + ")");
  }

  std::unique_ptr<sbb::Task> task_;
  const physics::Domain* domain_ = nullptr;
  std::string world_file_;
};

// --- Episode ---------------------------------------------------------------

class Episode {
 public:
  explicit Episode(std::shared_ptr<Task> task) : task_(std::move(task)), ep_(task_->task().make_episode()) {}

  // Starts an episode at point `v` under `mode` (a validation/test episode:
  // no host context, so pinball's budget is the evaluation budget).
  Array reset(const std::vector<double>& v, int points, int reward) {
    point_ = task_->make_point(v);
    ep_->reset(point_, {points, reward}, nullptr);
    started_ = true;
    ended_ = false;
    steps_ = 0;
    states_.clear();
    actions_.clear();
    record();
    return observation();
  }

  py::tuple step(int64_t action) {
    before_step();
    task_->check_action(action, point_);
    const sbb::Step s = ep_->step(static_cast<int>(action));
    return after_step(s, static_cast<int>(action));
  }
  py::tuple step_continuous(double value) {
    if (!task_->task().continuous_action())
      throw py::value_error("the " + std::string(task_->task().domain()) + " domain has no continuous action");
    before_step();
    const sbb::Step s = ep_->step_continuous(value);
    return after_step(s, -1);
  }

  Array observation() const { return to_array(ep_->observation()); }
  Array raw_state() const { return to_array(ep_->raw_state()); }
  int64_t steps() const { return steps_; }
  bool ended() const { return ended_; }

  // The episode's outcome so far (Episode::finish on a copy of nothing: the
  // outcome does not change the episode, and no context is passed).
  py::dict outcome() {
    if (!started_) throw std::runtime_error("outcome() before reset()");
    const sbb::Outcome o = ep_->finish(nullptr);
    const std::vector<std::string> reasons = task_->task().end_reasons();
    py::dict d;
    d["G"] = o.G;
    d["solved"] = o.solved;
    d["steps"] = o.steps;
    d["raw_return"] = o.raw_return;
    d["reason"] = o.reason >= 0 && o.reason < static_cast<int>(reasons.size()) ? reasons[static_cast<size_t>(o.reason)] : "?";
    return d;
  }

  // The current frame, drawn by the domain's draw_world: the world, the
  // path so far coloured by action, and `title` above it ("; " breaks
  // lines). H x W x 3 uint8.
  py::array_t<uint8_t> render(const std::string& title) const {
    if (!started_) throw std::runtime_error("render() before reset()");
    if (task_->world_file().empty())
      throw std::runtime_error("the " + std::string(task_->task().domain()) + " domain has no world to draw");
    physics::Trajectory t;
    t.states = states_;
    t.label_names = task_->task().action_names();
    if (task_->task().continuous_action()) t.label_names.push_back("continuous");
    const int continuous_label = static_cast<int>(t.label_names.size()) - 1;
    for (size_t k = 0; k < states_.size(); ++k) {
      const int a = actions_.empty() ? -1 : actions_[std::min(k, actions_.size() - 1)];
      t.labels.push_back(a == -2 ? continuous_label : a);
    }
    t.title = title;
    const fs::path dir = scratch_dir();
    const fs::path png = dir / "frame.png";
    try {
      task_->domain().draw_world(task_->world_file(), png, &t);
      py::array_t<uint8_t> rgb = png_to_rgb(png);
      fs::remove_all(dir);
      return rgb;
    } catch (...) {
      std::error_code ec;
      fs::remove_all(dir, ec);
      throw;
    }
  }

 private:
  void before_step() const {
    if (!started_) throw std::runtime_error("step() before reset(): call reset() first");
    if (ended_)
      throw std::runtime_error("step() after the episode ended (terminated or truncated at step " +
                               std::to_string(steps_) + "): call reset() first");
  }
  py::tuple after_step(const sbb::Step& s, int action) {
    ++steps_;
    ended_ = s.terminated || s.truncated;
    actions_.push_back(action < 0 ? -2 : action);
    record();
    return py::make_tuple(observation(), s.reward, s.terminated, s.truncated);
  }
  void record() {
    std::span<const double> r = ep_->raw_state();
    states_.emplace_back(r.begin(), r.end());
  }

  std::shared_ptr<Task> task_;
  std::unique_ptr<sbb::Episode> ep_;
  sbb::Point point_;
  bool started_ = false, ended_ = false;
  int64_t steps_ = 0;
  std::vector<std::vector<double>> states_;  // raw states so far, for render()
  std::vector<int> actions_;                 // actions so far (-2: continuous)
};

// --- Batch: the vector environment's engine ---------------------------------

// n episodes of one task. reset(points) starts all; step(actions) steps
// every episode in C++ threads (OpenMP, `threads` of them) with the GIL
// released. Autoreset as Gymnasium's AutoresetMode.NEXT_STEP: an episode
// that ended on the previous call is reset instead of stepped (its action
// ignored), returning its first observation, reward 0 and both flags false.
// New start points come from `next_points`, an (n x point_dim) array the
// caller refills (drawn by the task's point routine from per-episode
// generators, see Batch::draw_points).
class Batch {
 public:
  Batch(std::shared_ptr<Task> task, int n, int threads, int points, int reward)
      : task_(std::move(task)), n_(n), threads_(threads), mode_{points, reward} {
    if (n < 1) throw py::value_error("VectorEnv: expected n >= 1, got " + std::to_string(n));
    if (threads < 1) throw py::value_error("VectorEnv: expected threads >= 1, got " + std::to_string(threads));
    dim_ = task_->task().state_dim();
    pdim_ = static_cast<int>(task_->task().point_names().size());
    for (int i = 0; i < n; ++i) eps_.push_back(task_->task().make_episode());
    rngs_.resize(static_cast<size_t>(n));
    points_.resize(static_cast<size_t>(n));
    ended_.assign(static_cast<size_t>(n), 0);
  }

  // Seeds episode i's start generator with (seed + i, stream i).
  void seed(uint64_t seed) {
    for (int i = 0; i < n_; ++i) rngs_[static_cast<size_t>(i)] = sbb::Rng(seed + static_cast<uint64_t>(i), static_cast<uint64_t>(i) + 1);
  }

  Array reset(int routine) {
    Array obs({n_, dim_});
    double* o = obs.mutable_data();
    {
      py::gil_scoped_release release;
      run_parallel([&](int i) {
        start(i, routine);
        copy_obs(i, o);
      });
    }
    return obs;
  }

  py::tuple step(py::array_t<int64_t, py::array::c_style | py::array::forcecast> actions, int routine) {
    if (actions.ndim() != 1 || actions.shape(0) != n_)
      throw py::value_error("VectorEnv.step: expected " + std::to_string(n_) + " actions, got shape " +
                            shape_text(actions));
    const int64_t* a = actions.data();
    for (int i = 0; i < n_; ++i)
      if (!ended_[static_cast<size_t>(i)]) task_->check_action(a[i], points_[static_cast<size_t>(i)]);
    Array obs({n_, dim_});
    Array rew(n_);
    py::array_t<bool> term(n_), trunc(n_);
    double* o = obs.mutable_data();
    double* r = rew.mutable_data();
    bool* te = term.mutable_data();
    bool* tr = trunc.mutable_data();
    {
      py::gil_scoped_release release;
      run_parallel([&](int i) {
        const auto k = static_cast<size_t>(i);
        if (ended_[k]) {  // next-step autoreset
          start(i, routine);
          r[i] = 0.0;
          te[i] = tr[i] = false;
        } else {
          const sbb::Step s = eps_[k]->step(static_cast<int>(a[i]));
          r[i] = s.reward;
          te[i] = s.terminated;
          tr[i] = s.truncated;
          ended_[k] = (s.terminated || s.truncated) ? 1 : 0;
        }
        copy_obs(i, o);
      });
    }
    return py::make_tuple(obs, rew, term, trunc);
  }

  // Each episode's start point, n x point_dim.
  Array points() const {
    Array a({n_, pdim_});
    double* d = a.mutable_data();
    for (int i = 0; i < n_; ++i)
      std::copy_n(points_[static_cast<size_t>(i)].v.begin(), pdim_, d + static_cast<ptrdiff_t>(i) * pdim_);
    return a;
  }

  int n() const { return n_; }

 private:
  template <class F>
  void run_parallel(F&& f) {
    std::atomic<bool> failed{false};
    std::string error;
#pragma omp parallel for num_threads(threads_) schedule(static)
    for (int i = 0; i < n_; ++i) {
      try {
        f(i);
      } catch (const std::exception& e) {
#pragma omp critical(sbb_batch_error)
        if (!failed.exchange(true)) error = e.what();
      }
    }
    if (failed) throw std::runtime_error(error);
  }
  void start(int i, int routine) {
    const auto k = static_cast<size_t>(i);
    points_[k] = task_->task().sample_point(routine, rngs_[k]);
    eps_[k]->reset(points_[k], mode_, nullptr);
    ended_[k] = 0;
  }
  void copy_obs(int i, double* o) const {
    std::span<const double> v = eps_[static_cast<size_t>(i)]->observation();
    std::copy(v.begin(), v.end(), o + static_cast<ptrdiff_t>(i) * dim_);
  }
  static std::string shape_text(const py::array& a) {
    std::string s = "(";
    for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
    return s + (a.ndim() == 1 ? ",)" : ")");
  }

  std::shared_ptr<Task> task_;
  int n_, threads_, dim_ = 0, pdim_ = 0;
  sbb::Mode mode_;
  std::vector<std::unique_ptr<sbb::Episode>> eps_;
  std::vector<sbb::Rng> rngs_;
  std::vector<sbb::Point> points_;  // each episode's start
  std::vector<uint8_t> ended_;
};

// --- Policy: a stored host deciding -----------------------------------------

class Policy {
 public:
  // Host `host_id` of level `level` of the run file at `path` (-1, -1: the
  // champion), in the levels the file stores (runfile::stored_levels: the
  // final levels of a complete run, else the latest checkpoint's).
  Policy(const std::string& path, int level, int64_t host_id) {
    runfile::RunFile file = runfile::RunFile::open(path);
    shape_ = file.shape();
    levels_ = runfile::stored_levels(file, &source_);
    if (levels_.empty())
      throw std::runtime_error(path + " stores no levels yet (no checkpoint and not complete)");
    if (level < 0) {
      if (!file.info().complete)
        throw std::runtime_error(path + " is not complete: it has no champion yet; name a host "
                                        "of its latest checkpoint with champion(level=, host_id=)");
      const runfile::ChampionRecord c = file.champion();
      level = c.level;
      host_id = c.host_id;
    }
    if (level >= static_cast<int>(levels_.size()))
      throw std::runtime_error(path + " stores levels 0.." + std::to_string(levels_.size() - 1) +
                               ", not level " + std::to_string(level));
    host_ = sbb::find_host(levels_[static_cast<size_t>(level)], host_id);
    if (host_ < 0)
      throw std::runtime_error("host " + std::to_string(host_id) + " is not in level " +
                               std::to_string(level) + " of " + path + " (" + source_ + ")");
    level_ = level;
    host_id_ = host_id;
    graph_.emplace(levels_, none_, shape_);
  }

  int act(Array obs) const { return decide_raw(obs).action; }

  // The whole decision: the action and, top level first, (level, host id,
  // winning symbiont id, its bid).
  py::tuple decide(Array obs) const {
    const sbb::Decision d = decide_raw(obs);
    py::list path;
    for (int l = level_; l >= 0; --l) {
      const sbb::LevelChoice& c = d.choices[static_cast<size_t>(level_ - l)];
      const int64_t id = levels_[static_cast<size_t>(l)].hosts[static_cast<size_t>(c.host)].id;
      path.append(py::make_tuple(l, id, c.symbiont_id, c.bid));
    }
    return py::make_tuple(d.action, path);
  }

  int level() const { return level_; }
  int64_t host_id() const { return host_id_; }
  int state_dim() const { return shape_.state_dim; }

 private:
  sbb::Decision decide_raw(const Array& obs) const {
    if (obs.ndim() != 1 || obs.shape(0) != shape_.state_dim)
      throw py::value_error("act: expected an observation of " + std::to_string(shape_.state_dim) +
                            " values, got " + std::to_string(obs.size()));
    return graph_->decide(level_, host_, obs.data());
  }

  sbb::ProgramShape shape_;
  std::vector<sbb::Level> levels_;
  const sbb::Level none_;
  std::string source_;
  std::optional<sbb::PolicyGraph> graph_;
  int level_ = -1, host_ = -1;
  int64_t host_id_ = -1;
};

// --- Film: a logged episode's video frames ---------------------------------

// The frames `sbb replay RUN --episode N --video` encodes (video.h), one at
// a time as H x W x 3 uint8 arrays (before the encoder's padding to one size).
class Film {
 public:
  Film(const std::string& path, int64_t n) : file_(runfile::RunFile::open(path)) {
    const runfile::RunInfo& info = file_.info();
    if (n < 0 || n >= info.episodes)
      throw py::index_error("episode " + std::to_string(n) + " is out of range: " + path + " holds " +
                            (info.episodes == 0 ? std::string("no episodes")
                                                : "episodes 0.." + std::to_string(info.episodes - 1)));
    setup_ = runfile::rebuild_run(file_);
    if (setup_->world_file.empty())
      throw std::runtime_error("the " + info.domain + " domain has no world file to draw on");
    const runfile::LoggedEpisode e = file_.episode(n);
    film_ = runfile::episode_film(e, *setup_->task, runfile::episode_heading(info, n, e.info));
    domain_ = &physics::find_domain(info.domain);
  }
  size_t frames() const { return film_.frames(); }
  std::string title(size_t k) const {
    if (k >= film_.frames()) throw py::index_error("frame " + std::to_string(k) + " of " + std::to_string(film_.frames()));
    return film_.titles[k];
  }
  py::array_t<uint8_t> frame(size_t k) const {
    if (k >= film_.frames()) throw py::index_error("frame " + std::to_string(k) + " of " + std::to_string(film_.frames()));
    const fs::path dir = scratch_dir();
    try {
      runfile::draw_frame(*domain_, setup_->world_file, film_, k, dir / "frame.png");
      py::array_t<uint8_t> rgb = png_to_rgb(dir / "frame.png");
      fs::remove_all(dir);
      return rgb;
    } catch (...) {
      std::error_code ec;
      fs::remove_all(dir, ec);
      throw;
    }
  }

 private:
  runfile::RunFile file_;
  std::unique_ptr<runfile::RunSetup> setup_;
  runfile::EpisodeFilm film_;
  const physics::Domain* domain_ = nullptr;
};

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "sbb_testbed's C++ core: tasks, episodes, batches and stored policies (docs/python.md)";
  m.attr("source_dir") = SBB_SOURCE_DIR;

  py::class_<sbb::Rng>(m, "Rng", "The project's seeded generator (PCG32, base/rng.h)")
      .def(py::init<uint64_t, uint64_t>(), py::arg("seed"), py::arg("stream") = 1)
      .def("uniform", [](sbb::Rng& r) { return r.uniform(); });

  py::class_<Task, std::shared_ptr<Task>>(m, "Task")
      .def(py::init<const std::string&, const std::string&, std::string>(), py::arg("toml"),
           py::arg("source"), py::arg("world_file"))
      .def_property_readonly("domain", [](const Task& t) { return std::string(t.task().domain()); })
      .def_property_readonly("state_dim", [](const Task& t) { return t.task().state_dim(); })
      .def_property_readonly("state_names", [](const Task& t) { return t.task().state_names(); })
      .def_property_readonly("raw_state_names", [](const Task& t) { return t.task().raw_state_names(); })
      .def_property_readonly("num_actions", [](const Task& t) { return t.task().num_actions(); })
      .def_property_readonly("action_names", [](const Task& t) { return t.task().action_names(); })
      .def_property_readonly("point_names", [](const Task& t) { return t.task().point_names(); })
      .def_property_readonly("point_routines", [](const Task& t) { return t.task().point_routines(); })
      .def_property_readonly("reward_modes", [](const Task& t) { return t.task().reward_modes(); })
      .def_property_readonly("end_reasons", [](const Task& t) { return t.task().end_reasons(); })
      .def_property_readonly("evaluation_mode", [](const Task& t) {
        const sbb::Mode md = t.task().evaluation_mode();
        return py::make_tuple(md.points, md.reward);
      })
      .def_property_readonly("continuous_action", &Task::continuous)
      .def_property_readonly("world_file", &Task::world_file)
      .def_property_readonly("world_name", [](const Task& t) { return t.task().world_name(); })
      .def("routine_index", &Task::routine_index)
      .def("reward_index", &Task::reward_index)
      .def("sample_point", &Task::sample_point, py::arg("routine"), py::arg("rng"))
      .def("evaluation_set", &Task::evaluation_set, py::arg("which"), py::arg("count"), py::arg("seed"))
      ;

  py::class_<Episode>(m, "Episode")
      .def(py::init<std::shared_ptr<Task>>())
      .def("reset", &Episode::reset, py::arg("point"), py::arg("points"), py::arg("reward"))
      .def("step", &Episode::step)
      .def("step_continuous", &Episode::step_continuous)
      .def("observation", &Episode::observation)
      .def("raw_state", &Episode::raw_state)
      .def("outcome", &Episode::outcome)
      .def("render", &Episode::render, py::arg("title") = "")
      .def_property_readonly("steps", &Episode::steps)
      .def_property_readonly("ended", &Episode::ended);

  py::class_<Batch>(m, "Batch")
      .def(py::init<std::shared_ptr<Task>, int, int, int, int>(), py::arg("task"), py::arg("n"),
           py::arg("threads"), py::arg("points"), py::arg("reward"))
      .def("seed", &Batch::seed)
      .def("reset", &Batch::reset, py::arg("routine"))
      .def("step", &Batch::step, py::arg("actions"), py::arg("routine"))
      .def("points", &Batch::points)
      .def_property_readonly("n", &Batch::n);

  py::class_<Policy>(m, "Policy")
      .def(py::init<const std::string&, int, int64_t>(), py::arg("path"), py::arg("level") = -1,
           py::arg("host_id") = -1)
      .def("act", &Policy::act)
      .def("decide", &Policy::decide)
      .def_property_readonly("level", &Policy::level)
      .def_property_readonly("host_id", &Policy::host_id)
      .def_property_readonly("state_dim", &Policy::state_dim);

  py::class_<Film>(m, "Film")
      .def(py::init<const std::string&, int64_t>(), py::arg("path"), py::arg("episode"))
      .def("__len__", &Film::frames)
      .def("title", &Film::title)
      .def("frame", &Film::frame);

  m.def("default_threads", [] { return omp_get_max_threads(); });
  m.def("frame_title", &runfile::frame_title, py::arg("heading"), py::arg("step"), py::arg("steps"),
        py::arg("what"), py::arg("bids"),
        "The title of a frame, as `sbb replay --video` writes it (experiments/cli/video.h)");
}
