// runfile/records.h: every record a run file stores, declared
// once as a table of columns (table.h). Writing, reading, cutting back, the
// checks on opening, and the column tables of docs/hdf5-layout.md all come
// from these lists: a new field is one line here plus the code that
// produces its value. tests/runfile/records_test.cpp checks the
// docs against them; experiments/scripts/check_layout.py reads the docs'
// tables to check files with h5py.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "runfile/attributes.h"
#include "runfile/layout.h"
#include "runfile/table.h"
#include "sbb/environment.h"
#include "sbb/population.h"
#include "sbb/run.h"

namespace runfile {

// --- row types that are not the learner's own structs ------------------------

// One host's shared fitness in one generation (/generation_hosts).
struct GenerationHost {
  int64_t generation = 0;
  int64_t host_id = -1;
  double shared = 0.0;
};

// What the log holds about one episode besides its steps (/episodes).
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

// A row of /episodes: the episode and its final state.
struct EpisodeRow {
  EpisodeInfo info;
  std::vector<double> final_observation;  // state_dim
  std::vector<double> final_raw_state;    // raw_dim
};

// A row of /steps: one step, before its action unless said.
struct StepRow {
  std::vector<double> observation;  // state_dim (absent from logs whose observation is the raw state)
  std::vector<double> raw_state;    // raw_dim
  int32_t action = 0;
  double reward = 0.0;
  bool terminated = false, truncated = false;  // after the step
  // The decision path, column l = level l; -1 / NaN above the top level.
  std::array<int32_t, kMaxPathLevels> path_host{};
  std::array<int64_t, kMaxPathLevels> path_host_id{};
  std::array<int64_t, kMaxPathLevels> path_symbiont{};
  std::array<double, kMaxPathLevels> path_bid{};
};

// One host of a level on one point of an evaluation set (/final/levels/
// level_L/test: every host of every level on every test point).
struct HostPointOutcome {
  int32_t host = -1;   // index in its level
  int32_t point = -1;  // index in the set
  sbb::Outcome outcome;
};

// One symbiont of the champion's policy tree (/final/champion/tree): the
// champion's members, and for each level-l > 0 member the members of the
// level-(l-1) host it names, down to atomic actions.
struct PolicyNode {
  int32_t level = 0;            // level of the host the symbiont belongs to
  int32_t host = -1;            // that host's index in its level
  int64_t host_id = -1;
  int64_t symbiont_id = -1;
  int32_t action = 0;           // level 0: atomic action; above: host index one level down
  int32_t effective_length = 0; // instructions after intron removal
  int32_t parent = -1;          // row of the symbiont that named this host (-1: the champion's)
};

// --- the declarations --------------------------------------------------------

const Columns<sbb::Outcome>& outcome_columns();
const Columns<sbb::Point>& point_columns();
const Columns<sbb::PointOutcome>& point_outcome_columns();  // point_id + outcome
const Columns<sbb::GenerationStats>& generation_columns();
const Columns<GenerationHost>& generation_host_columns();
const Columns<EpisodeRow>& episode_columns();
const Columns<StepRow>& step_columns();
const Columns<sbb::Symbiont>& symbiont_columns();
const Columns<sbb::Host>& host_columns();
const Columns<sbb::PointOutcome>& host_outcome_columns();  // outcome_ prefixed, in hosts/
const Columns<HostPointOutcome>& host_test_columns();
const Columns<PolicyNode>& policy_node_columns();
// /schedule: one row per [[phase]] of the run (the level action an int8
// enum of kLevelActionNames, the configured names as strings).
const Columns<sbb::PhaseConfig>& schedule_columns();

// --- records stored as an object's attributes (attributes.h) -----------------

// /task's shapes: the sizes every reader of the file goes by.
struct TaskShape {
  int state_dim = 0;    // observation size
  int raw_dim = 0;      // raw state size
  int point_dim = 0;    // meaningful values of a point
  int num_actions = 0;  // atomic actions
  int registers = 0;    // [sbb] registers (0 in a baseline's file: no programs)
  sbb::Mode evaluation_mode;  // the task's validation and test mode
};
const Attributes<TaskShape>& task_attributes();
// The scalars of a checkpoint's sbb::RunState (its levels and points are
// tables; `frozen_levels`, the count that sizes them, is written before).
const Attributes<sbb::RunState>& state_attributes();
// What the file held when its checkpoint was saved (the other attributes of
// /checkpoint): resuming cuts the file back to it.
struct CheckpointRows {
  int64_t generation_rows = 0;       // rows of /generations
  int64_t generation_host_rows = 0;  // rows of /generation_hosts
  int64_t episode_rows = 0;          // logged episodes
  int64_t step_rows = 0;             // logged steps
};
const Attributes<CheckpointRows>& checkpoint_row_attributes();
// /schedule's attributes: the evaluation sets and what the run file records
// when, from the run's configuration (a reader fills in these fields only).
const Attributes<sbb::RunConfig>& schedule_attributes();

// Every table, by the name docs/hdf5-layout.md marks it with
// (<!-- columns: NAME -->), rendered as markdown (table.h markdown()).
struct DocumentedTable {
  std::string name;
  std::string markdown;
};
std::vector<DocumentedTable> documented_tables();

}  // namespace runfile
