// sbb/params.h: the learner's parameters (thesis Table 4.2 and Section 3),
// in one place with their units, ranges and sources, and the reading of
// them from a configuration's [sbb] table.
#pragma once

#include <cstdint>

namespace sbb {

class ConfigTable;

struct LearnerParams {
  // Populations (Table 4.2).
  int psize = 120;  // points in the point population after adding new ones
  int pgap = 20;    // points replaced per generation (thesis 3.2.1)
  int hsize = 120;  // hosts after adding children
  int hgap = 60;    // hosts removed (the worst) per generation (thesis 3.2.2)
  int omega = 10;   // max symbionts per host (10 pinball, 15 truck, 30 single level)

  // Programs (Table 4.2).
  int registers = 8;       // numRegisters
  int max_prog_size = 48;  // maxProgSize (96 in single-level runs)

  // Host variation (thesis 3.3; SCM's operators).
  double p_md = 0.7;  // symbiont removal: keep removing with prob. b *= p_md
  double p_ma = 0.7;  // symbiont addition: keep adding with prob. b *= p_ma
  double p_mm = 0.2;  // each member is replaced by a mutated copy
  double p_mn = 0.1;  // a mutated copy also gets a new action

  // Program variation (Table 4.2), applied until the program changed.
  double p_delete = 0.5;  // delete a random instruction
  double p_add = 0.5;     // insert a random instruction
  double p_mutate = 1.0;  // change one field of a random instruction
  double p_swap = 1.0;    // swap two instructions

  // Behavioural distinctness (SCM; docs/learner.md): a mutated program
  // whose bids on `distinct_sample` recent states all lie within
  // `distinct_tolerance` of an existing symbiont's is mutated again, up to
  // `distinct_retries` times.
  bool distinct_bids = true;
  int distinct_sample = 50;
  double distinct_tolerance = 1e-5;
  int distinct_retries = 20;

  // Bids run as machine code compiled per generation (sbb/bid_jit.h) where
  // the build has it; false: interpreted. Results are bit-identical either
  // way (docs/learner.md, "Bids"); this only trades speed for simplicity.
  bool compiled_bids = true;
  // With compiled bids on a CPU with AVX, a host plays several episodes at
  // once, their bids computed in SIMD lanes (PolicyGraph::decide_lanes);
  // false: one at a time. Bit-identical either way (docs/learner.md, "Bids").
  bool episode_lanes = true;
  // Lanes per compiled call: 0 the widest this CPU has (8 with AVX-512F,
  // else 4), or 4, or 8 (where the CPU has AVX-512F; else 4). Speed only:
  // bit-identical for every width.
  int lane_width = 0;
  friend bool operator==(const LearnerParams&, const LearnerParams&) = default;
};

// Reads [sbb]; every key optional with the default above; out-of-range
// values throw ConfigError. Cross-checks: pgap < psize, hgap < hsize,
// omega >= 2.
LearnerParams read_learner_params(ConfigTable& table);

}  // namespace sbb
