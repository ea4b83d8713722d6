// runfile/episode_log.cpp: the concatenated episode log, over
// the /episodes and /steps tables records.h declares.
#include "runfile/episode_log.h"

#include <hdf5.h>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <stdexcept>
#include <string>

#include "base/fs.h"
#include "runfile/h5.h"

namespace runfile {

namespace {

// The attribute that makes a file a scratch log of --log: the run file its
// episodes were played from.
constexpr const char* kEpisodesOf = "episodes_of";

constexpr const char* kIndex = "episodes";
constexpr const char* kSteps = "steps";
// /steps attribute: the log stores no observations (they are the raw states).
constexpr const char* kObservationIsRaw = "observation_is_raw_state";

h5::Storage index_storage() { return {kEpisodeChunkRows, kDeflateLevel}; }
h5::Storage step_storage() { return {kStepChunkRows, kDeflateLevel}; }

// The step columns a log stores.
Columns<StepRow> stored_step_columns(bool observation_is_raw) {
  Columns<StepRow> c = step_columns();
  if (observation_is_raw) c.erase(c.begin());  // "observation"
  return c;
}

}  // namespace

void EpisodeBatch::add(EpisodeInfo info, const sbb::EpisodeTrace& trace,
                       const std::vector<const sbb::Level*>& levels) {
  const auto sd = static_cast<size_t>(state_dim_), rd = static_cast<size_t>(raw_dim_);
  // Check everything first, so that a refused episode leaves the batch as it was.
  if (trace.steps.empty()) throw std::logic_error("episode log: an episode without steps");
  if (trace.final_observation.size() != sd || trace.final_raw_state.size() != rd)
    throw std::logic_error("episode log: final observation or raw state of the wrong size");
  for (const sbb::TraceStep& ts : trace.steps) {
    if (ts.observation.size() != sd || ts.raw_state.size() != rd)
      throw std::logic_error("episode log: observation or raw state of the wrong size");
    const sbb::Decision& d = ts.decision;
    if (d.levels != info.level + 1 || d.levels > path_levels_)
      throw std::logic_error("episode log: a decision over " + std::to_string(d.levels) +
                             " levels in an episode of a level-" + std::to_string(info.level) +
                             " host");
    for (int l = 0; l < info.level; ++l) {
      const sbb::LevelChoice& c = d.choices[static_cast<size_t>(d.levels - 1 - l)];
      if (static_cast<size_t>(l) >= levels.size() || c.host < 0 ||
          static_cast<size_t>(c.host) >= levels[static_cast<size_t>(l)]->hosts.size())
        throw std::logic_error("episode log: a decision names a host the levels lack");
    }
  }
  EpisodeRow row;
  row.info = std::move(info);
  row.info.start = steps();
  row.info.length = static_cast<int64_t>(trace.steps.size());
  row.final_observation = trace.final_observation;
  row.final_raw_state = trace.final_raw_state;
  const EpisodeInfo& ei = row.info;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const sbb::TraceStep& ts : trace.steps) {
    const sbb::Decision& d = ts.decision;
    StepRow st;
    st.observation = ts.observation;
    st.raw_state = ts.raw_state;
    st.action = d.action;
    st.reward = ts.step.reward;
    st.terminated = ts.step.terminated;
    st.truncated = ts.step.truncated;
    // choices[0] is the top level, choices[levels - 1] level 0.
    for (int l = 0; l < path_levels_; ++l) {
      const auto k = static_cast<size_t>(l);
      if (l < d.levels) {
        const sbb::LevelChoice& c = d.choices[static_cast<size_t>(d.levels - 1 - l)];
        st.path_host[k] = c.host;
        st.path_host_id[k] =
            l < ei.level ? levels[k]->hosts[static_cast<size_t>(c.host)].id : ei.host_id;
        st.path_symbiont[k] = c.symbiont_id;
        st.path_bid[k] = c.bid;
      } else {
        st.path_host[k] = -1;
        st.path_host_id[k] = -1;
        st.path_symbiont[k] = -1;
        st.path_bid[k] = nan;
      }
    }
    steps_.push_back(std::move(st));
  }
  episodes_.push_back(std::move(row));
}

void EpisodeBatch::append_to(hid_t file) const {
  if (episodes_.empty()) return;
  h5::Handle idx = h5::open_group(file, kIndex);
  h5::Handle st = h5::open_group(file, kSteps);
  const bool raw_only = h5::attr_bool(st.id(), kObservationIsRaw);
  if (raw_only)
    for (const StepRow& s : steps_)
      if (s.observation.size() != s.raw_state.size() ||
          std::memcmp(s.observation.data(), s.raw_state.data(), s.raw_state.size() * sizeof(double)) != 0)
        throw std::logic_error("episode log: an observation differs from its raw state in a log "
                               "that stores only raw states");
  const Columns<StepRow> step_cols = stored_step_columns(raw_only);
  const auto first = static_cast<int64_t>(table_rows(st.id(), step_cols));
  std::vector<EpisodeRow> rows = episodes_;
  for (EpisodeRow& r : rows) r.info.start += first;
  const Shape shape{state_dim_, raw_dim_, path_levels_};
  append_table(idx.id(), episode_columns(), shape, rows);
  append_table(st.id(), step_cols, shape, steps_);
}

int64_t add_to_episode_log(const std::string& path, const EpisodeBatch& batch,
                           const std::string& source) {
  namespace fs = std::filesystem;
  const std::string tmp = path + ".tmp";
  std::error_code ec;
  fs::remove(tmp, ec);
  if (fs::exists(path)) {
    if (!h5::is_hdf5(path))
      throw std::runtime_error(path + ": not an HDF5 file; --log adds episodes to a log it made "
                               "(give a new file name)");
    {
      h5::Handle f = h5::open_file(path, false);
      if (!h5::has_attr(f.id(), kEpisodesOf) || !h5::exists(f.id(), kIndex) ||
          !h5::exists(f.id(), kSteps))
        throw std::runtime_error(path + ": not an episode log made by --log (a run file, or "
                                 "another HDF5 file); give a new file name");
      const EpisodeReader r(f.id());
      const Shape want{batch.state_dim(), batch.raw_dim(), batch.path_levels()};
      if (r.shape().state != want.state || r.shape().raw != want.raw || r.shape().path != want.path)
        throw std::runtime_error(
            path + ": its episodes have " + std::to_string(r.shape().state) + " observations, " +
            std::to_string(r.shape().raw) + " raw state values and " +
            std::to_string(r.shape().path) + " decision levels; this one " +
            std::to_string(want.state) + ", " + std::to_string(want.raw) + " and " +
            std::to_string(want.path) + " (another domain or hierarchy): give a new file name");
    }
    fs::copy_file(path, tmp);
  } else {
    h5::Handle f = h5::create_file(tmp);
    create_episode_log(f.id(), batch.state_dim(), batch.raw_dim(), batch.path_levels(), false);
    h5::set_attr(f.id(), kEpisodesOf, source);
  }
  int64_t total = 0;
  {
    h5::Handle f = h5::open_file(tmp, true);
    batch.append_to(f.id());
    total = EpisodeReader(f.id()).episodes();
  }
  base::rename_durably(tmp, path);
  return total;
}

void create_episode_log(hid_t file, int state_dim, int raw_dim, int path_levels,
                        bool observation_is_raw_state) {
  if (path_levels < 1 || path_levels > kMaxPathLevels)
    throw std::invalid_argument("episode log: path_levels out of range");
  if (observation_is_raw_state && state_dim != raw_dim)
    throw std::invalid_argument("episode log: observations can be raw states only if sizes agree");
  const Shape shape{state_dim, raw_dim, path_levels};
  h5::Handle idx = h5::create_group(file, kIndex);
  h5::set_attr(idx.id(), "path_levels", static_cast<int64_t>(path_levels));
  create_table(idx.id(), episode_columns(), shape, index_storage());
  h5::Handle st = h5::create_group(file, kSteps);
  h5::set_bool_attr(st.id(), kObservationIsRaw, observation_is_raw_state);
  create_table(st.id(), stored_step_columns(observation_is_raw_state), shape, step_storage());
}

bool observation_is_raw_state(hid_t file) {
  h5::Handle st = h5::open_group(file, kSteps);
  return h5::attr_bool(st.id(), kObservationIsRaw);
}

int path_levels(hid_t file) {
  h5::Handle st = h5::open_group(file, kSteps);
  return static_cast<int>(h5::dims(st.id(), "path_host").cols);
}

int64_t episode_count(hid_t file) {
  h5::Handle idx = h5::open_group(file, kIndex);
  return static_cast<int64_t>(table_rows(idx.id(), episode_columns()));
}

int64_t step_count(hid_t file) {
  h5::Handle st = h5::open_group(file, kSteps);
  return static_cast<int64_t>(h5::dims(st.id(), "action").rows);
}

std::vector<EpisodeSet> episode_sets(hid_t file) {
  h5::Handle idx = h5::open_group(file, kIndex);
  std::vector<EpisodeSet> out;
  for (const EpisodeRow& r : read_table(idx.id(), episode_columns())) out.push_back(r.info.set);
  return out;
}

EpisodeReader::EpisodeReader(hid_t file) { open_all(file); }

EpisodeReader::EpisodeReader(const std::string& path) : file_(h5::open_file(path, false)) {
  open_all(file_.id());
}

void EpisodeReader::open_all(hid_t file) {
  index_ = h5::open_group(file, kIndex);
  steps_group_ = h5::open_group(file, kSteps);
  observation_is_raw_ = h5::attr_bool(steps_group_.id(), kObservationIsRaw);
  episode_table_.emplace(index_.id(), episode_columns());
  step_table_.emplace(steps_group_.id(), step_columns());
  episodes_ = static_cast<int64_t>(episode_table_->rows());
  steps_ = static_cast<int64_t>(h5::dims(steps_group_.id(), "action").rows);
  shape_.raw = static_cast<int>(h5::dims(steps_group_.id(), "raw_state").cols);
  shape_.state = observation_is_raw_ ? shape_.raw : static_cast<int>(h5::dims(steps_group_.id(), "observation").cols);
  shape_.path = static_cast<int>(h5::dims(steps_group_.id(), "path_host").cols);
}

LoggedEpisode EpisodeReader::read(int64_t n) const {
  if (n < 0 || n >= episodes_)
    throw std::out_of_range("episode " + std::to_string(n) + " is out of range: the file holds " +
                            (episodes_ == 0 ? std::string("no episodes")
                                            : "episodes 0.." + std::to_string(episodes_ - 1)));
  EpisodeRow row = std::move(episode_table_->read(static_cast<hsize_t>(n), 1).front());
  LoggedEpisode e;
  e.state_dim = shape_.state;
  e.raw_dim = shape_.raw;
  e.path_levels = shape_.path;
  e.info = row.info;
  const EpisodeInfo& i = e.info;
  if (i.start < 0 || i.length < 1 || i.start + i.length > steps_)
    throw std::runtime_error("episode " + std::to_string(n) + ": steps " + std::to_string(i.start) +
                             "+" + std::to_string(i.length) + " lie outside the " +
                             std::to_string(steps_) + " logged steps (damaged file)");
  const std::vector<StepRow> steps =
      step_table_->read(static_cast<hsize_t>(i.start), static_cast<hsize_t>(i.length));
  const auto L = static_cast<size_t>(shape_.path);
  for (const StepRow& s : steps) {
    const std::vector<double>& obs = observation_is_raw_ ? s.raw_state : s.observation;
    e.observations.insert(e.observations.end(), obs.begin(), obs.end());
    e.raw_states.insert(e.raw_states.end(), s.raw_state.begin(), s.raw_state.end());
    e.actions.push_back(s.action);
    e.rewards.push_back(s.reward);
    e.terminated.push_back(s.terminated ? 1 : 0);
    e.truncated.push_back(s.truncated ? 1 : 0);
    e.path_host.insert(e.path_host.end(), s.path_host.begin(), s.path_host.begin() + L);
    e.path_host_id.insert(e.path_host_id.end(), s.path_host_id.begin(), s.path_host_id.begin() + L);
    e.path_symbiont.insert(e.path_symbiont.end(), s.path_symbiont.begin(), s.path_symbiont.begin() + L);
    e.path_bid.insert(e.path_bid.end(), s.path_bid.begin(), s.path_bid.begin() + L);
  }
  e.observations.insert(e.observations.end(), row.final_observation.begin(), row.final_observation.end());
  e.raw_states.insert(e.raw_states.end(), row.final_raw_state.begin(), row.final_raw_state.end());
  return e;
}

LoggedEpisode read_episode(hid_t file, int64_t n) { return EpisodeReader(file).read(n); }

void truncate_episode_log(hid_t file, int64_t episodes) {
  const int64_t count = episode_count(file);
  if (episodes >= count) return;
  h5::Handle idx = h5::open_group(file, kIndex);
  h5::Handle st = h5::open_group(file, kSteps);
  const auto keep = static_cast<hsize_t>(episodes < 0 ? 0 : episodes);
  hsize_t steps = 0;
  if (keep > 0) {
    const EpisodeInfo last = TableReader<EpisodeRow>(idx.id(), episode_columns()).read(keep - 1, 1)[0].info;
    steps = static_cast<hsize_t>(last.start + last.length);
  }
  truncate_table(idx.id(), episode_columns(), keep);
  truncate_table(st.id(), step_columns(), steps);
}

}  // namespace runfile
