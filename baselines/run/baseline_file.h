// baselines/run/baseline_file.h: the run file of a baseline learner (Sarsa,
// tree GP): one HDF5 file per trial, laid out as SBB's run file where the
// records are the same (docs/hdf5-layout.md): the root attributes, /config,
// /world, /task, and the champion's records /final/validation_points,
// /final/test_points, /final/champion/{validation,test} with SBB's columns;
// plus what is the baseline's own: root attribute `learner`, /training_curve (the
// training curve, one column per figure) and /final/policy (the champion:
// its description, tree GP's program text, Sarsa's weights).
// docs/baselines.md lists every dataset.
//
// Written once, at the end of the run, to PATH.partial and renamed over PATH,
// so PATH is either absent or complete. A baseline run is not resumable.
#pragma once

#include <string>
#include <vector>

#include "baselines/run/learner.h"
#include "sbb/environment.h"
#include "sbb/run.h"

namespace baselines {

// What a baseline run file holds (everything read back by read_baseline_file).
struct BaselineFile {
  std::string learner;            // "sarsa" | "treegp"
  std::string run_name;
  std::string domain;
  uint64_t seed = 0;
  std::string config_toml;        // the effective configuration
  std::string world_text, world_name;
  std::vector<sbb::Point> validation_points, test_points;
  SetOutcomes validation, test;
  Curve curve;
  std::string description, policy_text;
  std::vector<double> weights;
  int actions = 0;                // weights are actions x (weights.size() / actions)
  int64_t steps = 0;
  double seconds = 0.0;
};

// Writes `file` to `path` (refuses an existing path). Throws std::runtime_error.
void write_baseline_file(const std::string& path, const BaselineFile& file,
                         const sbb::Task& task, const std::string& version);

// True if `path` is an HDF5 file whose root has a `learner` attribute other
// than "sbb".
bool is_baseline_file(const std::string& path);

// Reads a file written by write_baseline_file. Throws std::runtime_error.
BaselineFile read_baseline_file(const std::string& path);

}  // namespace baselines
