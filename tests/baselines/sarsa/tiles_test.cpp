// tests/baselines/sarsa/tiles_test.cpp: tile coordinates against a
// hand-worked case of tiles3's semantics, and the hashed indices.
#include "baselines/sarsa/tiles.h"

#include <gtest/gtest.h>

#include <array>
#include <set>
#include <vector>

namespace baselines::sarsa {
namespace {

TileCodingSpec two_dims() {
  TileCodingSpec s;
  s.tilings = 4;
  s.tiles = {10, 10};
  s.lo = {0.0, 0.0};
  s.hi = {1.0, 1.0};
  s.memory = 4096;
  return s;
}

// s = (0.13, 0.26) with 10 tiles on [0, 1]: f = (1.3, 2.6), q = floor(4 f) =
// (5, 10). Tiling t displaces dimension 0 by t and dimension 1 by 3 t:
//   t = 0: (0, 5 // 4, 10 // 4)             = (0, 1, 2)
//   t = 1: (1, 6 // 4, 13 // 4)             = (1, 1, 3)
//   t = 2: (2, 7 // 4, 16 // 4)             = (2, 1, 4)
//   t = 3: (3, 8 // 4, 19 // 4)             = (3, 2, 4)
TEST(TileCoder, HandWorkedCoordinates) {
  TileCoder c(two_dims());
  const double s[2] = {0.13, 0.26};
  const int64_t want[4][3] = {{0, 1, 2}, {1, 1, 3}, {2, 1, 4}, {3, 2, 4}};
  std::array<int64_t, 3> got{};
  for (int t = 0; t < 4; ++t) {
    c.coordinates(s, t, got);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(got[static_cast<size_t>(j)], want[t][j]) << t << " " << j;
  }
}

// Below the range floor division rounds down: f = -0.3, q = floor(-1.2) =
// -2: tilings 0..3 give -2 // 4 = -1, -1 // 4 = -1, 0 // 4 = 0, 1 // 4 = 0.
TEST(TileCoder, NegativeCoordinatesFloor) {
  TileCoder c(two_dims());
  const double s[2] = {-0.03, 0.0};
  const int64_t want[4] = {-1, -1, 0, 0};
  std::array<int64_t, 3> got{};
  for (int t = 0; t < 4; ++t) {
    c.coordinates(s, t, got);
    EXPECT_EQ(got[1], want[t]) << t;
  }
}

// Indices: in range, equal for states in the same tiles, and a state whose
// every coordinate differs gets other indices (no collisions here).
TEST(TileCoder, IndicesFollowCoordinates) {
  TileCoder c(two_dims());
  std::vector<int32_t> a(4), b(4), d(4);
  const double s1[2] = {0.13, 0.26}, s2[2] = {0.1301, 0.2601}, s3[2] = {0.73, 0.86};
  c.indices(s1, a);
  c.indices(s2, b);
  c.indices(s3, d);
  EXPECT_EQ(a, b);
  std::set<int32_t> seen(a.begin(), a.end());
  for (int32_t i : a) EXPECT_TRUE(i >= 0 && i < 4096);
  for (int32_t i : d) EXPECT_FALSE(seen.count(i)) << i;
  // The index is the hash of the coordinates.
  std::array<int64_t, 3> coords{};
  c.coordinates(s1, 2, coords);
  EXPECT_EQ(a[2], c.hash(coords));
}

TEST(TileCoder, RejectsBadSpecs) {
  TileCodingSpec s = two_dims();
  s.hi = {1.0};
  EXPECT_THROW(TileCoder{s}, std::invalid_argument);
  s = two_dims();
  s.tilings = 0;
  EXPECT_THROW(TileCoder{s}, std::invalid_argument);
  s = two_dims();
  s.lo = {1.0, 0.0};
  EXPECT_THROW(TileCoder{s}, std::invalid_argument);
}

}  // namespace
}  // namespace baselines::sarsa
