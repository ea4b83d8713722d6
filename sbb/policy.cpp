// sbb/policy.cpp: PolicyGraph and hierarchical decisions.
#include "sbb/policy.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sbb {

PolicyGraph::PolicyGraph(const std::vector<Level>& frozen, const Level& current, ProgramShape shape,
                         BidEngine engine, bool lanes, int width)
    : shape_(shape) {
  auto add_level = [&](const Level& level) {
    LevelView view;
    view.hosts.reserve(level.hosts.size());
    for (const Host& h : level.hosts) {
      HostView hv{static_cast<int32_t>(view.members.size()), static_cast<int32_t>(h.members.size()),
                  nullptr, nullptr};
      for (int64_t id : h.members) {
        int k = find_symbiont(level, id);
        if (k < 0)
          throw std::logic_error("host " + std::to_string(h.id) + " references missing symbiont " +
                                 std::to_string(id));
        const Symbiont& s = level.symbionts[k];
        const std::vector<Instruction>& eff = s.program.effective;
        view.members.push_back({static_cast<int32_t>(view.code.size()),
                                static_cast<int32_t>(eff.size()), s.action, k, s.id});
        view.code.insert(view.code.end(), eff.begin(), eff.end());
      }
      view.hosts.push_back(hv);
    }
    levels_.push_back(std::move(view));
  };
  for (const Level& l : frozen) add_level(l);
  if (!current.hosts.empty()) add_level(current);
  if (levels() > kMaxLevels)
    throw std::invalid_argument("hierarchy deeper than " + std::to_string(kMaxLevels) + " levels");

  // Compile every host of every level into one block of machine code.
  if (engine == BidEngine::compiled && jit::available() && shape.registers <= jit::kMaxRegisters)
    engine_ = BidEngine::compiled;
  size_t total_hosts = 0;
  for (const LevelView& lv : levels_) total_hosts += lv.hosts.size();
  if (engine_ == BidEngine::compiled && total_hosts > 0) {
    code_ = compile_block(frozen, current, 1);
    if (width == 0) width = jit::wide_available() ? kMaxLanes : kLanes;
    if (width != kLanes && width != kMaxLanes)
      throw std::invalid_argument("PolicyGraph: lane width must be 0, " + std::to_string(kLanes) +
                                  " or " + std::to_string(kMaxLanes));
    if (width == kMaxLanes && !jit::wide_available()) width = kLanes;
    if (lanes && jit::lanes_available()) {
      width_ = width;
      lanes_ = compile_block(frozen, current, width);
    }
  }
}

std::shared_ptr<const jit::CodeBlock> PolicyGraph::compile_block(const std::vector<Level>& frozen,
                                                                 const Level& current, int lanes) {
  // Every symbiont's program once, then every host calling its members'.
  std::vector<const Level*> sources(frozen.size());
  for (size_t l = 0; l < frozen.size(); ++l) sources[l] = &frozen[l];
  if (!current.hosts.empty()) sources.push_back(&current);
  size_t bytes = 0;
  for (size_t l = 0; l < levels_.size(); ++l) {
    for (const Symbiont& s : sources[l]->symbionts) {
      size_t calls = 0;
      for (const Instruction& in : s.program.effective) calls += is_unary(static_cast<Op>(in.op));
      bytes += jit::CodeBlock::program_bytes(s.program.effective.size(), calls, lanes);
    }
    for (const HostView& hv : levels_[l].hosts)
      bytes += jit::CodeBlock::host_bytes(static_cast<size_t>(hv.size), lanes);
  }
  auto block = std::make_shared<jit::CodeBlock>(shape_.registers, bytes, lanes);
  std::vector<int32_t> first_program(levels_.size());
  for (size_t l = 0; l < levels_.size(); ++l) {
    first_program[l] = -1;
    for (const Symbiont& s : sources[l]->symbionts) {
      const int32_t p = block->add_program(s.program.effective);
      if (first_program[l] < 0) first_program[l] = p;
    }
  }
  std::vector<int32_t> programs;
  for (size_t l = 0; l < levels_.size(); ++l)
    for (HostView& hv : levels_[l].hosts) {
      programs.clear();
      for (int32_t m = hv.first; m < hv.first + hv.size; ++m)
        programs.push_back(first_program[l] + levels_[l].members[static_cast<size_t>(m)].symbiont);
      block->add_host(programs);
    }
  block->finish();
  int k = 0;
  for (LevelView& lv : levels_)
    for (HostView& hv : lv.hosts) {
      if (lanes > 1)
        hv.bids_lanes = block->lanes_host(k++);
      else
        hv.bids = block->host(k++);
    }
  return block;
}

size_t PolicyGraph::code_bytes() const { return code_ ? code_->bytes() : 0; }

Decision PolicyGraph::decide(int level, int host, const double* state) const {
  Decision d;
  d.levels = level + 1;
  if (engine_ == BidEngine::compiled) {
    // Compiled: each host's function runs its members and picks the winner.
    for (int l = level, depth = 0; l >= 0; --l, ++depth) {
      const LevelView& lv = levels_[static_cast<size_t>(l)];
      const HostView& hv = lv.hosts[static_cast<size_t>(host)];
      double best;
      const int32_t k = hv.bids(state, &best);
      const Member& w = lv.members[static_cast<size_t>(hv.first + k)];
      d.choices[depth] = {host, w.id, best};
      host = w.action;  // next level down: index of a host; at level 0 the action
    }
    d.action = host;
    return d;
  }
  // Interpreted: one bank for every bid of the decision, registers then state.
  double bank[kBankSize];
  for (int i = 0; i < shape_.state_dim; ++i) bank[shape_.registers + i] = state[i];
  for (int l = level, depth = 0; l >= 0; --l, ++depth) {
    const LevelView& lv = levels_[static_cast<size_t>(l)];
    const HostView& hv = lv.hosts[static_cast<size_t>(host)];
    const Member* team = lv.members.data() + hv.first;
    double best = -std::numeric_limits<double>::infinity();
    int winner = 0;
    for (int k = 0; k < hv.size; ++k) {
      double b = execute_in({lv.code.data() + team[k].first, static_cast<size_t>(team[k].length)},
                            bank, shape_.registers);
      if (!std::isfinite(b)) continue;
      if (b > best) {
        best = b;
        winner = k;
      }
    }
    const Member& w = team[winner];
    d.choices[depth] = {host, w.id, best};
    host = w.action;  // next level down: index of a host; at level 0 the action
  }
  d.action = host;
  return d;
}

}  // namespace sbb

namespace sbb {

void PolicyGraph::decide_lanes(int level, int host, const double* states, int n,
                               uint32_t active, Decision* out) const {
  const int dim = shape_.state_dim;
  n = std::clamp(n, 0, kInFlight);
  active &= n >= 32 ? ~0u : (1u << n) - 1;
  if (!lanes_) {
    for (int e = 0; e < n; ++e)
      if (active & (1u << e)) out[e] = decide(level, host, states + static_cast<ptrdiff_t>(e) * dim);
    return;
  }
  int32_t at[kInFlight];  // each episode's host at the level being decided
  for (int e = 0; e < n; ++e) {
    at[e] = host;
    if (active & (1u << e)) out[e].levels = level + 1;
  }
  const int width = width_;
  alignas(64) double lanes[kMaxStateDim * kMaxLanes];  // variable by variable
  alignas(64) double best[kMaxLanes];
  alignas(64) double winner[kMaxLanes];
  for (int l = level, depth = 0; l >= 0; --l, ++depth) {
    const LevelView& lv = levels_[static_cast<size_t>(l)];
    auto take = [&](int e, int32_t h, int32_t k, double b) {
      const Member& w = lv.members[static_cast<size_t>(lv.hosts[static_cast<size_t>(h)].first + k)];
      out[e].choices[depth] = {h, w.id, b};
      at[e] = w.action;  // next level down: a host; at level 0 the action
    };
    uint32_t pending = active;
    while (pending) {
      // The host of the first pending episode, and up to `width` pending
      // episodes at it.
      const int32_t h = at[std::countr_zero(pending)];
      const HostView& hv = lv.hosts[static_cast<size_t>(h)];
      int sel[kMaxLanes];
      int m = 0;
      for (uint32_t p = pending; p && m < width; p &= p - 1) {
        const int e = std::countr_zero(p);
        if (at[e] == h) sel[m++] = e;
      }
      for (int i = 0; i < m; ++i) pending &= ~(1u << sel[i]);
      if (m == 1) {
        double b;
        const int32_t k = hv.bids(states + static_cast<ptrdiff_t>(sel[0]) * dim, &b);
        take(sel[0], h, k, b);
        continue;
      }
      // Unused lanes repeat the last episode's state (finite, like it).
      for (int lane = 0; lane < width; ++lane) {
        const double* s = states + static_cast<ptrdiff_t>(sel[std::min(lane, m - 1)]) * dim;
        for (int j = 0; j < dim; ++j) lanes[width * j + lane] = s[j];
      }
      hv.bids_lanes(lanes, best, winner);
      for (int i = 0; i < m; ++i) take(sel[i], h, static_cast<int32_t>(winner[i]), best[i]);
    }
  }
  for (int e = 0; e < n; ++e)
    if (active & (1u << e)) out[e].action = at[e];
}

}  // namespace sbb
