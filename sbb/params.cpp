// sbb/params.cpp: reading LearnerParams from [sbb].
#include "sbb/params.h"

#include "base/config.h"
#include "sbb/program.h"

namespace sbb {

LearnerParams read_learner_params(ConfigTable& t) {
  LearnerParams p;
  auto i32 = [&](const char* key, int def, int lo, int hi) {
    return static_cast<int>(t.integer(key, def, lo, hi));
  };
  p.psize = i32("psize", p.psize, 2, 1000000);
  p.pgap = i32("pgap", p.pgap, 1, 1000000);
  p.hsize = i32("hsize", p.hsize, 2, 1000000);
  p.hgap = i32("hgap", p.hgap, 1, 1000000);
  p.omega = i32("omega", p.omega, 2, 10000);
  p.registers = i32("registers", p.registers, 1, kMaxRegisters);
  p.max_prog_size = i32("max_prog_size", p.max_prog_size, 1, 100000);
  p.p_md = t.number("p_md", p.p_md, 0.0, 1.0);
  p.p_ma = t.number("p_ma", p.p_ma, 0.0, 1.0);
  p.p_mm = t.number("p_mm", p.p_mm, 0.0, 1.0);
  p.p_mn = t.number("p_mn", p.p_mn, 0.0, 1.0);
  p.p_delete = t.number("p_delete", p.p_delete, 0.0, 1.0);
  p.p_add = t.number("p_add", p.p_add, 0.0, 1.0);
  p.p_mutate = t.number("p_mutate", p.p_mutate, 0.0, 1.0);
  p.p_swap = t.number("p_swap", p.p_swap, 0.0, 1.0);
  p.distinct_bids = t.boolean("distinct_bids", p.distinct_bids);
  p.distinct_sample = i32("distinct_sample", p.distinct_sample, 1, 100000);
  p.distinct_tolerance = t.number("distinct_tolerance", p.distinct_tolerance, 0.0, 1e9);
  p.distinct_retries = i32("distinct_retries", p.distinct_retries, 0, 100000);
  p.compiled_bids = t.boolean("compiled_bids", p.compiled_bids);
  p.episode_lanes = t.boolean("episode_lanes", p.episode_lanes);
  p.lane_width = i32("lane_width", p.lane_width, 0, 8);
  if (p.lane_width != 0 && p.lane_width != 4 && p.lane_width != 8)
    t.fail("lane_width", "must be 0 (the widest this CPU has), 4 or 8");

  if (p.pgap >= p.psize) t.fail("pgap", "must be smaller than psize (" + std::to_string(p.psize) + ")");
  if (p.hgap >= p.hsize) t.fail("hgap", "must be smaller than hsize (" + std::to_string(p.hsize) + ")");
  if (p.p_mutate + p.p_swap + p.p_add + p.p_delete <= 0.0)
    t.fail("p_mutate", "at least one of p_delete, p_add, p_mutate, p_swap must be > 0");
  return p;
}

}  // namespace sbb
