// runfile/minari.h: exporting a run file's episode log in Farama
// Minari's dataset layout (HDF5 storage, Minari 0.5):
//
//   DIR/data/main_data.hdf5   groups episode_0, episode_1, ... each with
//                             observations (N+1 x state_dim, float64),
//                             actions (N, int64), rewards (N, float64),
//                             terminations, truncations (N, bool);
//                             attributes id, total_steps and sbb_* extras
//   DIR/data/metadata.json    dataset_id, total_episodes, total_steps,
//                             data_format, observation_space, action_space
//                             (serialised gymnasium spaces), minari_version,
//                             author, algorithm_name, description, sbb
//
// The export is built in a temporary folder beside DIR and renamed into place
// only when complete, so DIR either does not exist or is whole.
#pragma once

#include <cstdint>
#include <string>

#include "runfile/run_file.h"

namespace runfile {

// The Minari version whose layout the export follows (metadata.json).
inline constexpr const char* kMinariVersion = "0.5.0";

struct MinariSummary {
  int64_t episodes = 0;
  int64_t steps = 0;
  std::string dataset_id;
};

// Exports the episodes of `file` selected by `which` ("all", "training",
// "test") to `dir`. Throws std::runtime_error if `dir` exists, `which` is
// unknown or no episode is selected; nothing is left behind on failure.
MinariSummary export_minari(const RunFile& file, const std::string& dir, const std::string& which);

}  // namespace runfile
