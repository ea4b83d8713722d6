// runfile/episode_log.h: the episode log of a run file (D4RL
// style): every logged step of every logged episode concatenated in
// extendible, chunked, compressed datasets under /steps, and one row per
// episode under /episodes (where its steps start, how many, which host
// played which point, the outcome). Millions of steps cost a few datasets,
// not millions of groups; one episode is a contiguous slice.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "runfile/h5_id.h"
#include "runfile/layout.h"
#include "runfile/records.h"
#include "sbb/environment.h"
#include "sbb/evaluate.h"
#include "sbb/population.h"

namespace runfile {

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

// Episodes gathered row by row, then appended to a log in one go.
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

  int64_t episodes() const { return static_cast<int64_t>(episodes_.size()); }
  int64_t steps() const { return static_cast<int64_t>(steps_.size()); }
  int state_dim() const { return state_dim_; }
  int raw_dim() const { return raw_dim_; }
  int path_levels() const { return path_levels_; }

  // Appends every episode to the log in `file`. Throws std::logic_error if
  // the log stores no observations (they equal the raw states) and a step's
  // observation differs from its raw state.
  void append_to(h5::Id file) const;

 private:
  int state_dim_, raw_dim_, path_levels_;
  std::vector<EpisodeRow> episodes_;  // start relative to this batch
  std::vector<StepRow> steps_;
};

// Reads episodes from a log, keeping its datasets open (and their chunk
// caches warm) between reads: what loops over many episodes use.
class EpisodeReader {
 public:
  // The log of the open file `file`, which must outlive the reader.
  explicit EpisodeReader(h5::Id file);
  // Opens `path` read-only.
  explicit EpisodeReader(const std::string& path);

  int64_t episodes() const { return episodes_; }
  int64_t steps() const { return steps_; }
  // Observation, raw state and decision-path widths.
  const Shape& shape() const { return shape_; }
  // Episode `n`; std::out_of_range unless 0 <= n < episodes().
  LoggedEpisode read(int64_t n) const;

 private:
  void open_all(h5::Id file);

  h5::Handle file_;  // owned when opened by path
  h5::Handle index_, steps_group_;
  std::optional<TableReader<EpisodeRow>> episode_table_;
  std::optional<TableReader<StepRow>> step_table_;
  Shape shape_;
  bool observation_is_raw_ = false;
  int64_t episodes_ = 0, steps_ = 0;
};

// A scratch file of chosen episodes (`sbb evaluate --start ... --log
// FILE`): an HDF5 file holding only an episode log, its attribute
// `episodes_of` naming the run file they were played from. Adds the batch's
// episodes to the log at `path`, creating it if it does not exist; an
// existing file must be such a log with the batch's widths (else
// std::runtime_error naming the file and what differs, and the file is left
// alone). The new version is written to PATH.tmp and renamed over PATH, so
// an interruption leaves the old file whole. Returns the episodes the log
// then holds. Read back with EpisodeReader(path), or h5py.
int64_t add_to_episode_log(const std::string& path, const EpisodeBatch& batch,
                           const std::string& source);

// Creates the empty log (/episodes and /steps) in a new run file, with
// decision paths `path_levels` (1..kMaxPathLevels) wide. With
// `observation_is_raw_state` the log stores no observations: every step's
// observation must equal its raw state, and readers take the raw state.
void create_episode_log(h5::Id file, int state_dim, int raw_dim, int path_levels,
                        bool observation_is_raw_state = false);
// The width of the log's decision paths.
int path_levels(h5::Id file);
// Episodes and steps in the log.
int64_t episode_count(h5::Id file);
int64_t step_count(h5::Id file);
// The set of every logged episode, in log order.
std::vector<EpisodeSet> episode_sets(h5::Id file);
// Episode `n` (0 <= n < episode_count; throws std::out_of_range otherwise).
LoggedEpisode read_episode(h5::Id file, int64_t n);
// Keeps the first `episodes` episodes and their steps, dropping the rest.
void truncate_episode_log(h5::Id file, int64_t episodes);
// True if the log in `file` stores no observations (they are the raw states).
bool observation_is_raw_state(h5::Id file);

}  // namespace runfile
