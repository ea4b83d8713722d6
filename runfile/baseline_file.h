// runfile/baseline_file.h: the run file of a baseline learner (Sarsa,
// tree GP): one HDF5 file per trial, of the run files' layout version
// (runfile::kLayoutVersion) and laid out as SBB's where the records are the
// same, written through the same record declarations
// (runfile/records.h): the root attributes, /config, /world,
// /task, /final/validation_points, /final/test_points,
// /final/champion/{validation,test}, and the episode log /episodes + /steps
// (the champion's test episodes on the first [run] test_episodes test
// points, written by runfile::EpisodeBatch); plus what is the baseline's
// own: root attribute `learner`, /training_curve (one column per figure),
// /final/policy (the champion: description, tree GP's program text, Sarsa's
// weights), /steps/continuous_action (tree GP's steering), and, while the
// run is under way, /checkpoint (the learner's state).
// docs/baselines.md lists every dataset.
//
// Every version of the file is written whole to PATH.partial, synced and
// renamed over PATH, so PATH is at every moment a complete file: the run's
// start (header only), a checkpoint, or the finished run.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "baselines/policy.h"
#include "sbb/environment.h"
#include "sbb/run.h"

namespace baselines {

// One of the champion's test episodes, step by step (baselines::play's
// trace plus the state after the last step).
struct TracedEpisode {
  size_t point = 0;  // index in the test set
  std::vector<PlayedStep> steps;
  std::vector<double> final_observation, final_raw_state;
};

// What a baseline run file holds (everything read back by
// read_baseline_file but the episode log, read with runfile::EpisodeReader).
struct BaselineFile {
  std::string learner;            // "sarsa" | "treegp"
  std::string run_name;
  std::string domain;
  uint64_t seed = 0;
  std::string bid_math;           // /provenance bid_math (runfile::stored_bid_math)
  std::string config_toml;        // the effective configuration
  std::string world_text, world_name;
  bool complete = false;          // /final is written
  // An incomplete file: the latest checkpoint (none before the first).
  std::optional<LearnerCheckpoint> checkpoint;
  // A complete file:
  std::vector<sbb::Point> validation_points, test_points;
  SetOutcomes validation, test;
  Curve curve;
  std::string description, policy_text;
  std::vector<double> weights;
  int actions = 0;                // weights are actions x (weights.size() / actions)
  int64_t steps = 0;
  double seconds = 0.0;
  int64_t trained = 0;            // training units done (Sarsa: episodes; tree GP: generations)
  std::vector<TracedEpisode> test_episodes;  // written, not read back
};

// Writes `file` to `path`, replacing what is there (the caller checks that
// it may): PATH.partial, fsync, rename. `evaluation` names the evaluation
// sets' seed and mode for the episode log. Throws std::runtime_error.
void write_baseline_file(const std::string& path, const BaselineFile& file,
                         const sbb::Task& task, const sbb::EvaluationConfig& evaluation,
                         const std::string& version);

// True if `path` is an HDF5 file whose root has a `learner` attribute other
// than "sbb".
bool is_baseline_file(const std::string& path);

// Reads a file written by write_baseline_file (complete or not). Throws
// std::runtime_error.
BaselineFile read_baseline_file(const std::string& path);

// The logged values of the continuous action (tree GP's steering,
// /steps/continuous_action) of the steps [first, first + count) of the
// episode log, or none if the file logs no continuous action.
std::vector<double> read_continuous_actions(const std::string& path, int64_t first,
                                            int64_t count);

}  // namespace baselines
