// sbb/selection.h: competitive fitness sharing (thesis Eq. 3.1) and breeder
// replacement (thesis 3.2): the worst hosts go, points go uniformly at random,
// symbionts no host references go.
#pragma once

#include <cstdint>
#include <vector>

#include "sbb/population.h"

namespace sbb {

// Column sums at or below this are treated as zero (the point is skipped).
inline constexpr double kShareEpsilon = 1e-12;

// Shared fitness (Eq. 3.1) of each row of `G` (hosts x points, G >= 0):
// s_i = sum_k (G[i][k] / sum_j G[j][k])^3, skipping points whose column sum
// is <= kShareEpsilon.
std::vector<double> shared_fitness(const std::vector<std::vector<double>>& G);

// The median of `values` (the mean of the middle two for an even count);
// 0 for none. A host's median G over the points, unlike its mean, is not
// dominated by the few points every host solves at once.
double median(std::vector<double> values);

// The G matrix of `level`'s hosts over `points`: every host must hold an
// outcome for every point (throws std::logic_error otherwise).
std::vector<std::vector<double>> outcome_matrix(const Level& level,
                                                const std::vector<Point>& points);

// Indices of the `count` hosts to remove: lowest shared fitness first; ties
// remove the older host (lower id) first, so new hosts can replace
// indistinguishable old ones (docs/learner.md).
std::vector<int> worst_hosts(const Level& level, const std::vector<double>& fitness, int count);

// Removes hosts at `indices` from `level`.
void remove_hosts(Level& level, std::vector<int> indices);

// Removes `count` points drawn uniformly without replacement, and their
// outcomes from every host.
void remove_points(std::vector<Point>& points, Level& level, int count, Rng& rng);

// Deletes symbionts that no host of `level` references. Returns how many.
int remove_orphans(Level& level);

}  // namespace sbb
