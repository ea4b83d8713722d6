// runfile/run_file.cpp: RunFile (creation, checks on opening,
// transactions, checkpoints, the final section) and load_levels.
#include "runfile/run_file.h"

#include <hdf5.h>
#include <fcntl.h>
#include <stdio.h>  // renameat2
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "base/dmath.h"
#include "base/fs.h"
#include "base/provenance.h"
#include "runfile/h5.h"
#include "runfile/layout.h"
#include "runfile/records.h"
#include "runfile/state_io.h"
#include "runfile/write_log.h"
#include "base/config.h"

namespace runfile {

namespace fs = std::filesystem;
using sbb::GenerationStats;

namespace {

// --- the /generations and /generation_hosts tables --------------------------

constexpr const char* kGenerations = "generations";
constexpr const char* kGenerationHosts = "generation_hosts";
constexpr const char* kTrainingPoints = "training_points";  // until write_final moves them
constexpr const char* kSchedule = "schedule";
// /schedule is written once (and again by --extend): chunks sized to it, uncompressed.
constexpr h5::Storage kScheduleStorage{};

void create_generation_tables(hid_t file) {
  const h5::Storage st{kGenerationChunkRows, 0};
  h5::Handle g = h5::create_group(file, kGenerations);
  create_table(g.id(), generation_columns(), Shape{}, st);
  h5::Handle h = h5::create_group(file, kGenerationHosts);
  create_table(h.id(), generation_host_columns(), Shape{}, {kGenerationChunkRows, kDeflateLevel});
}

void append_generation_row(hid_t file, const GenerationStats& s) {
  h5::Handle g = h5::open_group(file, kGenerations);
  append_table(g.id(), generation_columns(), Shape{}, std::vector<GenerationStats>{s});
  std::vector<GenerationHost> hosts;
  for (size_t i = 0; i < s.host_ids.size() && i < s.host_shared.size(); ++i)
    hosts.push_back({s.generation, s.host_ids[i], s.host_shared[i]});
  h5::Handle h = h5::open_group(file, kGenerationHosts);
  append_table(h.id(), generation_host_columns(), Shape{}, hosts);
}

int64_t generation_rows(hid_t file) {
  h5::Handle g = h5::open_group(file, kGenerations);
  return static_cast<int64_t>(table_rows(g.id(), generation_columns()));
}

int64_t generation_host_rows(hid_t file) {
  h5::Handle g = h5::open_group(file, kGenerationHosts);
  return static_cast<int64_t>(table_rows(g.id(), generation_host_columns()));
}

void truncate_generations(hid_t file, int64_t rows, int64_t host_rows) {
  h5::Handle g = h5::open_group(file, kGenerations);
  truncate_table(g.id(), generation_columns(), static_cast<hsize_t>(rows));
  h5::Handle h = h5::open_group(file, kGenerationHosts);
  truncate_table(h.id(), generation_host_columns(), static_cast<hsize_t>(host_rows));
}

// The first part of `a` that `b` does not reproduce, or "". Every field
// counts (the structs compare member by member), so a new setting needs no
// line here.
std::string first_difference(const sbb::RunConfig& a, const sbb::RunConfig& b) {
  if (!(a.params == b.params)) return "[sbb]";
  if (!(a.evaluation == b.evaluation)) return "[evaluation]";
  if (a.phases.size() != b.phases.size()) return "the number of phases";
  for (size_t i = 0; i < a.phases.size(); ++i)
    if (!(a.phases[i] == b.phases[i])) return "phase " + std::to_string(i);
  if (!(a == b)) return "[run]";
  return "";
}

// The deepest hierarchy the schedule can build: what the decision paths of
// the episode log must hold. A load phase counts the levels of its file
// (all of them when that file cannot be read yet).
int schedule_depth(const sbb::RunConfig& rc) {
  int frozen = 0, deepest = 1;
  bool current = false;
  for (const sbb::PhaseConfig& p : rc.phases) {
    switch (p.level) {
      case sbb::PhaseConfig::LevelAction::load: {
        int n = kMaxPathLevels;
        try {
          n = RunFile::open(p.load_from).info().final_levels;
          if (p.load_levels > 0) n = std::min(n, p.load_levels);
        } catch (const std::exception&) {
        }
        frozen = n;
        current = false;
        break;
      }
      case sbb::PhaseConfig::LevelAction::new_level:
        if (current) ++frozen;
        current = true;
        break;
      case sbb::PhaseConfig::LevelAction::continue_level:
        current = true;
        break;
    }
    deepest = std::max(deepest, frozen + (current ? 1 : 0));
  }
  return std::clamp(deepest, 1, kMaxPathLevels);
}

// Writes every object of a new run file but the empty logs' contents.
void write_header(hid_t f, const std::string& config_toml, const sbb::RunConfig& rc,
                  const sbb::Task& task, const std::string& version) {
  h5::set_attr(f, "layout_version", kLayoutVersion);
  h5::set_attr(f, "program", kProgramName);
  h5::set_attr(f, "program_version", version);
  h5::set_attr(f, "created_utc", utc_now());
  write_provenance(f, task.engines());
  h5::set_attr(f, "run_name", rc.name);
  h5::set_attr(f, "domain", std::string(task.domain()));
  h5::set_attr(f, "seed", rc.seed);
  h5::set_bool_attr(f, "complete", false);
  {
    h5::Handle g = h5::create_group(f, "config");
    h5::write_string(g.id(), "toml", config_toml);
  }
  {
    h5::Handle g = h5::create_group(f, "world");
    h5::write_string(g.id(), "text", task.world_text());
    h5::set_attr(g.id(), "name", task.world_name());
  }
  write_task(f, task, rc.params.registers);
  {
    h5::Handle g = h5::create_group(f, kSchedule);
    write_table(g.id(), schedule_columns(), Shape{}, rc.phases, kScheduleStorage);
    write_attributes(g.id(), schedule_attributes(), rc);
  }
  create_generation_tables(f);
  create_episode_log(f, task.state_dim(), static_cast<int>(task.raw_state_names().size()),
                     schedule_depth(rc), task.observation_is_raw_state());
}

// Objects every run file of this layout holds.
std::vector<std::string> required_objects() {
  std::vector<std::string> out = {"config/toml", "world/text"};
  for (const char* n : {"state_names", "raw_state_names", "action_names", "point_names",
                        "point_routines", "reward_modes", "end_reasons"})
    out.push_back(std::string("task/") + n);
  auto add = [&out](const std::string& group, const auto& columns) {
    for (const auto& c : columns)
      if (!c.optional) out.push_back(group + "/" + c.name);
  };
  add(kSchedule, schedule_columns());
  add(kGenerations, generation_columns());
  add(kGenerationHosts, generation_host_columns());
  add("episodes", episode_columns());
  add("steps", step_columns());
  return out;
}

void replace_checkpoint(hid_t f, const sbb::RunState& s) {
  if (h5::exists(f, "checkpoint")) h5::unlink(f, "checkpoint");
  h5::Handle g = h5::create_group(f, "checkpoint");
  write_state(g.id(), s);
  // What the file held when the state was saved: resume() cuts back to it.
  const CheckpointRows rows{generation_rows(f), generation_host_rows(f), episode_count(f),
                            step_count(f)};
  write_attributes(g.id(), checkpoint_row_attributes(), rows);
}

void write_results(hid_t group, const std::vector<sbb::Outcome>& outcomes,
                   const std::vector<sbb::Point>& points, const sbb::SetResult& r) {
  std::vector<sbb::PointOutcome> rows;
  for (size_t i = 0; i < outcomes.size(); ++i)
    rows.push_back({i < points.size() ? points[i].id : -1, outcomes[i]});
  write_table(group, point_outcome_columns(), Shape{}, rows, once());
  h5::set_attr(group, "solved_count", static_cast<int64_t>(r.solved));
  h5::set_attr(group, "mean_G", r.mean_G);
}

sbb::SetResult read_results(hid_t group) {
  sbb::SetResult r;
  for (const sbb::PointOutcome& p : read_table(group, point_outcome_columns()))
    r.outcomes.push_back(p.outcome);
  r.solved = static_cast<int>(h5::attr_int(group, "solved_count"));
  r.mean_G = h5::attr_double(group, "mean_G");
  return r;
}

// The context a training record carries from before its episode
// (TrainingRecord::context_before), which replays need.
void fill_context(EpisodeInfo& info, const sbb::TrainingRecord& r) {
  info.context_known = true;
  info.context = r.context_before;
}

// /schedule of the file at `path` (open as `f`) into `i`: its phases and
// the evaluation sets' seed and sizes.
void read_schedule(hid_t f, const std::string& path, RunInfo& i) {
  h5::Handle s = h5::open_group(f, kSchedule);
  TableReader<sbb::PhaseConfig> phases(s.id(), schedule_columns());
  if (!phases.lengths_agree())
    throw std::runtime_error(path + ": /schedule datasets of unequal lengths (damaged file)");
  i.schedule = phases.read(0, phases.rows());
  sbb::RunConfig rc;
  read_attributes(s.id(), schedule_attributes(), rc);
  i.evaluation_seed = rc.evaluation.seed;
  i.validation_points = rc.evaluation.validation;
  i.test_points = rc.evaluation.test;
}

// Runs `f`, turning HDF5 errors into std::runtime_error prefixed by the path.
template <class F>
auto guarded(const std::string& path, F&& f) {
  try {
    return f();
  } catch (const h5::Error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

}  // namespace

void skip_hdf5_exit_cleanup() { H5dont_atexit(); }

bool hdf5_objects_open() { return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_ALL) > 0; }

std::string utc_now() {
  std::time_t t = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void write_provenance(hid_t file, const std::string& engines) {
  h5::Handle g = h5::create_group(file, "provenance");
  unsigned major = 0, minor = 0, release = 0;
  H5get_libversion(&major, &minor, &release);
  h5::set_attr(g.id(), "bid_math", std::string(dmath::name()));
  h5::set_attr(g.id(), "engines", engines);
  h5::set_attr(g.id(), "hdf5", "HDF5 " + std::to_string(major) + "." + std::to_string(minor) + "." +
                                   std::to_string(release));
  h5::set_attr(g.id(), "compiler", base::compiler());
  h5::set_attr(g.id(), "libc", base::libc());
  h5::set_attr(g.id(), "cpu", base::cpu_model());
}

std::string stored_bid_math(hid_t file) {
  if (!h5::exists(file, "provenance")) return kBidMathBefore;
  h5::Handle g = h5::open_group(file, "provenance");
  return h5::has_attr(g.id(), "bid_math") ? h5::attr_string(g.id(), "bid_math") : kBidMathBefore;
}

void check_same_bid_math(const std::string& path, const std::string& stored) {
  if (stored == dmath::name()) return;
  throw std::runtime_error(path + ": made with the bid arithmetic \"" + stored +
                           "\", and this build computes \"" + std::string(dmath::name()) +
                           "\": a resumed run would mix the two (start a new run with this build, "
                           "or resume with the build that made the file)");
}

std::string bid_math_warning(const std::string& path, const std::string& stored) {
  if (stored == dmath::name()) return {};
  return "warning: " + path + " was made with the bid arithmetic \"" + stored +
         "\"; this build computes \"" + std::string(dmath::name()) +
         "\", so results may differ from the stored ones";
}

// --- transactions -----------------------------------------------------------

namespace {

// True if some process has `path` open through HDF5 (which holds a shared
// flock on a file while it is open; our own writes take it exclusively).
bool open_by_a_reader(const std::string& path) { return base::locked_elsewhere(path); }

// The one lock on a run file: an exclusive flock on PATH.lock, held by the
// process writing (or removing) it. Taken without waiting: a second writer
// gets a clear error.
class WriterLock {
 public:
  explicit WriterLock(const std::string& path) : lock_(make(path)) {
    if (!lock_->held())
      throw std::runtime_error(path + ": in use by another writer (it holds " + lock_->path() + ")");
  }

 private:
  static std::unique_ptr<base::FileLock> make(const std::string& path) {
    try {
      return std::make_unique<base::FileLock>(path + ".lock", /*remove_when_released=*/true);
    } catch (const std::runtime_error& e) {
      throw std::runtime_error(path + ": cannot create its lock: " + std::string(e.what()));
    }
  }
  std::unique_ptr<base::FileLock> lock_;
};

}  // namespace

// The writing session of one RunFile object: the lock that keeps other
// writers out, and PATH.alt, kept equal to PATH as it was before the last
// transaction so that replaying `last` makes it equal to PATH again.
struct RunFile::Writer {
  explicit Writer(const std::string& path) : lock(path), alt(path + ".alt") {
    std::error_code ec;
    fs::remove(alt, ec);  // a leftover of a process that died: never trusted
  }
  ~Writer() {
    std::error_code ec;
    fs::remove(alt, ec);
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  WriterLock lock;
  std::string alt;
  bool alt_ready = false;  // alt + last == PATH, byte for byte
  WriteLog last;           // the writes of the last transaction
  bool last_replayed = false;
};

std::string existing_run_file_error(const std::string& path) {
  bool complete = false;
  try {
    h5::Handle f = h5::open_file(path, false);
    complete = h5::has_attr(f.id(), "complete") && h5::attr_bool(f.id(), "complete");
  } catch (const std::exception&) {
    // Not a readable run file: the advice below still holds.
  }
  if (complete)
    return path + " exists and holds a complete run (nothing to resume): give another --out, or "
                  "--overwrite it (sbb info " + path + " summarises it)";
  return path + " exists: continue it with `sbb run --resume " + path +
         "`, give another --out, or --overwrite it";
}

bool writer_active(const std::string& path) {
  const std::string lock = path + ".lock";
  return fs::exists(lock) && base::locked_elsewhere(lock);
}

void remove_run_file(const std::string& path) {
  WriterLock lock(path);
  std::error_code ec;
  fs::remove(path + ".alt", ec);
  fs::remove(path, ec);
  if (ec) throw std::runtime_error(path + ": cannot remove: " + ec.message());
}

RunFile::RunFile(std::string path) : path_(std::move(path)) {}
RunFile::RunFile(RunFile&&) noexcept = default;
RunFile& RunFile::operator=(RunFile&&) noexcept = default;
RunFile::~RunFile() = default;

uint64_t RunFile::last_commit_bytes() const { return writer_ ? writer_->last.bytes() : 0; }
bool RunFile::last_commit_replayed() const { return writer_ && writer_->last_replayed; }

template <class Edit>
void RunFile::commit(Edit&& edit, bool durable) {
  if (!writer_) writer_ = std::make_unique<Writer>(path_);
  Writer& w = *writer_;
  std::error_code ec;
  try {
    // Bring PATH.alt to PATH's version: replay the last transaction onto it,
    // or copy PATH afresh (to a new inode: a reader may hold the old one).
    const bool replay = w.alt_ready && !open_by_a_reader(w.alt);
    w.alt_ready = false;
    if (replay) {
      w.last.replay(w.alt);
    } else {
      fs::remove(w.alt, ec);
      fs::copy_file(path_, w.alt, ec);
      if (ec) throw std::runtime_error("cannot copy it to " + w.alt + ": " + ec.message());
    }
    // The transaction, recorded.
    WriteLog log;
    {
      h5::Handle f = open_recorded(w.alt, &log);
      edit(f.id());
      f.close("close " + w.alt);
    }
    if (durable) base::sync_file(w.alt);
    // Swap PATH and alt in one atomic step: PATH is the new version, alt
    // the old one (which the next transaction replays this one onto).
    // File systems without RENAME_EXCHANGE: rename, and copy next time.
    bool exchanged = ::renameat2(AT_FDCWD, w.alt.c_str(), AT_FDCWD, path_.c_str(), RENAME_EXCHANGE) == 0;
    if (!exchanged) {
      fs::rename(w.alt, path_, ec);
      if (ec) throw std::runtime_error("cannot replace it with " + w.alt + ": " + ec.message());
    }
    w.alt_ready = exchanged;
    w.last = std::move(log);
    w.last_replayed = replay;
  } catch (const std::exception& e) {
    fs::remove(w.alt, ec);
    w.alt_ready = false;
    throw std::runtime_error(path_ + ": " + e.what() + " (the file was left unchanged)");
  }
  if (durable) {
    fs::path dir = fs::path(path_).parent_path();
    base::sync_folder(dir);
  }
}

// --- creating and opening ---------------------------------------------------

RunFile RunFile::create(const std::string& path, const std::string& config_toml,
                        const sbb::RunConfig& rc, const sbb::Task& task,
                        const std::string& version) {
  std::error_code ec;
  if (fs::exists(path, ec))
    throw std::runtime_error(path + ": exists; a run file is never overwritten (choose another "
                             "--out, or continue it with --resume)");
  // The resumed run is rebuilt from the text: it must give the same settings.
  {
    sbb::Config again = sbb::Config::from_string(config_toml, path + ":/config/toml");
    sbb::RunConfig rc2 = sbb::read_run_config(again, task);
    std::string diff = first_difference(rc, rc2);
    if (!diff.empty())
      throw std::runtime_error(path + ": the effective configuration does not reproduce " + diff +
                               " exactly when read back, so a resumed run would differ "
                               "(floating-point values printed with too few digits?)");
  }
  if (task.state_dim() < 1 || task.state_dim() > sbb::kMaxStateDim ||
      task.point_names().size() > static_cast<size_t>(sbb::kMaxPointDim))
    throw std::invalid_argument("RunFile::create: task dimensions out of range");
  const fs::path parent = fs::path(path).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) throw std::runtime_error(path + ": cannot create its folder: " + ec.message());
  }
  // Build the file beside its destination, then link it into place: link()
  // fails rather than replace a file that appeared meanwhile.
  const std::string tmp = path + ".tmp";
  fs::remove(tmp, ec);
  try {
    h5::Handle f = h5::create_file(tmp);
    write_header(f.id(), config_toml, rc, task, version);
    f.close("close " + tmp);
  } catch (const std::exception& e) {
    fs::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot create the run file: " + e.what());
  }
  if (::link(tmp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    if (err == EEXIST) {
      fs::remove(tmp, ec);
      throw std::runtime_error(path + ": exists; a run file is never overwritten");
    }
    // File systems without hard links: rename (the existence check above
    // leaves only a tiny window).
    fs::rename(tmp, path, ec);
    if (ec) {
      fs::remove(tmp, ec);
      throw std::runtime_error(path + ": cannot create: " + std::strerror(err));
    }
  } else {
    fs::remove(tmp, ec);
  }
  RunFile rf(path);
  rf.read_info();
  return rf;
}

RunFile RunFile::open(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw std::runtime_error(path + ": no such file");
  if (fs::is_directory(path, ec)) throw std::runtime_error(path + ": is a folder, not a run file");
  if (!h5::is_hdf5(path))
    throw std::runtime_error(path + ": not an HDF5 file (run files are written by `sbb run`)");
  try {
    h5::Handle f = h5::open_file(path, false);
    if (!h5::has_attr(f.id(), "layout_version") || !h5::has_attr(f.id(), "program"))
      throw std::runtime_error(path + ": an HDF5 file, but not a run file of " +
                               std::string(kProgramName) + " (no layout_version attribute)");
    const int64_t version = h5::attr_int(f.id(), "layout_version");
    if (version != kLayoutVersion)
      throw std::runtime_error(path + ": run file layout version " + std::to_string(version) +
                               "; this build reads version " + std::to_string(kLayoutVersion) +
                               " only");
    for (const char* a : {"program_version", "run_name", "domain", "seed", "complete"})
      if (!h5::has_attr(f.id(), a))
        throw std::runtime_error(path + ": missing root attribute " + a +
                                 " (required by layout version " + std::to_string(kLayoutVersion) + "): the file is damaged");
    for (const std::string& obj : required_objects())
      if (!h5::exists(f.id(), obj))
        throw std::runtime_error(path + ": missing /" + obj +
                                 " (required by layout version " + std::to_string(kLayoutVersion) + "): the file is damaged or "
                                 "incomplete");
    if (h5::attr_bool(f.id(), "complete"))
      for (const char* obj : {"final/levels", "final/champion", "checkpoint"})
        if (!h5::exists(f.id(), obj))
          throw std::runtime_error(path + ": marked complete but missing /" + std::string(obj) +
                                   ": the file is damaged");
  } catch (const h5::Error& e) {
    const std::string what = e.what();
    if (what.rfind(path + ": the file is truncated", 0) == 0) throw std::runtime_error(what);
    throw std::runtime_error(path + ": cannot be read as a run file (truncated or damaged?): " + what);
  }
  RunFile rf(path);
  try {
    rf.read_info();
  } catch (const h5::Error& e) {
    throw std::runtime_error(path + ": damaged run file: " + e.what());
  }
  return rf;
}

void RunFile::read_info() {
  h5::Handle f = h5::open_file(path_, false);
  RunInfo& i = info_;
  i.layout_version = h5::attr_int(f.id(), "layout_version");
  i.program_version = h5::attr_string(f.id(), "program_version");
  i.bid_math = stored_bid_math(f.id());
  i.run_name = h5::attr_string(f.id(), "run_name");
  i.domain = h5::attr_string(f.id(), "domain");
  i.seed = h5::attr_uint(f.id(), "seed");
  i.complete = h5::attr_bool(f.id(), "complete");
  {
    h5::Handle t = h5::open_group(f.id(), "task");
    TaskShape shape;
    read_attributes(t.id(), task_attributes(), shape);
    i.state_dim = shape.state_dim;
    i.raw_dim = shape.raw_dim;
    i.point_dim = shape.point_dim;
    i.num_actions = shape.num_actions;
    i.registers = shape.registers;
    i.evaluation_mode = shape.evaluation_mode;
    if (i.state_dim < 1 || i.state_dim > sbb::kMaxStateDim || i.raw_dim < 0 ||
        i.registers < 1 || i.registers > sbb::kMaxRegisters)
      throw std::runtime_error(path_ + ": /task shapes out of range (damaged file)");
  }
  read_schedule(f.id(), path_, i);
  i.path_levels = path_levels(f.id());
  i.generations = generation_rows(f.id());
  i.episodes = episode_count(f.id());
  i.steps = step_count(f.id());
  i.final_levels = 0;
  if (i.complete) i.final_levels = static_cast<int>(h5::attr_int(h5::open_group(f.id(), "final").id(), "levels"));
  i.checkpoint_generation = -1;
  if (h5::exists(f.id(), "checkpoint")) {
    h5::Handle c = h5::open_group(f.id(), "checkpoint");
    i.checkpoint_generation = h5::attr_int(c.id(), "generation");
  }
}

std::string RunFile::config_text() const {
  return guarded(path_, [&] {
    h5::Handle f = h5::open_file(path_, false);
    return h5::read_string(f.id(), "config/toml");
  });
}

std::string RunFile::world_text() const {
  return guarded(path_, [&] {
    h5::Handle f = h5::open_file(path_, false);
    return h5::read_string(f.id(), "world/text");
  });
}

std::string RunFile::world_name() const {
  return guarded(path_, [&] {
    h5::Handle f = h5::open_file(path_, false);
    h5::Handle w = h5::open_group(f.id(), "world");
    return h5::attr_string(w.id(), "name");
  });
}

sbb::Mode RunFile::training_mode(int64_t generation) const {
  // Non-load phases cover consecutive run generations in schedule order.
  int64_t start = 0;
  sbb::Mode last = info_.schedule.empty() ? sbb::Mode{} : info_.schedule.back().mode;
  for (const sbb::PhaseConfig& p : info_.schedule) {
    if (p.level == sbb::PhaseConfig::LevelAction::load) continue;
    if (generation < start + p.generations) return p.mode;
    start += p.generations;
    last = p.mode;
  }
  return last;
}

// --- during the run ---------------------------------------------------------

void RunFile::append_generation(const GenerationStats& st) {
  commit_generation(&st, sbb::RunState{}, nullptr, false);
}

void RunFile::append_training_records(const sbb::RunState& state,
                                      const std::vector<sbb::TrainingRecord>& records) {
  commit_generation(nullptr, state, &records, false);
}

void RunFile::checkpoint(const sbb::RunState& state) {
  commit_generation(nullptr, state, nullptr, true);
}

void RunFile::commit_generation(const GenerationStats* st, const sbb::RunState& state,
                                const std::vector<sbb::TrainingRecord>* records, bool checkpoint) {
  if (info_.complete)
    throw std::logic_error(path_ + ": the run is complete; nothing more can be logged");
  EpisodeBatch batch(info_.state_dim, info_.raw_dim, info_.path_levels);
  if (records && !records->empty()) {
    const std::vector<const sbb::Level*> levels = policy_levels(state);
    for (const sbb::TrainingRecord& r : *records) {
      if (r.trace.steps.empty()) continue;
      const sbb::Decision& d = r.trace.steps.front().decision;
      EpisodeInfo info;
      info.set = EpisodeSet::training;
      info.generation = r.generation;
      info.level = d.levels - 1;
      info.host = d.choices[0].host;
      info.host_id = r.host_id;
      info.point = r.point;
      info.seed = info_.seed;
      info.mode = training_mode(r.generation);
      fill_context(info, r);
      info.outcome = r.outcome;
      batch.add(info, r.trace, levels);
    }
  }
  commit(
      [&](hid_t f) {
        if (st) append_generation_row(f, *st);
        batch.append_to(f);
        if (checkpoint) replace_checkpoint(f, state);
      },
      checkpoint);
  if (st) info_.generations += 1;
  info_.episodes += batch.episodes();
  info_.steps += batch.steps();
  if (checkpoint) info_.checkpoint_generation = state.generation;
}

void RunFile::record_training_points(int level, const sbb::Level& lv,
                                     const std::vector<sbb::Point>& points) {
  if (info_.complete)
    throw std::logic_error(path_ + ": the run is complete; nothing more can be logged");
  std::vector<HostPointOutcome> rows;
  for (size_t h = 0; h < lv.hosts.size(); ++h) {
    const std::vector<sbb::PointOutcome>& o = lv.hosts[h].outcomes;  // ascending point id
    for (size_t p = 0; p < points.size(); ++p) {
      auto it = std::lower_bound(o.begin(), o.end(), points[p].id,
                                 [](const sbb::PointOutcome& a, int64_t id) { return a.point_id < id; });
      if (it != o.end() && it->point_id == points[p].id)
        rows.push_back({static_cast<int32_t>(h), static_cast<int32_t>(p), it->outcome});
    }
  }
  const std::string name = std::string(kTrainingPoints) + "/level_" + std::to_string(level);
  commit(
      [&](hid_t f) {
        if (!h5::exists(f, kTrainingPoints)) h5::create_group(f, kTrainingPoints);
        if (h5::exists(f, name)) h5::unlink(f, name);
        h5::Handle g = h5::create_group(f, name);
        {
          h5::Handle pg = h5::create_group(g.id(), "points");
          write_points(pg.id(), points);
        }
        write_table(g.id(), host_test_columns(), Shape{}, rows, once());
      },
      true);
}

std::optional<sbb::RunState> RunFile::load_checkpoint() const {
  return guarded(path_, [&]() -> std::optional<sbb::RunState> {
    h5::Handle f = h5::open_file(path_, false);
    if (!h5::exists(f.id(), "checkpoint")) return std::nullopt;
    h5::Handle g = h5::open_group(f.id(), "checkpoint");
    return read_state(g.id(), shape());
  });
}

std::optional<sbb::RunState> RunFile::resume() {
  const std::string complete = path_ + ": the run is complete; there is nothing to resume "
                               "(evaluate or replay it, or start a new run)";
  if (info_.complete) throw std::runtime_error(complete);
  check_same_bid_math(path_, info_.bid_math);
  // Take the writing session first: a run still writing the file is named
  // as such here, and what open() read and the checkpoint below come from
  // one version of the file (nobody else can replace it now). Read after
  // open() instead, a writer's newer checkpoint looked like damage.
  if (!writer_) writer_ = std::make_unique<Writer>(path_);
  guarded(path_, [&] {
    read_info();
    return 0;
  });
  if (info_.complete) throw std::runtime_error(complete);
  std::optional<sbb::RunState> state = load_checkpoint();
  int64_t rows = 0, host_rows = 0, episodes = 0, stored_host_rows = 0;
  guarded(path_, [&] {
    h5::Handle f = h5::open_file(path_, false);
    stored_host_rows = generation_host_rows(f.id());
    if (state) {
      h5::Handle g = h5::open_group(f.id(), "checkpoint");
      CheckpointRows saved;
      read_attributes(g.id(), checkpoint_row_attributes(), saved);
      rows = saved.generation_rows;
      host_rows = saved.generation_host_rows;
      episodes = saved.episode_rows;
    }
    return 0;
  });
  if (rows > info_.generations || episodes > info_.episodes)
    throw std::runtime_error(path_ + ": the checkpoint counts more rows than the file holds "
                             "(damaged file)");
  if (rows != info_.generations || episodes != info_.episodes || host_rows != stored_host_rows) {
    commit(
        [&](hid_t f) {
          truncate_generations(f, rows, host_rows);
          truncate_episode_log(f, episodes);
        },
        true);
    guarded(path_, [&] {
      read_info();
      return 0;
    });
  }
  return state;
}

// --- after the run ----------------------------------------------------------

std::vector<PolicyNode> policy_tree(const std::vector<const sbb::Level*>& levels, int level,
                                    int host) {
  std::vector<PolicyNode> rows;
  std::vector<std::vector<bool>> seen(levels.size());
  for (size_t l = 0; l < levels.size(); ++l) seen[l].assign(levels[l]->hosts.size(), false);
  // Breadth first from the champion: (level, host, the row naming it).
  struct Todo {
    int level, host, parent;
  };
  std::vector<Todo> todo = {{level, host, -1}};
  for (size_t next = 0; next < todo.size(); ++next) {
    const Todo t = todo[next];
    if (t.level < 0 || static_cast<size_t>(t.level) >= levels.size()) continue;
    const sbb::Level& lv = *levels[static_cast<size_t>(t.level)];
    if (t.host < 0 || static_cast<size_t>(t.host) >= lv.hosts.size()) continue;
    if (seen[static_cast<size_t>(t.level)][static_cast<size_t>(t.host)]) continue;
    seen[static_cast<size_t>(t.level)][static_cast<size_t>(t.host)] = true;
    const sbb::Host& h = lv.hosts[static_cast<size_t>(t.host)];
    for (int64_t sid : h.members) {
      const int k = sbb::find_symbiont(lv, sid);
      if (k < 0) continue;
      const sbb::Symbiont& s = lv.symbionts[static_cast<size_t>(k)];
      rows.push_back({t.level, t.host, h.id, s.id, s.action,
                      static_cast<int32_t>(s.program.effective.size()), t.parent});
      if (t.level > 0) todo.push_back({t.level - 1, s.action, static_cast<int>(rows.size()) - 1});
    }
  }
  return rows;
}

void RunFile::extend_last_phase(int64_t more) {
  if (more < 1) throw std::invalid_argument(path_ + ": --extend needs at least 1 generation");
  if (info_.schedule.empty() ||
      info_.schedule.back().level == sbb::PhaseConfig::LevelAction::load)
    throw std::runtime_error(path_ + ": the last phase loads levels; there is no evolving phase "
                             "to extend");
  const size_t last = info_.schedule.size() - 1;
  const int64_t was = info_.schedule.back().generations;
  sbb::Config cfg = sbb::Config::from_string(config_text(), path_ + ":/config/toml");
  cfg.set("phase." + std::to_string(last) + ".generations=" + std::to_string(was + more));
  const std::string toml = cfg.to_toml();
  std::optional<sbb::RunState> state = load_checkpoint();
  if (info_.complete && !state) throw std::runtime_error(path_ + ": complete but no checkpoint (damaged file)");
  if (state && state->phase >= static_cast<int>(info_.schedule.size())) {
    // Past the end: back to the last phase's last generation.
    state->phase = static_cast<int>(last);
    state->phase_generation = was;
    state->phase_started = true;
  }
  // The champion's test episodes: the trailing test-set rows of the log.
  int64_t keep = info_.episodes;
  if (info_.complete) {
    EpisodeReader reader = log();
    while (keep > 0 && reader.read(keep - 1).info.set == EpisodeSet::test) --keep;
  }
  const bool complete = info_.complete;
  commit(
      [&](hid_t f) {
        if (complete) {
          for (int l = 0; l < info_.final_levels; ++l) {
            const std::string from = "final/levels/level_" + std::to_string(l) + "/training";
            if (!h5::exists(f, from)) continue;
            if (!h5::exists(f, kTrainingPoints)) h5::create_group(f, kTrainingPoints);
            h5::move(f, from, std::string(kTrainingPoints) + "/level_" + std::to_string(l));
          }
          h5::unlink(f, "final");
          truncate_episode_log(f, keep);
          h5::set_bool_attr(f, "complete", false);
        }
        h5::Handle c = h5::open_group(f, "config");
        h5::unlink(c.id(), "toml");
        h5::write_string(c.id(), "toml", toml);
        h5::Handle s = h5::open_group(f, kSchedule);
        std::vector<sbb::PhaseConfig> phases = info_.schedule;
        phases.back().generations = was + more;
        replace_table(s.id(), schedule_columns(), Shape{}, phases, kScheduleStorage);
        if (state) replace_checkpoint(f, *state);
      },
      true);
  guarded(path_, [&] {
    read_info();
    return 0;
  });
}

namespace {

// /final/levels: every level of the final policy, with the analysis
// records of each (its hosts' test results, their validation) and the
// training points it was last evaluated on (moved from their checkpoint
// place).
void write_final_levels(hid_t f, hid_t fin, const std::vector<const sbb::Level*>& levels,
                        const sbb::RunState& state, const AnalysisRecords& analysis) {
  h5::Handle lv = h5::create_group(fin, "levels");
  for (size_t l = 0; l < levels.size(); ++l) {
    h5::Handle g = h5::create_group(lv.id(), "level_" + std::to_string(l));
    h5::set_bool_attr(g.id(), "frozen", l < state.frozen.size());
    write_level(g.id(), *levels[l]);
    if (l < analysis.host_tests.size() && !analysis.host_tests[l].empty()) {
      h5::Handle t = h5::create_group(g.id(), "test");
      write_table(t.id(), host_test_columns(), Shape{}, analysis.host_tests[l], once());
    }
    if (l < analysis.level_validation.size() && analysis.level_validation[l].champion >= 0) {
      const sbb::LevelValidation& v = analysis.level_validation[l];
      h5::Handle t = h5::create_group(g.id(), "validation");
      std::vector<int32_t> solved;
      std::vector<double> mean_G;
      for (const sbb::SetResult& r : v.hosts) {
        solved.push_back(r.solved);
        mean_G.push_back(r.mean_G);
      }
      h5::create(t.id(), "solved", solved, 0, once());
      h5::create(t.id(), "mean_G", mean_G, 0, once());
      h5::set_attr(t.id(), "champion", static_cast<int64_t>(v.champion));
    }
    const std::string training = std::string(kTrainingPoints) + "/level_" + std::to_string(l);
    if (h5::exists(f, training))
      h5::move(f, training, "final/levels/level_" + std::to_string(l) + "/training");
  }
}

// /final/champion: which host, its results on both sets, its policy tree
// and the validation of every top-level host.
void write_champion(hid_t fin, const sbb::ChampionReport& report,
                    const std::vector<sbb::Point>& validation, const std::vector<sbb::Point>& test,
                    const std::vector<const sbb::Level*>& levels, const AnalysisRecords& analysis) {
  h5::Handle c = h5::create_group(fin, "champion");
  h5::set_attr(c.id(), "level", static_cast<int64_t>(report.level));
  h5::set_attr(c.id(), "host", static_cast<int64_t>(report.host));
  h5::set_attr(c.id(), "host_id", report.host_id);
  {
    h5::Handle g = h5::create_group(c.id(), "validation");
    write_results(g.id(), report.validation.outcomes, validation, report.validation);
  }
  {
    h5::Handle g = h5::create_group(c.id(), "test");
    write_results(g.id(), report.test.outcomes, test, report.test);
  }
  if (analysis.policy_tree) {
    h5::Handle g = h5::create_group(c.id(), "tree");
    write_table(g.id(), policy_node_columns(), Shape{},
                policy_tree(levels, report.level, report.host), once());
  }
  {
    h5::Handle g = h5::create_group(c.id(), "validation_hosts");
    std::vector<int32_t> solved(report.validation_solved.begin(),
                                report.validation_solved.end());
    h5::create(g.id(), "solved", solved, 0, once());
    h5::create(g.id(), "mean_G", report.validation_mean_G, 0, once());
  }
}

}  // namespace

void RunFile::write_final(const sbb::RunState& state, const sbb::ChampionReport& report,
                          const std::vector<sbb::Point>& validation,
                          const std::vector<sbb::Point>& test,
                          const std::vector<sbb::EpisodeTrace>& test_traces,
                          const AnalysisRecords& analysis) {
  if (info_.complete) throw std::logic_error(path_ + ": the run is already complete");
  if (test_traces.size() > test.size() || report.test.outcomes.size() != test.size() ||
      report.validation.outcomes.size() != validation.size())
    throw std::invalid_argument("write_final: at most one test trace and one outcome per test "
                                "point, one validation outcome per validation point");
  const std::vector<const sbb::Level*> levels = policy_levels(state);
  if (report.level < 0 || static_cast<size_t>(report.level) >= levels.size())
    throw std::invalid_argument("write_final: the champion's level is not in the state");
  EpisodeBatch batch(info_.state_dim, info_.raw_dim, info_.path_levels);
  for (size_t i = 0; i < test_traces.size(); ++i) {
    EpisodeInfo info;
    info.set = EpisodeSet::test;
    info.generation = state.generation;
    info.level = report.level;
    info.host = report.host;
    info.host_id = report.host_id;
    info.point = test[i];
    info.seed = info_.evaluation_seed;
    info.mode = info_.evaluation_mode;
    info.outcome = report.test.outcomes[i];
    batch.add(info, test_traces[i], levels);
  }
  commit(
      [&](hid_t f) {
        h5::Handle fin = h5::create_group(f, "final");
        h5::set_attr(fin.id(), "levels", static_cast<int64_t>(levels.size()));
        h5::set_attr(fin.id(), "frozen_levels", static_cast<int64_t>(state.frozen.size()));
        h5::set_attr(fin.id(), "generations", state.generation);
        write_final_levels(f, fin.id(), levels, state, analysis);
        {
          h5::Handle g = h5::create_group(fin.id(), "validation_points");
          write_points(g.id(), validation);
        }
        {
          h5::Handle g = h5::create_group(fin.id(), "test_points");
          write_points(g.id(), test);
        }
        write_champion(fin.id(), report, validation, test, levels, analysis);
        if (h5::exists(f, kTrainingPoints)) h5::unlink(f, kTrainingPoints);
        batch.append_to(f);
        replace_checkpoint(f, state);
        h5::set_bool_attr(f, "complete", true);
      },
      true);
  info_.episodes += batch.episodes();
  info_.steps += batch.steps();
  info_.checkpoint_generation = state.generation;
  info_.complete = true;
  info_.final_levels = static_cast<int>(levels.size());
}

// --- reading ----------------------------------------------------------------

std::vector<sbb::Level> RunFile::final_levels() const {
  if (!info_.complete)
    throw std::runtime_error(path_ + ": the run is not complete, so it has no final levels yet");
  return guarded(path_, [&] {
    h5::Handle f = h5::open_file(path_, false);
    h5::Handle fin = h5::open_group(f.id(), "final");
    const int64_t n = h5::attr_int(fin.id(), "levels");
    if (n < 1 || n > sbb::kMaxLevels)
      throw std::runtime_error(path_ + ": /final holds " + std::to_string(n) + " levels (damaged)");
    h5::Handle lv = h5::open_group(fin.id(), "levels");
    std::vector<sbb::Level> out;
    for (int64_t l = 0; l < n; ++l) {
      h5::Handle g = h5::open_group(lv.id(), "level_" + std::to_string(l));
      out.push_back(read_level(g.id(), shape()));
    }
    return out;
  });
}

ChampionRecord RunFile::champion() const {
  if (!info_.complete)
    throw std::runtime_error(path_ + ": the run is not complete, so it has no champion yet");
  return guarded(path_, [&] {
    h5::Handle f = h5::open_file(path_, false);
    h5::Handle fin = h5::open_group(f.id(), "final");
    h5::Handle c = h5::open_group(fin.id(), "champion");
    ChampionRecord r;
    r.level = static_cast<int>(h5::attr_int(c.id(), "level"));
    r.host = static_cast<int>(h5::attr_int(c.id(), "host"));
    r.host_id = h5::attr_int(c.id(), "host_id");
    {
      h5::Handle g = h5::open_group(fin.id(), "validation_points");
      r.validation_points = read_points(g.id());
    }
    {
      h5::Handle g = h5::open_group(fin.id(), "test_points");
      r.test_points = read_points(g.id());
    }
    {
      h5::Handle g = h5::open_group(c.id(), "validation");
      r.validation = read_results(g.id());
    }
    {
      h5::Handle g = h5::open_group(c.id(), "test");
      r.test = read_results(g.id());
    }
    {
      h5::Handle g = h5::open_group(c.id(), "validation_hosts");
      std::vector<int32_t> solved = h5::read_all<int32_t>(g.id(), "solved");
      r.validation_solved.assign(solved.begin(), solved.end());
      r.validation_mean_G = h5::read_all<double>(g.id(), "mean_G");
    }
    return r;
  });
}

std::vector<GenerationStats> RunFile::generations() const {
  return guarded(path_, [&] {
    h5::Handle f = h5::open_file(path_, false);
    h5::Handle g = h5::open_group(f.id(), kGenerations);
    std::vector<GenerationStats> out = read_table(g.id(), generation_columns());
    h5::Handle h = h5::open_group(f.id(), kGenerationHosts);
    for (const GenerationHost& r : read_table(h.id(), generation_host_columns())) {
      if (r.generation < 0 || static_cast<size_t>(r.generation) >= out.size())
        throw std::runtime_error(path_ + ": /generation_hosts names generation " +
                                 std::to_string(r.generation) + " (damaged file)");
      GenerationStats& s = out[static_cast<size_t>(r.generation)];
      s.host_ids.push_back(r.host_id);
      s.host_shared.push_back(r.shared);
    }
    return out;
  });
}

LoggedEpisode RunFile::episode(int64_t n) const {
  try {
    return guarded(path_, [&] {
      h5::Handle f = h5::open_file(path_, false);
      return read_episode(f.id(), n);
    });
  } catch (const std::out_of_range& e) {
    throw std::out_of_range(path_ + ": " + e.what());
  }
}

EpisodeReader RunFile::log() const {
  return guarded(path_, [&] { return EpisodeReader(path_); });
}

std::vector<sbb::Level> load_levels(const std::string& path, int levels) {
  RunFile rf = RunFile::open(path);
  if (!rf.info().complete)
    throw std::runtime_error(path + ": the run is not complete; only a finished run's levels can "
                             "be loaded");
  std::vector<sbb::Level> out = rf.final_levels();
  if (levels > static_cast<int>(out.size()))
    throw std::runtime_error(path + ": holds " + std::to_string(out.size()) + " level(s); " +
                             std::to_string(levels) + " requested");
  if (levels > 0) out.resize(static_cast<size_t>(levels));
  return out;
}

std::vector<sbb::Level> load_levels(const std::string& path, int levels, const sbb::Task& task,
                                    int registers) {
  RunFile rf = RunFile::open(path);
  const RunInfo& i = rf.info();
  if (i.domain != task.domain() || i.state_dim != task.state_dim() ||
      i.num_actions != task.num_actions() || i.registers != registers)
    throw std::runtime_error(
        path + ": its levels were evolved for domain \"" + i.domain + "\" (" +
        std::to_string(i.state_dim) + " state variables, " + std::to_string(i.num_actions) +
        " actions, " + std::to_string(i.registers) + " registers); this run has \"" +
        std::string(task.domain()) + "\" (" + std::to_string(task.state_dim()) + ", " +
        std::to_string(task.num_actions()) + ", " + std::to_string(registers) + ")");
  return load_levels(path, levels);
}

}  // namespace runfile
