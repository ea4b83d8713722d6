// sbb/policy.h: how a host decides (thesis 3.1.2 and 3.4). Every symbiont of
// the host bids on the state; the highest bid wins; at level l > 0 the
// winner's action is a host of level l - 1, which decides in turn on the same
// state, down to an atomic action.
//
// PolicyGraph is a read-only view over a run's levels, with each host's
// members resolved to pointers, built once per generation and shared by the
// evaluation threads. decide() allocates nothing.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sbb/population.h"

namespace sbb {

// Deepest hierarchy supported (levels 0..kMaxLevels-1).
inline constexpr int kMaxLevels = 8;

// The winner at one level of a decision.
struct LevelChoice {
  int32_t host = -1;          // host index within its level
  int64_t symbiont_id = -1;   // winning symbiont
  double bid = 0.0;           // its bid
};

// A whole decision: from the top level (choices[0]) down to level 0
// (choices[levels - 1]), and the atomic action reached.
struct Decision {
  int32_t action = -1;
  int32_t levels = 0;
  std::array<LevelChoice, kMaxLevels> choices{};
};

class PolicyGraph {
 public:
  // A view of `frozen` levels plus `current` (which may be empty when only
  // frozen levels are to be run). The levels must outlive the graph and
  // must not change while it is used.
  PolicyGraph(const std::vector<Level>& frozen, const Level& current, ProgramShape shape);

  // Number of levels (frozen + current if it has hosts).
  int levels() const { return static_cast<int>(teams_.size()); }
  // Hosts at `level`.
  int hosts(int level) const { return static_cast<int>(teams_[level].size()); }

  // Host `host` of level `level` decides on `state`. Ties between equal bids
  // go to the member with the lowest symbiont id (members are ascending); a
  // non-finite bid counts as -infinity and never beats a finite one.
  Decision decide(int level, int host, const double* state) const;

 private:
  struct Member {
    const Instruction* code;
    int32_t length;
    int32_t action;
    int64_t id;
  };
  // teams_[level][host] = the host's members.
  std::vector<std::vector<std::vector<Member>>> teams_;
  ProgramShape shape_;
};

}  // namespace sbb
