// experiments/batch/manifest.h: the manifest of an `sbb batch`, DIR/batch.toml:
// the command, each configuration's effective text, the seeds, and per trial
// its state, its champion's validation and test results, its time and where
// it ran. Human-readable TOML, written atomically (write DIR/batch.toml.tmp,
// fsync, rename over DIR/batch.toml, fsync DIR), so a batch killed at any
// moment leaves either the previous manifest or the new one.
// docs/batch.md documents the format.
#pragma once

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace batch {

// A trial's state in the manifest.
enum class TrialState {
  pending,  // not started, or interrupted (resumes from its run file's checkpoint)
  running,  // a process is running it (or was when the batch was killed)
  done,     // its run file is complete and was checked
  failed,   // it ended without a complete run file; `reason` says why
};
const char* to_string(TrialState s);
// Throws std::runtime_error naming `what` for an unknown name.
TrialState trial_state_from(const std::string& name, const std::string& what);

// One configuration of the batch.
struct ConfigEntry {
  std::string file;       // as given on the command line
  std::string name;       // its [run] name (run files are {name}-seed{seed}.h5)
  std::string effective;  // its effective TOML with the batch's --set and --generations
  int64_t generations = 0;  // total generations of its schedule (for progress)
  double expected_cost = 0; // episodes of a whole trial (to hand out the longest first)
};

// One (configuration, seed) pair.
struct Trial {
  std::string config;     // ConfigEntry::name
  uint64_t seed = 0;
  TrialState state = TrialState::pending;
  std::string reason;     // why it failed (state failed), or a note
  int attempts = 0;       // processes started for it, over every invocation
  // The champion's results (state done).
  int validation_solved = 0, validation_points = 0;
  double validation_mean_G = 0;
  int test_solved = 0, test_points = 0;
  double test_mean_G = 0;
  int64_t champion_host = -1;
  double seconds = 0;     // wall time of its last process
  std::string where;      // host name (and MPI rank) of its last process
  // While running: the phase (1-based) and generation within the phase.
  int phase = 0;
  int64_t generation = 0;

  std::string run_file() const;  // "{config}-seed{seed}.h5", relative to DIR
};

struct Manifest {
  std::string command;            // the last command that ran the batch
  std::vector<std::string> sets;  // --set KEY=VALUE, in order
  int64_t generation_cap = -1;    // --generations (-1: none)
  std::vector<ConfigEntry> configs;
  std::vector<Trial> trials;      // in config order, then seed order
  std::string updated;            // UTC time of the last write

  Trial* find(const std::string& config, uint64_t seed);
  const ConfigEntry* config(const std::string& name) const;
};

// The manifest as TOML text, and back. `source` names the text in errors.
std::string to_toml(const Manifest& m);
Manifest manifest_from_toml(const std::string& text, const std::string& source);

// DIR/batch.toml.
std::string manifest_path(const std::string& dir);
// Reads DIR/batch.toml; throws std::runtime_error naming the file.
Manifest read_manifest(const std::string& dir);
// Writes DIR/batch.toml atomically (tmp, fsync, rename, fsync DIR).
void write_manifest(const std::string& dir, Manifest m);

// The manifest as a table (one row per trial, then totals), or as JSON.
void print_status(const Manifest& m, std::ostream& out);
void print_status_json(const Manifest& m, std::ostream& out);

// Parses a seed list: "5", "1-60", "1,3,9", or a mix ("1-3,7"). Seeds come
// back ascending and unique. Throws std::runtime_error quoting the text.
std::vector<uint64_t> parse_seeds(const std::string& text);
// The inverse, compact: {1,2,3,7} -> "1-3,7".
std::string format_seeds(const std::vector<uint64_t>& seeds);

// The differences between two effective configurations, key by key
// ("sbb.omega: 8 in the batch, 12 now"), ignoring the keys a batch sets per
// trial (run.seed, run.threads, run.out). Empty if they are the same
// experiment. Throws if either is not TOML.
std::vector<std::string> config_differences(const std::string& batch_text,
                                            const std::string& now_text);

}  // namespace batch
