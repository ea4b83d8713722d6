// runfile/state_io.h: the learner's state in HDF5 groups, field
// by field: levels (symbionts with their programs, hosts with members,
// contexts and outcomes), points, and a whole sbb::RunState. Variable-length
// parts (programs, members, outcomes) are concatenated with a count per
// owner, so each group is a handful of flat datasets that h5py reads
// directly (docs/hdf5-layout.md, "Levels").
#pragma once

#include <vector>

#include "runfile/h5_id.h"
#include "sbb/environment.h"
#include "sbb/population.h"
#include "sbb/program.h"

namespace runfile {

// Writes `level` into the (new, empty) group `group`.
void write_level(h5::Id group, const sbb::Level& level);
// Reads a level written by write_level; programs are compiled for `shape`.
// Throws std::runtime_error naming the group if the datasets disagree.
sbb::Level read_level(h5::Id group, const sbb::ProgramShape& shape);

// Writes points (id and all kMaxPointDim values) into the new group `group`.
void write_points(h5::Id group, const std::vector<sbb::Point>& points);

// Writes `/task` under `file`: the task's dimensions, names and evaluation
// mode (docs/hdf5-layout.md, "Task"), for SBB's run files and the
// baselines' alike; `registers` is 0 for a learner without programs.
void write_task(h5::Id file, const sbb::Task& task, int registers);
std::vector<sbb::Point> read_points(h5::Id group);

// Writes the complete state into the new group `group` (frozen levels,
// the current level, points, counters, schedule position, generator states).
void write_state(h5::Id group, const sbb::RunState& state);
// Reads a state written by write_state; equal, field by field, to the one
// written.
sbb::RunState read_state(h5::Id group, const sbb::ProgramShape& shape);

// The levels of `state` a policy graph runs over: the frozen ones, then the
// current one if it has hosts.
std::vector<const sbb::Level*> policy_levels(const sbb::RunState& state);

}  // namespace runfile
