// runfile/run_file.h: RunFile, one HDF5 file per trial: the
// effective configuration, the world, per-generation figures, episode logs,
// the latest checkpoint and, after the run, every level's hosts and the
// champion's results. docs/hdf5-layout.md documents the layout.
//
// Crash safety: every change is one transaction, made on a second copy of
// the file, PATH.alt, which is then swapped with PATH in one atomic rename
// (RENAME_EXCHANGE), so PATH is at every moment a complete, readable run
// file: the previous version or the new one. A SIGKILL loses at most the
// transaction under way. The old PATH is then PATH.alt; the next transaction
// first writes the previous transaction's bytes onto it again (write_log.h),
// so a transaction costs what it writes, not the size of the file. A copy is made
// instead when there is no valid PATH.alt (the first transaction of a
// process, after a failure) or when a reader still has it open.
//
// One process writes a run file at a time (PATH.lock); any number may read
// it. Readers see a complete version and keep it while they have it open,
// provided they use HDF5's file locking (the default; h5py does).
//
//   RunFile file = RunFile::create(out, cfg.to_toml(), rc, task, sbb_version());
//   Learner learner(task, rc);
//   RunRecorder recorder(file, rc);            // recorder.h
//   learner.run(recorder, &stop);
//   finish_run(file, learner);                 // champion, test episodes
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "runfile/h5_id.h"
#include "runfile/episode_log.h"
#include "sbb/environment.h"
#include "sbb/evaluate.h"
#include "sbb/population.h"
#include "sbb/run.h"

namespace runfile {

// What open() reads once: the file's identity, shapes and counts.
struct RunInfo {
  int64_t layout_version = 0;
  std::string program_version;  // the `version` given to create()
  std::string bid_math;         // /provenance bid_math (kBidMathBefore for older files)
  std::string run_name;
  std::string domain;
  uint64_t seed = 0;            // [run] seed
  int state_dim = 0;            // observation size
  int raw_dim = 0;              // raw state size
  int point_dim = 0;            // meaningful values of a point
  int num_actions = 0;          // atomic actions
  int registers = 0;            // [sbb] registers (programs are compiled for them)
  int path_levels = 0;          // width of the logged decision paths
  // /schedule: every phase as the run was configured (records.h
  // schedule_columns()), enough to know the mode of a training generation
  // without rebuilding the task.
  std::vector<sbb::PhaseConfig> schedule;
  sbb::Mode evaluation_mode;    // the task's validation and test mode
  uint64_t evaluation_seed = 0;
  int validation_points = 0;
  int test_points = 0;
  // Counts, kept up to date by this object's own changes.
  int64_t generations = 0;            // rows of /generations
  int64_t episodes = 0;               // logged episodes
  int64_t steps = 0;                  // logged steps
  int64_t checkpoint_generation = -1; // generations completed at the latest checkpoint (-1: none)
  bool complete = false;              // write_final() has run
  int final_levels = 0;               // levels write_final() stored (0 until complete)
};

// The champion's results as stored by write_final().
struct ChampionRecord {
  int level = -1;
  int host = -1;          // index in its level
  int64_t host_id = -1;
  std::vector<sbb::Point> validation_points, test_points;
  sbb::SetResult validation, test;
  std::vector<int> validation_solved;     // per host of the champion's level
  std::vector<double> validation_mean_G;
};

// The analysis records write_final() stores besides the champion
// (docs/hdf5-layout.md, "Analysis records"); each part is optional.
struct AnalysisRecords {
  // host_tests[l]: every host of level l on every test point, host-major
  // (empty: not recorded).
  std::vector<std::vector<HostPointOutcome>> host_tests;
  bool policy_tree = false;  // store the champion's policy tree
  // level_validation[l]: every host of level l on the validation set and
  // the level's own champion (empty: not recorded).
  std::vector<sbb::LevelValidation> level_validation;
};

class RunFile {
 public:
  RunFile(RunFile&&) noexcept;
  RunFile& operator=(RunFile&&) noexcept;
  RunFile(const RunFile&) = delete;  // one writer per file
  RunFile& operator=(const RunFile&) = delete;
  ~RunFile();  // ends the writing session: removes PATH.alt and PATH.lock

  // Creates a new run file at `path`; throws std::runtime_error if `path`
  // exists (it is never overwritten) or cannot be written. Stores the
  // effective configuration `config_toml` (text, and every key as an
  // attribute of /config), the seed, the world file's text and name, the
  // task's names and shapes, the schedule, `version` and the layout version.
  // Checks that `config_toml` reproduces `rc` exactly when read again (a
  // resumed run is rebuilt from it), and throws if it does not.
  static RunFile create(const std::string& path, const std::string& config_toml,
                        const sbb::RunConfig& rc, const sbb::Task& task,
                        const std::string& version);

  // Opens an existing run file. Throws std::runtime_error with a clear
  // message if it is missing, not HDF5, truncated or damaged, of another
  // layout version, or lacks a required dataset.
  static RunFile open(const std::string& path);

  const std::string& path() const { return path_; }
  const RunInfo& info() const { return info_; }
  sbb::ProgramShape shape() const { return {info_.registers, info_.state_dim}; }

  // The effective configuration (TOML) and the world file's text and name.
  std::string config_text() const;
  std::string world_text() const;
  std::string world_name() const;

  // --- during the run (each call is one atomic transaction) --------------

  // Appends one row of per-generation figures.
  void append_generation(const sbb::GenerationStats& st);
  // Appends recorded training episodes; `state` is the run's state after the
  // generation that played them (its frozen levels name the hosts below the
  // top of each decision).
  void append_training_records(const sbb::RunState& state,
                               const std::vector<sbb::TrainingRecord>& records);
  // Replaces the checkpoint with `state`. It remembers how many generation
  // rows and episodes the file held, so resume() can cut back to them.
  void checkpoint(const sbb::RunState& state);
  // All of the above in one transaction (any part may be absent): what
  // RunRecorder does once per generation.
  void commit_generation(const sbb::GenerationStats* st, const sbb::RunState& state,
                         const std::vector<sbb::TrainingRecord>* records, bool checkpoint);

  // Stores level `level`'s last training generation (Figures 5.7, 5.8): the
  // point population `points` and every host's outcome on each, host-major,
  // as /training_points/level_L (replacing one stored before: a resumed run
  // writes it again); write_final() moves it to /final/levels/level_L/
  // training. One transaction.
  void record_training_points(int level, const sbb::Level& lv, const std::vector<sbb::Point>& points);

  // The latest checkpoint, or nullopt if none was written yet.
  std::optional<sbb::RunState> load_checkpoint() const;

  // For `sbb run --resume`: the latest checkpoint (nullopt: none yet, start
  // the run afresh), with everything logged after it dropped, so that the
  // resumed run appends exactly what an uninterrupted run would have.
  // Throws if the run is already complete.
  std::optional<sbb::RunState> resume();

  // For `sbb run --resume RUN --extend N`: the last phase gets `more`
  // generations. A complete run is reopened first: its final section and
  // the champion's test episodes go, the training points recorded as levels
  // froze go back where a running run keeps them, and the checkpoint is put
  // back inside the last phase (it had moved past the schedule's end). The
  // configuration and schedule then say the longer phase, so that resume()
  // continues as a run configured that long from the start would have.
  // One transaction. Throws if the last phase loads levels or `more` < 1.
  void extend_last_phase(int64_t more);

  // --- after the run -----------------------------------------------------

  // Stores every level's hosts and symbionts (the frozen levels, then the
  // final population if it has hosts), the champion, its validation and test
  // results per point (`validation`, `test` are the sets, in report order),
  // its test episodes (`test_traces`: the first test points, at most one per
  // point), `analysis`, and `state` as the final checkpoint; marks the file
  // complete. Training points stored by record_training_points() move
  // into their level's group.
  void write_final(const sbb::RunState& state, const sbb::ChampionReport& report,
                   const std::vector<sbb::Point>& validation, const std::vector<sbb::Point>& test,
                   const std::vector<sbb::EpisodeTrace>& test_traces,
                   const AnalysisRecords& analysis = {});

  // --- reading -----------------------------------------------------------

  // The levels write_final() stored (throws if the run is not complete).
  std::vector<sbb::Level> final_levels() const;
  // The stored champion (throws if the run is not complete).
  ChampionRecord champion() const;
  // Every row of /generations.
  std::vector<sbb::GenerationStats> generations() const;
  // Logged episode `n`, 0 <= n < info().episodes (std::out_of_range otherwise).
  LoggedEpisode episode(int64_t n) const;
  // The episode log opened for many reads (faster than episode() in a loop).
  EpisodeReader log() const;

 // Bytes the last transaction wrote, and whether it was made by replaying
  // onto PATH.alt (true) or on a fresh copy of the file (false). For
  // benchmarks and tests.
  uint64_t last_commit_bytes() const;
  bool last_commit_replayed() const;

 private:
  struct Writer;  // the writing session: lock, PATH.alt, the last transaction
  explicit RunFile(std::string path);
  template <class Edit>
  void commit(Edit&& edit, bool durable);
  void read_info();
  sbb::Mode training_mode(int64_t generation) const;

  std::string path_;
  RunInfo info_;
  std::unique_ptr<Writer> writer_;
};

// The champion's policy tree: the members of host `host` of level `level`,
// then, breadth first, the members of each lower-level host a member names
// (each host once), as /final/champion/tree stores it.
std::vector<PolicyNode> policy_tree(const std::vector<const sbb::Level*>& levels, int level,
                                    int host);

// Removes the run file `path` (for `sbb run --overwrite`), taking its
// writer's lock first: throws std::runtime_error if another process is
// writing it.
void remove_run_file(const std::string& path);

// True while a process holds the writer's lock of the run file `path`
// (PATH.lock): a run writing it, or one just killed that is still exiting.
bool writer_active(const std::string& path);

// The error for a run's --out that names an existing file `path` (SBB's or
// a baseline's): resume it if it is not complete; a complete one can only
// be replaced (--overwrite) or left for another --out.
std::string existing_run_file_error(const std::string& path);

// Provenance: the group /provenance says what made a file, as attributes
// (docs/hdf5-layout.md): `bid_math` (base/dmath.h's name(): files with
// another one hold other bits), `engines` (the task's physics engines and
// versions), `hdf5`, `compiler`, `libc`, `cpu`. SBB run files and baseline
// files both carry it.
// The bid arithmetic of files written before /provenance existed.
inline constexpr const char* kBidMathBefore = "glibc-libm (before provenance was recorded)";
void write_provenance(h5::Id file, const std::string& engines);
// /provenance bid_math, or kBidMathBefore.
std::string stored_bid_math(h5::Id file);
// For `sbb run --resume`: throws std::runtime_error, saying so, if a file's
// bid arithmetic `stored` is not this build's (a resumed run would mix two).
void check_same_bid_math(const std::string& path, const std::string& stored);
// For `sbb evaluate`: a one-line warning if `stored` is not this build's
// arithmetic (results may differ from the stored ones), else "".
std::string bid_math_warning(const std::string& path, const std::string& stored);

// For a program's main(), before any other HDF5 call: HDF5 1.10's exit
// handler crashes (SIGSEGV) on a file whose close failed (a full disk), and
// every handle is closed by its owner before exit anyway, so the library's
// own clean-up at exit is skipped (H5dont_atexit).
void skip_hdf5_exit_cleanup();
// True if some HDF5 object is still open (after an error, one whose close
// failed: a full disk). A program should then leave without its exit
// handlers, which may read the half-freed file.
bool hdf5_objects_open();

// Now in UTC, ISO 8601 to the second ("2026-12-16T20:31:05Z"): the run
// files' `created_utc` and the batch manifest's `updated`.
std::string utc_now();

// The LevelLoader for `level = "load"` phases: the levels stored by
// write_final() in another run file (its frozen levels, then its final
// population as the top level); `levels` > 0 keeps only the lowest `levels`.
// Throws std::runtime_error if the file is not a complete run file or has
// fewer levels.
std::vector<sbb::Level> load_levels(const std::string& path, int levels);
// The same, checking that the levels fit the loading run: the same domain,
// state size, atomic actions and register count (programs are compiled for
// them). Use this one as the learner's loader:
//   learner.set_level_loader([&](const std::string& p, int n) {
//     return runfile::load_levels(p, n, task, rc.params.registers); });
std::vector<sbb::Level> load_levels(const std::string& path, int levels, const sbb::Task& task,
                                    int registers);

}  // namespace runfile
