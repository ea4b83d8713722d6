// experiments/runfile/episode_log.cpp: the concatenated episode log.
#include "experiments/runfile/episode_log.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "experiments/runfile/h5.h"

namespace runfile {

namespace {

constexpr const char* kIndex = "episodes";
constexpr const char* kSteps = "steps";

h5::Storage index_storage() { return {kEpisodeChunkRows, kDeflateLevel}; }
h5::Storage step_storage() { return {kStepChunkRows, kDeflateLevel}; }

h5::Handle set_type() {
  return h5::enum_type({kEpisodeSetNames[0], kEpisodeSetNames[1], kEpisodeSetNames[2]});
}

}  // namespace

const std::vector<std::string>& episode_datasets() {
  static const std::vector<std::string> names = {
      "start",  "length", "set", "generation", "level", "host", "host_id", "point_id", "point",
      "seed", "mode_points", "mode_reward", "context_known", "context_episodes",
      "context_sum_return", "G", "solved", "steps", "raw_return", "reason", "final_observation",
      "final_raw_state"};
  return names;
}

const std::vector<std::string>& step_datasets() {
  static const std::vector<std::string> names = {
      "observation", "raw_state", "action", "reward", "terminated", "truncated",
      "path_host",   "path_host_id", "path_symbiont", "path_bid"};
  return names;
}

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
  start_.push_back(steps());
  length_.push_back(static_cast<int64_t>(trace.steps.size()));
  set_.push_back(static_cast<int8_t>(info.set));
  generation_.push_back(info.generation);
  level_.push_back(info.level);
  host_.push_back(info.host);
  host_id_.push_back(info.host_id);
  point_id_.push_back(info.point.id);
  point_.insert(point_.end(), info.point.v.begin(), info.point.v.end());
  seed_.push_back(info.seed);
  mode_points_.push_back(info.mode.points);
  mode_reward_.push_back(info.mode.reward);
  ctx_known_.push_back(info.context_known ? 1 : 0);
  ctx_episodes_.push_back(info.context.episodes);
  ctx_sum_.push_back(info.context.sum_return);
  G_.push_back(info.outcome.G);
  solved_.push_back(info.outcome.solved ? 1 : 0);
  steps_.push_back(info.outcome.steps);
  raw_return_.push_back(info.outcome.raw_return);
  reason_.push_back(info.outcome.reason);
  final_obs_.insert(final_obs_.end(), trace.final_observation.begin(), trace.final_observation.end());
  final_raw_.insert(final_raw_.end(), trace.final_raw_state.begin(), trace.final_raw_state.end());

  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const sbb::TraceStep& ts : trace.steps) {
    const sbb::Decision& d = ts.decision;
    obs_.insert(obs_.end(), ts.observation.begin(), ts.observation.end());
    raw_.insert(raw_.end(), ts.raw_state.begin(), ts.raw_state.end());
    action_.push_back(d.action);
    reward_.push_back(ts.step.reward);
    terminated_.push_back(ts.step.terminated ? 1 : 0);
    truncated_.push_back(ts.step.truncated ? 1 : 0);
    // choices[0] is the top level, choices[levels - 1] level 0.
    for (int l = 0; l < path_levels_; ++l) {
      if (l < d.levels) {
        const sbb::LevelChoice& c = d.choices[static_cast<size_t>(d.levels - 1 - l)];
        const int64_t id =
            l < info.level ? levels[static_cast<size_t>(l)]->hosts[static_cast<size_t>(c.host)].id
                           : info.host_id;
        path_host_.push_back(c.host);
        path_host_id_.push_back(id);
        path_symbiont_.push_back(c.symbiont_id);
        bid_.push_back(c.bid);
      } else {
        path_host_.push_back(-1);
        path_host_id_.push_back(-1);
        path_symbiont_.push_back(-1);
        bid_.push_back(nan);
      }
    }
  }
}

void EpisodeBatch::append_to(hid_t file) const {
  if (length_.empty()) return;
  h5::Handle idx = h5::open_group(file, kIndex);
  h5::Handle st = h5::open_group(file, kSteps);
  const auto first = static_cast<int64_t>(h5::dims(st.id(), "action").rows);
  std::vector<int64_t> start = start_;
  for (int64_t& s : start) s += first;
  const auto sd = static_cast<hsize_t>(state_dim_), rd = static_cast<hsize_t>(raw_dim_);
  const auto pl = static_cast<hsize_t>(path_levels_);

  h5::append(idx.id(), "start", start, 0);
  h5::append(idx.id(), "length", length_, 0);
  h5::Handle t = set_type();
  h5::append(idx.id(), "set", t.id(), set_.data(), set_.size());
  h5::append(idx.id(), "generation", generation_, 0);
  h5::append(idx.id(), "level", level_, 0);
  h5::append(idx.id(), "host", host_, 0);
  h5::append(idx.id(), "host_id", host_id_, 0);
  h5::append(idx.id(), "point_id", point_id_, 0);
  h5::append(idx.id(), "point", point_, sbb::kMaxPointDim);
  h5::append(idx.id(), "seed", seed_, 0);
  h5::append(idx.id(), "mode_points", mode_points_, 0);
  h5::append(idx.id(), "mode_reward", mode_reward_, 0);
  h5::append_bools(idx.id(), "context_known", ctx_known_);
  h5::append(idx.id(), "context_episodes", ctx_episodes_, 0);
  h5::append(idx.id(), "context_sum_return", ctx_sum_, 0);
  h5::append(idx.id(), "G", G_, 0);
  h5::append_bools(idx.id(), "solved", solved_);
  h5::append(idx.id(), "steps", steps_, 0);
  h5::append(idx.id(), "raw_return", raw_return_, 0);
  h5::append(idx.id(), "reason", reason_, 0);
  h5::append(idx.id(), "final_observation", final_obs_, sd);
  h5::append(idx.id(), "final_raw_state", final_raw_, rd);

  h5::append(st.id(), "observation", obs_, sd);
  h5::append(st.id(), "raw_state", raw_, rd);
  h5::append(st.id(), "action", action_, 0);
  h5::append(st.id(), "reward", reward_, 0);
  h5::append_bools(st.id(), "terminated", terminated_);
  h5::append_bools(st.id(), "truncated", truncated_);
  h5::append(st.id(), "path_host", path_host_, pl);
  h5::append(st.id(), "path_host_id", path_host_id_, pl);
  h5::append(st.id(), "path_symbiont", path_symbiont_, pl);
  h5::append(st.id(), "path_bid", bid_, pl);
}

void create_episode_log(hid_t file, int state_dim, int raw_dim, int path_levels) {
  if (path_levels < 1 || path_levels > kMaxPathLevels)
    throw std::invalid_argument("episode log: path_levels out of range");
  const auto sd = static_cast<hsize_t>(state_dim), rd = static_cast<hsize_t>(raw_dim);
  const auto pl = static_cast<hsize_t>(path_levels);
  const h5::Storage is = index_storage(), ss = step_storage();
  h5::Handle idx = h5::create_group(file, kIndex);
  h5::set_attr(idx.id(), "path_levels", static_cast<int64_t>(path_levels));
  h5::create(idx.id(), "start", std::vector<int64_t>{}, 0, is);
  h5::create(idx.id(), "length", std::vector<int64_t>{}, 0, is);
  h5::Handle t = set_type();
  h5::create(idx.id(), "set", t.id(), 0, 0, nullptr, is);
  h5::create(idx.id(), "generation", std::vector<int64_t>{}, 0, is);
  h5::create(idx.id(), "level", std::vector<int32_t>{}, 0, is);
  h5::create(idx.id(), "host", std::vector<int32_t>{}, 0, is);
  h5::create(idx.id(), "host_id", std::vector<int64_t>{}, 0, is);
  h5::create(idx.id(), "point_id", std::vector<int64_t>{}, 0, is);
  h5::create(idx.id(), "point", std::vector<double>{}, sbb::kMaxPointDim, is);
  h5::create(idx.id(), "seed", std::vector<uint64_t>{}, 0, is);
  h5::create(idx.id(), "mode_points", std::vector<int32_t>{}, 0, is);
  h5::create(idx.id(), "mode_reward", std::vector<int32_t>{}, 0, is);
  h5::create_bools(idx.id(), "context_known", {}, is);
  h5::create(idx.id(), "context_episodes", std::vector<int64_t>{}, 0, is);
  h5::create(idx.id(), "context_sum_return", std::vector<double>{}, 0, is);
  h5::create(idx.id(), "G", std::vector<double>{}, 0, is);
  h5::create_bools(idx.id(), "solved", {}, is);
  h5::create(idx.id(), "steps", std::vector<int32_t>{}, 0, is);
  h5::create(idx.id(), "raw_return", std::vector<double>{}, 0, is);
  h5::create(idx.id(), "reason", std::vector<int32_t>{}, 0, is);
  h5::create(idx.id(), "final_observation", std::vector<double>{}, sd, is);
  h5::create(idx.id(), "final_raw_state", std::vector<double>{}, rd, is);

  h5::Handle st = h5::create_group(file, kSteps);
  h5::create(st.id(), "observation", std::vector<double>{}, sd, ss);
  h5::create(st.id(), "raw_state", std::vector<double>{}, rd, ss);
  h5::create(st.id(), "action", std::vector<int32_t>{}, 0, ss);
  h5::create(st.id(), "reward", std::vector<double>{}, 0, ss);
  h5::create_bools(st.id(), "terminated", {}, ss);
  h5::create_bools(st.id(), "truncated", {}, ss);
  h5::create(st.id(), "path_host", std::vector<int32_t>{}, pl, ss);
  h5::create(st.id(), "path_host_id", std::vector<int64_t>{}, pl, ss);
  h5::create(st.id(), "path_symbiont", std::vector<int64_t>{}, pl, ss);
  h5::create(st.id(), "path_bid", std::vector<double>{}, pl, ss);
}

int path_levels(hid_t file) {
  h5::Handle st = h5::open_group(file, kSteps);
  return static_cast<int>(h5::dims(st.id(), "path_host").cols);
}

int64_t episode_count(hid_t file) {
  h5::Handle idx = h5::open_group(file, kIndex);
  return static_cast<int64_t>(h5::dims(idx.id(), "length").rows);
}

int64_t step_count(hid_t file) {
  h5::Handle st = h5::open_group(file, kSteps);
  return static_cast<int64_t>(h5::dims(st.id(), "action").rows);
}

std::vector<EpisodeSet> episode_sets(hid_t file) {
  h5::Handle idx = h5::open_group(file, kIndex);
  const hsize_t n = h5::dims(idx.id(), "set").rows;
  std::vector<int8_t> raw(n);
  h5::Handle t = set_type();
  h5::read(idx.id(), "set", t.id(), 0, n, raw.data());
  std::vector<EpisodeSet> out;
  for (int8_t s : raw) out.push_back(static_cast<EpisodeSet>(s));
  return out;
}

EpisodeReader::EpisodeReader(hid_t file) { open_all(file); }

EpisodeReader::EpisodeReader(const std::string& path) : file_(h5::open_file(path, false)) {
  open_all(file_.id());
}

void EpisodeReader::open_all(hid_t file) {
  h5::Handle idx = h5::open_group(file, kIndex);
  h5::Handle st = h5::open_group(file, kSteps);
  for (const std::string& name : episode_datasets()) index_.emplace(name, h5::open_dataset(idx.id(), name));
  for (const std::string& name : step_datasets()) steps_ds_.emplace(name, h5::open_dataset(st.id(), name));
  bool_type_ = h5::bool_type();
  set_type_ = set_type();
  episodes_ = static_cast<int64_t>(h5::dataset_dims(index("length")).rows);
  steps_ = static_cast<int64_t>(h5::dataset_dims(step("action")).rows);
  state_dim_ = static_cast<int>(h5::dataset_dims(step("observation")).cols);
  raw_dim_ = static_cast<int>(h5::dataset_dims(step("raw_state")).cols);
  path_levels_ = static_cast<int>(h5::dataset_dims(step("path_host")).cols);
}

LoggedEpisode EpisodeReader::read(int64_t n) const {
  if (n < 0 || n >= episodes_)
    throw std::out_of_range("episode " + std::to_string(n) + " is out of range: the file holds " +
                            (episodes_ == 0 ? std::string("no episodes")
                                            : "episodes 0.." + std::to_string(episodes_ - 1)));
  const auto row = static_cast<hsize_t>(n);
  auto one = [&](const char* name, auto zero) {
    decltype(zero) v{};
    h5::read_from(index(name), h5::native<decltype(zero)>(), row, 1, &v);
    return v;
  };
  auto flag = [&](const char* name) {
    uint8_t v = 0;
    h5::read_from(index(name), bool_type_.id(), row, 1, &v);
    return v != 0;
  };
  LoggedEpisode e;
  e.state_dim = state_dim_;
  e.raw_dim = raw_dim_;
  e.path_levels = path_levels_;
  EpisodeInfo& i = e.info;
  i.start = one("start", int64_t{});
  i.length = one("length", int64_t{});
  int8_t set = 0;
  h5::read_from(index("set"), set_type_.id(), row, 1, &set);
  i.set = static_cast<EpisodeSet>(set);
  i.generation = one("generation", int64_t{});
  i.level = one("level", int32_t{});
  i.host = one("host", int32_t{});
  i.host_id = one("host_id", int64_t{});
  i.point.id = one("point_id", int64_t{});
  h5::read_from(index("point"), h5::native<double>(), row, 1, i.point.v.data());
  i.seed = one("seed", uint64_t{});
  i.mode.points = one("mode_points", int32_t{});
  i.mode.reward = one("mode_reward", int32_t{});
  i.context_known = flag("context_known");
  i.context.episodes = one("context_episodes", int64_t{});
  i.context.sum_return = one("context_sum_return", double{});
  i.outcome.G = one("G", double{});
  i.outcome.solved = flag("solved");
  i.outcome.steps = one("steps", int32_t{});
  i.outcome.raw_return = one("raw_return", double{});
  i.outcome.reason = one("reason", int32_t{});
  if (i.start < 0 || i.length < 1 || i.start + i.length > steps_)
    throw std::runtime_error("episode " + std::to_string(n) + ": steps " + std::to_string(i.start) +
                             "+" + std::to_string(i.length) + " lie outside the " +
                             std::to_string(steps_) + " logged steps (damaged file)");

  const auto first = static_cast<hsize_t>(i.start), len = static_cast<hsize_t>(i.length);
  const auto sd = static_cast<size_t>(state_dim_), rd = static_cast<size_t>(raw_dim_);
  const auto L = static_cast<size_t>(path_levels_);
  e.observations.resize((len + 1) * sd);
  h5::read_from(step("observation"), h5::native<double>(), first, len, e.observations.data());
  h5::read_from(index("final_observation"), h5::native<double>(), row, 1,
                e.observations.data() + len * sd);
  e.raw_states.resize((len + 1) * rd);
  h5::read_from(step("raw_state"), h5::native<double>(), first, len, e.raw_states.data());
  h5::read_from(index("final_raw_state"), h5::native<double>(), row, 1,
                e.raw_states.data() + len * rd);
  e.actions.resize(len);
  h5::read_from(step("action"), h5::native<int32_t>(), first, len, e.actions.data());
  e.rewards.resize(len);
  h5::read_from(step("reward"), h5::native<double>(), first, len, e.rewards.data());
  e.terminated.resize(len);
  h5::read_from(step("terminated"), bool_type_.id(), first, len, e.terminated.data());
  e.truncated.resize(len);
  h5::read_from(step("truncated"), bool_type_.id(), first, len, e.truncated.data());
  e.path_host.resize(len * L);
  h5::read_from(step("path_host"), h5::native<int32_t>(), first, len, e.path_host.data());
  e.path_host_id.resize(len * L);
  h5::read_from(step("path_host_id"), h5::native<int64_t>(), first, len, e.path_host_id.data());
  e.path_symbiont.resize(len * L);
  h5::read_from(step("path_symbiont"), h5::native<int64_t>(), first, len, e.path_symbiont.data());
  e.path_bid.resize(len * L);
  h5::read_from(step("path_bid"), h5::native<double>(), first, len, e.path_bid.data());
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
    steps = static_cast<hsize_t>(h5::read_rows<int64_t>(idx.id(), "start", keep - 1, 1)[0] +
                                 h5::read_rows<int64_t>(idx.id(), "length", keep - 1, 1)[0]);
  }
  for (const std::string& name : episode_datasets()) h5::resize(idx.id(), name, keep);
  for (const std::string& name : step_datasets()) h5::resize(st.id(), name, steps);
}

}  // namespace runfile
