// tests/base/rng_test.cpp: the PCG32 generator against the reference
// implementation's published output, and the derived draws.
#include "base/rng.h"

#include <gtest/gtest.h>

#include <vector>

namespace sbb {
namespace {

TEST(Rng, MatchesPcg32ReferenceSequence) {
  // pcg32-demo of the PCG reference C code: pcg32_srandom_r(42, 54).
  Rng rng(42u, 54u);
  const uint32_t expected[] = {0xa15c02b7, 0x7b47f409, 0xba1d3330,
                               0x83d2f293, 0xbfa4784b, 0xcbed606e};
  for (uint32_t e : expected) EXPECT_EQ(rng.next_u32(), e);
}

TEST(Rng, BelowStaysInRangeAndCoversIt) {
  Rng rng(7, 1);
  std::vector<int> counts(10, 0);
  for (int i = 0; i < 100000; ++i) {
    uint32_t v = rng.below(10);
    ASSERT_LT(v, 10u);
    counts[v]++;
  }
  for (int c : counts) EXPECT_NEAR(c, 10000, 500);  // ~5 sigma
}

TEST(Rng, UniformIsInUnitIntervalWithMeanOneHalf) {
  Rng rng(9, 3);
  double sum = 0;
  for (int i = 0; i < 100000; ++i) {
    double u = rng.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / 100000, 0.5, 0.005);
}

TEST(Rng, RestoreResumesTheSequence) {
  Rng a(123, 4);
  for (int i = 0; i < 17; ++i) a.next_u32();
  Rng b;
  b.restore(a.state(), a.increment());
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a.next_u32(), b.next_u32());
}

TEST(Rng, StreamsAndDerivedSeedsDiffer) {
  Rng a(1, 1), b(1, 2), c(derive_seed(1, 1), 1);
  EXPECT_NE(a.next_u32(), b.next_u32());
  EXPECT_NE(Rng(1, 1).next_u32(), c.next_u32());
  EXPECT_NE(derive_seed(5, 1), derive_seed(5, 2));
}

TEST(Rng, BetweenIsInclusive) {
  Rng rng(3, 3);
  bool lo = false, hi = false;
  for (int i = 0; i < 1000; ++i) {
    int v = rng.between(2, 4);
    ASSERT_GE(v, 2);
    ASSERT_LE(v, 4);
    lo |= v == 2;
    hi |= v == 4;
  }
  EXPECT_TRUE(lo && hi);
}

}  // namespace
}  // namespace sbb
