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

// States one compiled call bids on at once, one per SIMD lane: kLanes with
// AVX, kMaxLanes with AVX-512F (PolicyGraph::lane_width()).
inline constexpr int kLanes = jit::kLanes;
inline constexpr int kMaxLanes = jit::kWideLanes;

// Episodes of one host that one thread plays at once (in flight). Their
// decisions are made together (PolicyGraph::decide_lanes): the top level's
// in kLanes-wide calls, and below it, where each episode has chosen its own
// host, the episodes at the same host are packed as many to a call as
// there are lanes. More episodes in flight than lanes fill more of those
// calls (issue 26).
inline constexpr int kInFlight = 4 * kMaxLanes;
static_assert(kInFlight <= 32, "decide_lanes' active set is a 32-bit mask");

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
  // `lanes`: also compile every host for several states at once
  // (decide_lanes), where the engine is compiled and the CPU has AVX:
  // `width` lanes (kLanes or kMaxLanes; kMaxLanes falls back to kLanes
  // without AVX-512F), or 0 for the widest the CPU has. The width changes
  // no result.
  PolicyGraph(const std::vector<Level>& frozen, const Level& current, ProgramShape shape,
              BidEngine engine = BidEngine::compiled, bool lanes = true, int width = 0);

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

  // True when decide_lanes runs compiled 4-lane code (else it decides
  // episode by episode, with the same results).
  bool lanes() const { return lanes_ != nullptr; }
  // States per compiled lanes call (0 without lanes).
  int lane_width() const { return lanes_ ? width_ : 0; }
  // Host `host` of level `level` decides for n <= kInFlight episodes at
  // once, episode e's state at states[e * state_dim(), ...); out[e] is
  // decide(level, host, that state), bit for bit, for every e set in
  // `active` (the others are left as they were). At each level the
  // episodes at one host are packed lane_width() to a lanes call, in
  // episode order; an episode alone at its host runs the 1-lane code
  // (cheaper).
  // Allocates nothing.
  void decide_lanes(int level, int host, const double* states, int n, uint32_t active,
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
    jit::LanesFn bids_lanes;  // the compiled lanes host, or null
  };
  struct LevelView {
    std::vector<HostView> hosts;
    std::vector<Member> members;    // host by host, each host's in ascending id
    std::vector<Instruction> code;  // member by member, in the same order
  };
  // Compiles every host of every level into one block of `lanes` lanes and
  // sets the hosts' bids (1 lane) or bids_lanes (more).
  std::shared_ptr<const jit::CodeBlock> compile_block(const std::vector<Level>& frozen,
                                                      const Level& current, int lanes);

  std::vector<LevelView> levels_;
  BidEngine engine_ = BidEngine::interpreter;
  std::shared_ptr<const jit::CodeBlock> code_;  // compiled hosts (null when interpreting)
  std::shared_ptr<const jit::CodeBlock> lanes_;  // compiled lanes hosts, or null
  int width_ = 0;                                // their lanes
  ProgramShape shape_;
};

}  // namespace sbb
