// sbb/selection.cpp: fitness sharing and breeder replacement.
#include "sbb/selection.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace sbb {

double median(std::vector<double> values) {
  const size_t n = values.size();
  if (n == 0) return 0;
  std::sort(values.begin(), values.end());
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

std::vector<double> shared_fitness(const std::vector<std::vector<double>>& G) {
  std::vector<double> s(G.size(), 0.0);
  if (G.empty()) return s;
  const size_t points = G[0].size();
  for (size_t k = 0; k < points; ++k) {
    double column = 0.0;
    for (const auto& row : G) column += row[k];
    if (column <= kShareEpsilon) continue;
    for (size_t i = 0; i < G.size(); ++i) {
      double r = G[i][k] / column;
      s[i] += r * r * r;
    }
  }
  return s;
}

std::vector<std::vector<double>> outcome_matrix(const Level& level,
                                                const std::vector<Point>& points) {
  std::vector<std::vector<double>> G;
  G.reserve(level.hosts.size());
  for (const Host& h : level.hosts) {
    if (h.outcomes.size() != points.size())
      throw std::logic_error("host " + std::to_string(h.id) + " has " +
                             std::to_string(h.outcomes.size()) + " outcomes for " +
                             std::to_string(points.size()) + " points");
    std::vector<double> row(points.size());
    for (size_t k = 0; k < points.size(); ++k) {
      if (h.outcomes[k].point_id != points[k].id)
        throw std::logic_error("host " + std::to_string(h.id) + ": outcome order mismatch");
      row[k] = h.outcomes[k].outcome.G;
    }
    G.push_back(std::move(row));
  }
  return G;
}

std::vector<int> worst_hosts(const Level& level, const std::vector<double>& fitness, int count) {
  std::vector<int> order(level.hosts.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    if (fitness[a] != fitness[b]) return fitness[a] < fitness[b];
    return level.hosts[a].id < level.hosts[b].id;
  });
  order.resize(static_cast<size_t>(std::min<int>(count, static_cast<int>(order.size()))));
  return order;
}

void remove_hosts(Level& level, std::vector<int> indices) {
  std::sort(indices.begin(), indices.end());
  for (size_t k = indices.size(); k-- > 0;)
    level.hosts.erase(level.hosts.begin() + indices[k]);
}

void remove_points(std::vector<Point>& points, Level& level, int count, Rng& rng) {
  std::vector<int64_t> removed;
  for (int i = 0; i < count && !points.empty(); ++i) {
    uint32_t k = rng.below(static_cast<uint32_t>(points.size()));
    removed.push_back(points[k].id);
    points.erase(points.begin() + k);
  }
  std::sort(removed.begin(), removed.end());
  for (Host& h : level.hosts) {
    std::erase_if(h.outcomes, [&](const PointOutcome& o) {
      return std::binary_search(removed.begin(), removed.end(), o.point_id);
    });
  }
}

int remove_orphans(Level& level) {
  std::vector<int64_t> used;
  for (const Host& h : level.hosts) used.insert(used.end(), h.members.begin(), h.members.end());
  std::sort(used.begin(), used.end());
  size_t before = level.symbionts.size();
  std::erase_if(level.symbionts, [&](const Symbiont& s) {
    return !std::binary_search(used.begin(), used.end(), s.id);
  });
  return static_cast<int>(before - level.symbionts.size());
}

}  // namespace sbb
