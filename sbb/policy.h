// sbb/policy.h: how a host decides (thesis 3.1.2 and 3.4). Every symbiont of
// the host bids on the state; the highest bid wins; at level l > 0 the
// winner's action is a host of level l - 1, which decides in turn on the same
// state, down to an atomic action.
//
// PolicyGraph is a read-only view over a run's levels, built once per
// generation and shared by the evaluation threads: per level, its hosts'
// members flattened into one array, and each host's members' programs either
// compiled into one machine-code function (sbb/bid_jit.h, the default where
// the build has it) or copied into one contiguous block for the interpreter.
// Both give bit-identical decisions. decide() allocates nothing.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "sbb/bid_jit.h"
#include "sbb/population.h"

namespace sbb {

// How a graph computes bids: `interpreter` runs execute_in (sbb/program.h),
// the reference; `compiled` runs machine code made when the graph is built,
// falling back to the interpreter where the build has no JIT or the run has
// more than jit::kMaxRegisters registers.
enum class BidEngine : uint8_t { interpreter, compiled };

// Episodes one host plays at once in SIMD lanes (PolicyGraph::decide_lanes).
inline constexpr int kLanes = jit::kLanes;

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
  // `lanes`: also compile every host for kLanes states at once
  // (decide_lanes), where the engine is compiled and the CPU has AVX.
  PolicyGraph(const std::vector<Level>& frozen, const Level& current, ProgramShape shape,
              BidEngine engine = BidEngine::compiled, bool lanes = true);

  // Number of levels (frozen + current if it has hosts).
  int levels() const { return static_cast<int>(levels_.size()); }
  // Hosts at `level`.
  int hosts(int level) const { return static_cast<int>(levels_[level].hosts.size()); }
  // The observation size the graph's programs read.
  int state_dim() const { return shape_.state_dim; }
  // The engine in use (compiled only if requested and possible).
  BidEngine engine() const { return engine_; }
  // Bytes of machine code (0 when interpreting).
  size_t code_bytes() const;

  // Host `host` of level `level` decides on `state`. Ties between equal bids
  // go to the member with the lowest symbiont id (members are ascending); a
  // non-finite bid counts as -infinity and never beats a finite one.
  Decision decide(int level, int host, const double* state) const;

  // True when decide_lanes runs compiled 4-lane code (else it decides lane
  // by lane, with the same results).
  bool lanes() const { return lanes_ != nullptr; }
  // Host `host` of level `level` decides on kLanes states at once, held
  // variable by variable (states[kLanes * j + lane]); out[lane] is
  // decide(level, host, that lane's state), bit for bit, for every lane set
  // in `active` (the others are left as they were). Below the top level the
  // lanes may have chosen different hosts: each distinct host runs once on
  // all lanes. Allocates nothing.
  void decide_lanes(int level, int host, const double* states, unsigned active,
                    Decision* out) const;

 private:
  struct Member {
    int32_t first;   // its effective code: LevelView::code[first, first + length)
    int32_t length;
    int32_t action;    // atomic action (level 0) or host index of the level below
    int32_t symbiont;  // index in its level's symbionts
    int64_t id;
  };
  struct HostView {
    int32_t first;  // its members: LevelView::members[first, first + size)
    int32_t size;
    jit::HostFn bids;    // the compiled host, or null when interpreting
    jit::HostFn4 bids4;  // the compiled 4-lane host, or null
  };
  struct LevelView {
    std::vector<HostView> hosts;
    std::vector<Member> members;    // host by host, each host's in ascending id
    std::vector<Instruction> code;  // member by member, in the same order
  };
  // Compiles every host of every level into one block of `lanes` lanes and
  // sets the hosts' bids (1 lane) or bids4 (kLanes).
  std::shared_ptr<const jit::CodeBlock> compile_block(const std::vector<Level>& frozen,
                                                      const Level& current, int lanes);

  std::vector<LevelView> levels_;
  BidEngine engine_ = BidEngine::interpreter;
  std::shared_ptr<const jit::CodeBlock> code_;  // compiled hosts (null when interpreting)
  std::shared_ptr<const jit::CodeBlock> lanes_;  // compiled 4-lane hosts, or null
  ProgramShape shape_;
};

}  // namespace sbb
