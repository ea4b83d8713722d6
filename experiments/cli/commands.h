// experiments/cli/commands.h: the run-file subcommands of `sbb`:
// evaluate (re-run a stored host on the validation or test set), replay
// (re-simulate a logged episode and check it bit for bit, optionally drawing
// it) and export --minari. Each parses nothing: the CLI fills the options
// struct, calls the command and returns its exit code. Results go to `out`,
// errors and warnings to `err`.
//
// Exit codes follow cmp(1): 0 = done (and reproduced), 1 = ran but did not
// reproduce what the file logged, 2 = error (bad input; nothing written).
#pragma once

#include <functional>

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "experiments/cli/run_setup.h"
#include "physics/registry.h"
#include "runfile/run_file.h"

namespace runfile {

inline constexpr int kExitOk = 0;
inline constexpr int kExitDiffers = 1;
inline constexpr int kExitError = 2;

// --- sbb evaluate RUN.h5 [--host ID] [--points validation|test] [--threads N]
//     [--plant NAME] [--world FILE] [--json]

struct EvaluateOptions {
  std::string run_file;
  int64_t host_id = -1;          // -1: the champion
  std::string points = "test";   // "validation" or "test"
  int threads = 0;               // 0 = all cores
  TaskOverride target = {};      // --plant NAME, --world FILE: another plant or world
  bool json = false;             // print one JSON object instead of the CSV
  std::string draw = {};         // "": no drawing; else OUT.png or OUT.svg
  std::string log = {};          // "": none; else the episode (one start) added to this log
};
// Evaluates the host on the run's fixed validation or test set (rebuilt from
// the logged configuration and world) and prints one CSV row per point and a
// summary. For the champion, also checks the results against those stored
// and returns kExitDiffers if they differ. Uses the final levels of a
// complete run, else the latest checkpoint's.
//
// `custom` (sbb evaluate --points N|FILE.csv, experiments/cli/evaluate_points.h)
// replaces the stored set: it makes the points from the rebuilt task and
// says in `what` what they are; no stored results are compared then.
//
// Transfer (`target`, docs/analyses.md "Transfer"): the task is rebuilt
// under the other plant and/or on the other world (rebuild_run's override).
// The run's own validation or test set is drawn on the world the run was
// evolved on and carried onto the target task point by point
// (Task::carry_evaluation_point); points that are not valid starts there
// are skipped and counted in the output, and if none is left the command
// fails, suggesting --points N (fresh valid starts on the target world).
// Custom points are made by the target task. Stored results are compared
// only when the target is the run's own plant and world. The output names
// both the plant and world the run was evolved on and those evaluated on.
//
// With `json`, the same results as one JSON object (docs/analyses.md,
// "Transfer", lists its keys) instead of the CSV rows and '#' lines.
//
// With `draw` and one point (sbb evaluate --start X,Y --draw OUT.png), the
// host's episode from that point is also drawn on the world it was
// evaluated on, coloured by the decision in use at each step (as `sbb
// replay --draw`: the top level's choice of meta action, or the atomic
// action of a level-0 host); with several points (--points test --draw
// map.png), a map of the starts, each marked solved or not.
using PointSource = std::function<std::vector<sbb::Point>(const sbb::Task&, std::string& what)>;
int evaluate_command(const EvaluateOptions& options, std::ostream& out, std::ostream& err,
                     const PointSource& custom = {});

// --- sbb replay RUN.h5 --episode N [--policy] [--draw OUT.png|OUT.svg]
//     [--video OUT.mp4|OUT.gif [--fps F]] -----------------------------------

struct ReplayOptions {
  std::string run_file;
  int64_t episode = 0;  // index into the episode log, 0-based
  bool policy = false;  // re-run the logged host instead of the logged actions
  std::string draw;     // "": no drawing; else an image path (.png or .svg)
  std::string video = {};  // "": no video; else .mp4 or .gif (video.h: one frame a state)
  double fps = 30.0;    // the video's frames a second
};
// Re-simulates episode `episode` from its logged start and mode, on the
// logged world and plant, and compares every logged state (observation, raw
// state, reward, terminated, truncated; with --policy also each decision)
// bit for bit. Prints the verdict or the first divergence and its size.
// With `video`, also writes the episode as a video (video.h): a frame per
// logged state titled with the step, the action and each level's bid.
// kExitOk if reproduced, kExitDiffers if not.
int replay_command(const ReplayOptions& options, std::ostream& out, std::ostream& err);

// The first difference found by a replay.
struct Divergence {
  int64_t step = 0;      // 0-based step; == length for the final state and the outcome
  std::string what;      // "raw_state[1] (y)", "reward", "action", "length", "outcome G", ...
  double logged = 0.0;
  double replayed = 0.0;
  double size() const;   // |logged - replayed| (inf if either is not finite)
};

struct ReplayResult {
  int64_t logged_steps = 0;
  int64_t replayed_steps = 0;
  std::optional<Divergence> divergence;  // nullopt: bit-identical
  sbb::Outcome outcome;                  // the replay's
  std::vector<std::string> notes;        // caveats (e.g. a training context not logged)
  bool identical() const { return !divergence.has_value(); }
};

// The replay behind replay_command, for tests and tools: replays episodes of
// one run file, loading what they need (the stored levels) once.
class Replayer {
 public:
  // `setup` must be rebuild_run(file); both must outlive the replayer.
  Replayer(const RunFile& file, const RunSetup& setup) : file_(file), setup_(setup) {}
  // Replays a logged episode (read with RunFile::episode or EpisodeReader);
  // `n` names it in messages. Throws std::runtime_error if `policy` and the
  // host is not stored in the file.
  ReplayResult replay(const LoggedEpisode& episode, int64_t n, bool policy);

 private:
  const RunFile& file_;
  const RunSetup& setup_;
  bool levels_loaded_ = false;
  std::vector<sbb::Level> levels_;  // stored_levels(file_)
  std::string source_;
};

// Replays episode `n` of `file` (std::out_of_range if there is none).
ReplayResult replay_episode(const RunFile& file, const RunSetup& setup, int64_t n, bool policy);

// The episode's raw states (N + 1) labelled by the meta action in use: the
// level top-1 host the top level chose at each step (for a level-0 policy,
// the atomic action), labels numbered in order of first use, with a legend;
// for drawing with the domain's draw_world. The final state takes the last
// step's label.
physics::Trajectory episode_trajectory(const LoggedEpisode& e, const sbb::Task& task);

// The heading of episode `n`'s video frames: "RUN seed S, episode N (SET)".
std::string episode_heading(const RunInfo& run, int64_t n, const EpisodeInfo& episode);

// --- sbb export --minari RUN.h5 DIR ----------------------------------------

struct ExportOptions {
  std::string run_file;
  std::string dir;               // created; must not exist
  std::string episodes = "all";  // "all", "training" or "test"
};
// Writes the logged episodes in Farama Minari's layout (minari.h).
int export_minari_command(const ExportOptions& options, std::ostream& out, std::ostream& err);

// The levels a stored host can be found in: the final levels of a complete
// run, else the latest checkpoint's frozen levels and population (empty if
// neither exists). `source` says which.
std::vector<sbb::Level> stored_levels(const RunFile& file, std::string* source);

// The levels' hosts for messages and `sbb info`: "level 0: 6 hosts, ids
// 3-5, 9, 12-13; level 1: ..." (ids as sorted runs: hosts die and their ids
// are not reused, so a level's ids are rarely one range).
std::string describe_levels(const std::vector<sbb::Level>& levels);

}  // namespace runfile
