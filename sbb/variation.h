// sbb/variation.h: making programs, symbionts and hosts (thesis 3.3 with
// SCM's operators; reference/sbb/ALGORITHM.md). All randomness comes from the
// Rng passed in; given the same generator state the same children result.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "sbb/params.h"
#include "sbb/population.h"

namespace sbb {

// What variation needs to know about the level being evolved.
struct VariationContext {
  const LearnerParams* params = nullptr;
  ProgramShape shape;
  int num_actions = 0;       // atomic actions (level 0) or hosts below (level > 0)
  int64_t generation = 0;    // stamped on what is created
  // States on which bids are compared for behavioural distinctness
  // (params->distinct_bids); each has shape.state_dim values. May be empty.
  std::vector<std::vector<double>> sample_states;
};

// A random instruction (every field uniform over its range).
Instruction random_instruction(Rng& rng, const ProgramShape& shape);

// A compiled random program of uniform length in 1..max_prog_size.
Program random_program(Rng& rng, const LearnerParams& params, const ProgramShape& shape);

// Changes `program` (thesis Table 4.2): with p_delete delete a random
// instruction (if longer than 1), with p_add insert one (if shorter than
// max_prog_size), with p_mutate change one field of a random instruction,
// with p_swap swap two; repeated until the code differs from the input.
// The result is compiled.
void mutate_program(Program& program, Rng& rng, const LearnerParams& params,
                    const ProgramShape& shape);

// Number of distinct actions among `members` (symbiont ids of `level`).
int distinct_actions(const Level& level, std::span<const int64_t> members);

// A new symbiont from `parent`: a mutated copy of its program; with
// probability p_mn a new action, drawn among those that keep at least two
// distinct actions together with `others` (the actions of the host's other
// members). Gets the next symbiont id. (make_children also keeps it
// behaviourally distinct when params->distinct_bids is on.)
Symbiont make_offspring(const Symbiont& parent, const std::vector<int32_t>& others,
                        RunState& state, const VariationContext& vc);

// Builds the initial host population of a new level (ALGORITHM.md):
// hsize - hgap hosts, each with two new symbionts of different random
// actions, then grown with existing symbionts towards a random size
// <= omega. Appends to `level` and advances the id counters in `state`.
void initialise_level(Level& level, RunState& state, const VariationContext& vc);

// Makes params.hgap children of the surviving hosts (thesis 3.3): each a
// clone of a uniformly drawn parent, then symbiont removal, addition and
// member mutation (new symbionts for mutated members). Appends hosts and
// new symbionts to `level`.
void make_children(Level& level, RunState& state, const VariationContext& vc);

}  // namespace sbb
