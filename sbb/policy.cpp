// sbb/policy.cpp: PolicyGraph and hierarchical decisions.
#include "sbb/policy.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace sbb {

PolicyGraph::PolicyGraph(const std::vector<Level>& frozen, const Level& current, ProgramShape shape)
    : shape_(shape) {
  auto add_level = [&](const Level& level) {
    std::vector<std::vector<Member>> teams;
    teams.reserve(level.hosts.size());
    for (const Host& h : level.hosts) {
      std::vector<Member> team;
      for (int64_t id : h.members) {
        int k = find_symbiont(level, id);
        if (k < 0)
          throw std::logic_error("host " + std::to_string(h.id) + " references missing symbiont " +
                                 std::to_string(id));
        const Symbiont& s = level.symbionts[k];
        team.push_back({s.program.effective.data(), static_cast<int32_t>(s.program.effective.size()),
                        s.action, s.id});
      }
      teams.push_back(std::move(team));
    }
    teams_.push_back(std::move(teams));
  };
  for (const Level& l : frozen) add_level(l);
  if (!current.hosts.empty()) add_level(current);
  if (levels() > kMaxLevels)
    throw std::invalid_argument("hierarchy deeper than " + std::to_string(kMaxLevels) + " levels");
}

Decision PolicyGraph::decide(int level, int host, const double* state) const {
  Decision d;
  d.levels = level + 1;
  // One bank for every bid of the decision: registers, then the state.
  double bank[kBankSize];
  for (int i = 0; i < shape_.state_dim; ++i) bank[shape_.registers + i] = state[i];
  for (int l = level, depth = 0; l >= 0; --l, ++depth) {
    const std::vector<Member>& team = teams_[l][host];
    double best = -std::numeric_limits<double>::infinity();
    int winner = 0;
    for (int k = 0; k < static_cast<int>(team.size()); ++k) {
      double b = execute_in({team[k].code, static_cast<size_t>(team[k].length)}, bank, shape_.registers);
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
