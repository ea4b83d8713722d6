// sbb/population.h: the learner's data: symbionts, hosts, levels of the
// hierarchy and the whole state of a run. Plain structs, ordered by id, so
// that a run can be checkpointed field by field and reproduced exactly.
#pragma once

#include <cstdint>
#include <vector>

#include "sbb/environment.h"
#include "sbb/program.h"
#include "base/rng.h"

namespace sbb {

// A symbiont <a, p> (thesis 3.1.1). At level 0 `action` is an atomic action
// of the task; at level l > 0 it is the index of a host of the frozen level
// l - 1 (a meta action, thesis 3.4).
struct Symbiont {
  int64_t id = -1;
  int32_t action = 0;
  Program program;
  int64_t created = 0;  // generation (run-wide) it was made in
};

// What a host scored on one point.
struct PointOutcome {
  int64_t point_id = -1;
  Outcome outcome;
  friend bool operator==(const PointOutcome&, const PointOutcome&) = default;
};

// A host: a team of 2..omega distinct symbionts with at least two distinct
// actions (thesis 3.1.2).
struct Host {
  int64_t id = -1;
  std::vector<int64_t> members;        // symbiont ids, ascending
  HostContext context;                 // the domain's memory of this host
  std::vector<PointOutcome> outcomes;  // per point, ascending point id
  int64_t created = 0;                 // generation it was made in
};

// One level of the hierarchy: hosts and the symbionts they reference.
// Frozen levels never change; their hosts are the actions of the next
// level's symbionts, by position in `hosts`.
struct Level {
  std::vector<Symbiont> symbionts;  // ascending id
  std::vector<Host> hosts;          // ascending id
};

// The complete, checkpointable state of a run.
struct RunState {
  std::vector<Level> frozen;  // levels 0 .. L-1, frozen
  Level current;              // level L = frozen.size(), under evolution
  std::vector<Point> points;  // the point population, ascending id

  int64_t next_symbiont_id = 0;
  int64_t next_host_id = 0;
  int64_t next_point_id = 0;

  int32_t phase = 0;               // index into the run's phases
  int64_t phase_generation = 0;    // generations completed in this phase
  int64_t generation = 0;          // generations completed in the run
  bool phase_started = false;      // this phase's setup has been done

  Rng point_rng;      // draws training points
  Rng variation_rng;  // drives selection of parents and variation

  int level() const { return static_cast<int>(frozen.size()); }
};

// Index of the symbiont with `id` in `level.symbionts`, or -1.
int find_symbiont(const Level& level, int64_t id);
// Index of the host with `id` in `level.hosts`, or -1.
int find_host(const Level& level, int64_t id);

// A 64-bit digest of everything in `state` (populations, programs,
// outcomes, contexts, points, counters, schedule, generator states), bit
// for bit: equal states have equal fingerprints, and a difference anywhere
// almost surely changes it. For determinism and resume tests.
uint64_t fingerprint(const RunState& state);

}  // namespace sbb
