// runfile/layout.h: the run file layout's constants in one place:
// its version, the storage of each kind of dataset (chunking, compression)
// and the small enums it stores. docs/hdf5-layout.md describes every group,
// dataset and attribute; change both together, and bump kLayoutVersion when
// a reader of the old layout would misread the new one.
#pragma once

#include <cstdint>

#include "runfile/h5.h"
#include "sbb/policy.h"

namespace runfile {

// Version of the layout written by this build; open() refuses others.
inline constexpr int64_t kLayoutVersion = 2;

// The `program` root attribute.
inline constexpr const char* kProgramName = "sbb-testbed";

// gzip level for episode logs and checkpoints (with the shuffle filter).
// Level 1 logs the corridor benchmark's training episodes at 3.7 bytes a step
// against level 4's 3.0, and the logged run takes 6.2 s against 6.8 s
// (docs/performance.md, Logging): compression is the largest part of what a
// logged step costs.
inline constexpr int kDeflateLevel = 1;

// Rows per chunk of the per-step episode datasets: 4096 steps is 32 KiB of
// one double column, large enough to compress well, small enough that
// reading one episode touches little else.
inline constexpr h5::Size kStepChunkRows = 4096;
// Rows per chunk of the per-episode index datasets.
inline constexpr h5::Size kEpisodeChunkRows = 512;
// Rows per chunk of the per-generation table (uncompressed: tiny rows,
// appended one at a time).
inline constexpr h5::Size kGenerationChunkRows = 128;

// Widest per-step decision path: one column per level of the hierarchy
// (column l = level l), padded with -1 (ids, indices) or NaN (bids) above the
// episode's top level. A run file's paths are as wide as the deepest
// hierarchy its schedule can build (/episodes attribute path_levels).
inline constexpr int kMaxPathLevels = sbb::kMaxLevels;

// Which episodes a log row holds (an int8 HDF5 enum TRAINING/VALIDATION/TEST).
enum class EpisodeSet : int8_t { training = 0, validation = 1, test = 2 };
inline constexpr const char* kEpisodeSetNames[] = {"TRAINING", "VALIDATION", "TEST"};

// A phase's level action as stored in /schedule/level (an int8 enum
// NEW/CONTINUE/LOAD, the order of sbb::PhaseConfig::LevelAction).
inline constexpr const char* kLevelActionNames[] = {"NEW", "CONTINUE", "LOAD"};

// Storage of datasets written once (checkpoints, final levels): chunk sized
// to the data, compressed.
inline h5::Storage once() { return {0, kDeflateLevel}; }

}  // namespace runfile
