// sbb/variation.cpp: random programs, program mutation, initial hosts and
// children.
#include "sbb/variation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sbb {

Instruction random_instruction(Rng& rng, const ProgramShape& shape) {
  Instruction in;
  in.op = static_cast<uint8_t>(rng.below(kNumOps));
  in.from_state = static_cast<uint8_t>(rng.below(2));
  in.dst = static_cast<uint8_t>(rng.below(static_cast<uint32_t>(shape.registers)));
  in.src = static_cast<uint8_t>(rng.below(256));
  return in;
}

Program random_program(Rng& rng, const LearnerParams& params, const ProgramShape& shape) {
  Program p;
  int length = rng.between(1, params.max_prog_size);
  p.code.reserve(static_cast<size_t>(length));
  for (int i = 0; i < length; ++i) p.code.push_back(random_instruction(rng, shape));
  compile(p, shape);
  return p;
}

namespace {

// A value of [0, n) other than `old` (n >= 2).
uint8_t other_value(Rng& rng, uint32_t old, uint32_t n) {
  return static_cast<uint8_t>((old + 1 + rng.below(n - 1)) % n);
}

void change_one_field(Instruction& in, Rng& rng, const ProgramShape& shape) {
  switch (rng.below(4)) {
    case 0: in.op = other_value(rng, in.op, kNumOps); break;
    case 1: in.from_state = in.from_state ? 0 : 1; break;
    case 2:
      if (shape.registers > 1)
        in.dst = other_value(rng, in.dst, static_cast<uint32_t>(shape.registers));
      break;
    default: in.src = other_value(rng, in.src, 256); break;
  }
}

}  // namespace

void mutate_program(Program& program, Rng& rng, const LearnerParams& params,
                    const ProgramShape& shape) {
  const std::vector<Instruction> before = program.code;
  std::vector<Instruction>& code = program.code;
  do {
    if (rng.chance(params.p_delete) && code.size() > 1)
      code.erase(code.begin() + rng.below(static_cast<uint32_t>(code.size())));
    if (rng.chance(params.p_add) && static_cast<int>(code.size()) < params.max_prog_size)
      code.insert(code.begin() + rng.below(static_cast<uint32_t>(code.size() + 1)),
                  random_instruction(rng, shape));
    if (rng.chance(params.p_mutate))
      change_one_field(code[rng.below(static_cast<uint32_t>(code.size()))], rng, shape);
    if (rng.chance(params.p_swap) && code.size() > 1) {
      uint32_t i = rng.below(static_cast<uint32_t>(code.size()));
      uint32_t j = rng.below(static_cast<uint32_t>(code.size() - 1));
      if (j >= i) ++j;
      std::swap(code[i], code[j]);
    }
  } while (code == before);
  compile(program, shape);
}

int distinct_actions(const Level& level, std::span<const int64_t> members) {
  std::vector<int32_t> actions;
  for (int64_t id : members) {
    int k = find_symbiont(level, id);
    if (k >= 0) actions.push_back(level.symbionts[k].action);
  }
  std::sort(actions.begin(), actions.end());
  return static_cast<int>(std::unique(actions.begin(), actions.end()) - actions.begin());
}

namespace {

// Symbionts of `level` that are not in `members` (both ascending by id).
std::vector<int64_t> non_members(const Level& level, const std::vector<int64_t>& members) {
  std::vector<int64_t> out;
  for (const Symbiont& s : level.symbionts)
    if (!std::binary_search(members.begin(), members.end(), s.id)) out.push_back(s.id);
  return out;
}

int32_t action_of(const Level& level, int64_t id) {
  return level.symbionts[static_cast<size_t>(find_symbiont(level, id))].action;
}

// Bid profiles for behavioural distinctness.
class BidProfiles {
 public:
  BidProfiles(const Level& level, const VariationContext& vc) : vc_(vc) {
    if (!enabled()) return;
    for (const Symbiont& s : level.symbionts) profiles_.push_back(profile(s.program));
  }
  bool enabled() const { return vc_.params->distinct_bids && !vc_.sample_states.empty(); }
  std::vector<double> profile(const Program& p) const {
    std::vector<double> out;
    out.reserve(vc_.sample_states.size());
    for (const auto& st : vc_.sample_states) out.push_back(bid(p, st.data(), vc_.shape));
    return out;
  }
  bool duplicates(const std::vector<double>& prof) const {
    for (const auto& q : profiles_) {
      bool same = true;
      for (size_t i = 0; i < prof.size() && same; ++i)
        same = std::fabs(prof[i] - q[i]) <= vc_.params->distinct_tolerance;
      if (same) return true;
    }
    return false;
  }
  void add(std::vector<double> prof) { profiles_.push_back(std::move(prof)); }

 private:
  const VariationContext& vc_;
  std::vector<std::vector<double>> profiles_;
};

// A new action for a symbiont of action `old` among `others`' actions, or
// `old` when no other action keeps two distinct ones.
int32_t new_action(int32_t old, std::vector<int32_t> others, int num_actions, Rng& rng) {
  std::sort(others.begin(), others.end());
  others.erase(std::unique(others.begin(), others.end()), others.end());
  std::vector<int32_t> allowed;
  for (int32_t a = 0; a < num_actions; ++a) {
    if (a == old) continue;
    bool keeps_two = others.size() >= 2 || (others.size() == 1 && others[0] != a);
    if (keeps_two) allowed.push_back(a);
  }
  if (allowed.empty()) return old;
  return allowed[rng.below(static_cast<uint32_t>(allowed.size()))];
}

// make_offspring, keeping the program behaviourally distinct from every
// profile in `profiles` when that check is enabled.
Symbiont offspring(const Symbiont& parent, const std::vector<int32_t>& others, RunState& state,
                   const VariationContext& vc, BidProfiles* profiles) {
  const LearnerParams& p = *vc.params;
  Rng& rng = state.variation_rng;
  Symbiont s;
  s.program = parent.program;
  s.action = parent.action;
  s.created = vc.generation;
  if (profiles && profiles->enabled()) {
    std::vector<double> prof;
    for (int attempt = 0;; ++attempt) {
      mutate_program(s.program, rng, p, vc.shape);
      prof = profiles->profile(s.program);
      if (!profiles->duplicates(prof) || attempt >= p.distinct_retries) break;
    }
    profiles->add(std::move(prof));
  } else {
    mutate_program(s.program, rng, p, vc.shape);
  }
  if (rng.chance(p.p_mn)) s.action = new_action(s.action, others, vc.num_actions, rng);
  s.id = state.next_symbiont_id++;
  return s;
}

}  // namespace

Symbiont make_offspring(const Symbiont& parent, const std::vector<int32_t>& others,
                        RunState& state, const VariationContext& vc) {
  return offspring(parent, others, state, vc, nullptr);
}

void initialise_level(Level& level, RunState& state, const VariationContext& vc) {
  const LearnerParams& p = *vc.params;
  if (vc.num_actions < 2)
    throw std::invalid_argument("a level needs at least two actions, it has " +
                                std::to_string(vc.num_actions));
  Rng& rng = state.variation_rng;
  const int count = p.hsize - p.hgap;
  for (int i = 0; i < count; ++i) {
    std::vector<int64_t> members;
    std::vector<int64_t> existing = non_members(level, members);
    int32_t a1 = static_cast<int32_t>(rng.below(static_cast<uint32_t>(vc.num_actions)));
    int32_t a2 = static_cast<int32_t>(rng.below(static_cast<uint32_t>(vc.num_actions - 1)));
    if (a2 >= a1) ++a2;
    for (int32_t a : {a1, a2}) {
      Symbiont s;
      s.id = state.next_symbiont_id++;
      s.action = a;
      s.program = random_program(rng, p, vc.shape);
      s.created = vc.generation;
      members.push_back(s.id);
      level.symbionts.push_back(std::move(s));
    }
    int target = rng.between(2, p.omega);
    while (static_cast<int>(members.size()) < target && !existing.empty()) {
      uint32_t k = rng.below(static_cast<uint32_t>(existing.size()));
      members.push_back(existing[k]);
      existing.erase(existing.begin() + k);
    }
    std::sort(members.begin(), members.end());
    Host h;
    h.id = state.next_host_id++;
    h.members = std::move(members);
    h.created = vc.generation;
    level.hosts.push_back(std::move(h));
  }
}

void make_children(Level& level, RunState& state, const VariationContext& vc) {
  const LearnerParams& p = *vc.params;
  Rng& rng = state.variation_rng;
  const uint32_t parents = static_cast<uint32_t>(level.hosts.size());
  if (parents == 0) throw std::logic_error("make_children: no surviving hosts");
  BidProfiles profiles(level, vc);
  std::vector<Host> children;

  for (int c = 0; c < p.hgap; ++c) {
    std::vector<int64_t> members = level.hosts[rng.below(parents)].members;

    // Remove symbionts: the first removal is certain, each next one with
    // probability b *= p_md; never below two members or two actions.
    for (double b = 1.0; members.size() > 2 && rng.uniform() < b; b *= p.p_md) {
      std::vector<size_t> removable;
      for (size_t k = 0; k < members.size(); ++k) {
        std::vector<int64_t> rest = members;
        rest.erase(rest.begin() + static_cast<std::ptrdiff_t>(k));
        if (distinct_actions(level, rest) >= 2) removable.push_back(k);
      }
      if (removable.empty()) break;
      members.erase(members.begin() +
                    static_cast<std::ptrdiff_t>(removable[rng.below(static_cast<uint32_t>(removable.size()))]));
    }

    // Add existing symbionts, likewise with b *= p_ma, up to omega.
    for (double b = 1.0; static_cast<int>(members.size()) < p.omega && rng.uniform() < b;
         b *= p.p_ma) {
      std::vector<int64_t> candidates = non_members(level, members);
      if (candidates.empty()) break;
      members.push_back(candidates[rng.below(static_cast<uint32_t>(candidates.size()))]);
      std::sort(members.begin(), members.end());
    }

    // Mutate members: each with probability p_mm is replaced by a new,
    // mutated copy; passes repeat until at least one member changed.
    if (p.p_mm > 0.0) {
      bool changed = false;
      while (!changed) {
        for (size_t k = 0; k < members.size(); ++k) {
          if (!rng.chance(p.p_mm)) continue;
          std::vector<int32_t> others;
          for (size_t j = 0; j < members.size(); ++j)
            if (j != k) others.push_back(action_of(level, members[j]));
          const Symbiont parent = level.symbionts[static_cast<size_t>(find_symbiont(level, members[k]))];
          Symbiont s = offspring(parent, others, state, vc, &profiles);
          members[k] = s.id;
          level.symbionts.push_back(std::move(s));
          changed = true;
        }
      }
      std::sort(members.begin(), members.end());
    }

    Host h;
    h.id = state.next_host_id++;
    h.members = std::move(members);
    h.created = vc.generation;
    children.push_back(std::move(h));
  }
  for (Host& h : children) level.hosts.push_back(std::move(h));
}

}  // namespace sbb
