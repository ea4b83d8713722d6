// experiments/runfile/episode_log.h: the episode log of a run file (D4RL
// style): every logged step of every logged episode concatenated in
// extendible, chunked, compressed datasets under /steps, and one row per
// episode under /episodes (where its steps start, how many, which host
// played which point, the outcome). Millions of steps cost a few datasets,
// not millions of groups; one episode is a contiguous slice.
#pragma once

#include <hdf5.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "experiments/runfile/layout.h"
#include "sbb/environment.h"
#include "sbb/evaluate.h"
#include "sbb/population.h"

namespace runfile {

// What the log holds about one episode besides its steps.
struct EpisodeInfo {
  EpisodeSet set = EpisodeSet::training;
  int64_t generation = 0;  // training: the run generation it was played in (0-based);
                           // test: generations the run had completed
  int32_t level = 0;       // the policy's top level
  int32_t host = -1;       // the host's index within that level when played
  int64_t host_id = -1;
  sbb::Point point;        // the point (id and all kMaxPointDim values)
  uint64_t seed = 0;       // seed of the stream that drew the point: the run's seed
                           // (training) or the [evaluation] seed (validation, test)
  sbb::Mode mode;          // point routine and reward mode the episode ran under
  bool context_known = false;  // training: `context` was logged
  sbb::HostContext context;    // the host's context before the episode (training)
  sbb::Outcome outcome;
  int64_t start = 0;   // first row in /steps (set by the log)
  int64_t length = 0;  // steps (atomic actions)
};

// One episode as read back from the log.
struct LoggedEpisode {
  EpisodeInfo info;
  int state_dim = 0;
  int raw_dim = 0;
  int path_levels = 0;               // columns of the path_* vectors
  std::vector<double> observations;  // (length + 1) x state_dim: before each action, then final
  std::vector<double> raw_states;    // (length + 1) x raw_dim
  std::vector<int32_t> actions;      // length: the atomic action of each step
  std::vector<double> rewards;       // length
  std::vector<uint8_t> terminated;   // length, 0/1
  std::vector<uint8_t> truncated;    // length, 0/1
  // The decision path, length x path_levels, column = level: the host (index
  // in its level, and id) that decided at that level, the winning symbiont's
  // id and its bid; -1 / NaN above the top level.
  std::vector<int32_t> path_host;
  std::vector<int64_t> path_host_id;
  std::vector<int64_t> path_symbiont;
  std::vector<double> path_bid;
};

// Episodes gathered column by column, then appended to a log in one go.
class EpisodeBatch {
 public:
  // For a log of `state_dim` observations, `raw_dim` raw state values and
  // decision paths `path_levels` wide.
  EpisodeBatch(int state_dim, int raw_dim, int path_levels)
      : state_dim_(state_dim), raw_dim_(raw_dim), path_levels_(path_levels) {}

  // Adds one episode from its trace. `info.host_id` is the top host's id;
  // `levels` are the policy's levels, used to name the hosts that decided
  // below the top level by id. Throws std::logic_error if the trace does not
  // fit the log (observation or raw state size, decision depth).
  void add(EpisodeInfo info, const sbb::EpisodeTrace& trace,
           const std::vector<const sbb::Level*>& levels);

  int64_t episodes() const { return static_cast<int64_t>(length_.size()); }
  int64_t steps() const { return static_cast<int64_t>(action_.size()); }

  // Appends every episode to the log in `file`.
  void append_to(hid_t file) const;

 private:
  int state_dim_, raw_dim_, path_levels_;
  // Per episode.
  std::vector<int64_t> start_, length_, generation_, host_id_, point_id_, ctx_episodes_;
  std::vector<int8_t> set_;
  std::vector<int32_t> level_, host_, mode_points_, mode_reward_, steps_, reason_;
  std::vector<uint64_t> seed_;
  std::vector<double> point_, ctx_sum_, G_, raw_return_, final_obs_, final_raw_;
  std::vector<uint8_t> ctx_known_, solved_;
  // Per step.
  std::vector<double> obs_, raw_, reward_, bid_;
  std::vector<int32_t> action_, path_host_;
  std::vector<int64_t> path_host_id_, path_symbiont_;
  std::vector<uint8_t> terminated_, truncated_;
};

// Reads episodes from a log, keeping its datasets open (and their chunk
// caches warm) between reads: what loops over many episodes use.
class EpisodeReader {
 public:
  // The log of the open file `file`, which must outlive the reader.
  explicit EpisodeReader(hid_t file);
  // Opens `path` read-only.
  explicit EpisodeReader(const std::string& path);

  int64_t episodes() const { return episodes_; }
  int64_t steps() const { return steps_; }
  // Episode `n`; std::out_of_range unless 0 <= n < episodes().
  LoggedEpisode read(int64_t n) const;

 private:
  void open_all(hid_t file);
  hid_t index(const std::string& name) const { return index_.at(name).id(); }
  hid_t step(const std::string& name) const { return steps_ds_.at(name).id(); }

  h5::Handle file_;  // owned when opened by path
  std::map<std::string, h5::Handle> index_, steps_ds_;
  h5::Handle bool_type_, set_type_;
  int state_dim_ = 0, raw_dim_ = 0, path_levels_ = 0;
  int64_t episodes_ = 0, steps_ = 0;
};

// Creates the empty log (/episodes and /steps) in a new run file, with
// decision paths `path_levels` (1..kMaxPathLevels) wide.
void create_episode_log(hid_t file, int state_dim, int raw_dim, int path_levels);
// The width of the log's decision paths.
int path_levels(hid_t file);
// Episodes and steps in the log.
int64_t episode_count(hid_t file);
int64_t step_count(hid_t file);
// The set of every logged episode, in log order.
std::vector<EpisodeSet> episode_sets(hid_t file);
// Episode `n` (0 <= n < episode_count; throws std::out_of_range otherwise).
LoggedEpisode read_episode(hid_t file, int64_t n);
// Keeps the first `episodes` episodes and their steps, dropping the rest.
void truncate_episode_log(hid_t file, int64_t episodes);
// Names of the datasets in /episodes and /steps (for checks).
const std::vector<std::string>& episode_datasets();
const std::vector<std::string>& step_datasets();

}  // namespace runfile
