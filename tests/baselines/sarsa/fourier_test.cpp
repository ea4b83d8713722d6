// tests/baselines/sarsa/fourier_test.cpp: the Fourier basis against
// hand-computed values and against one std::cos per function.
#include "baselines/sarsa/fourier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "base/rng.h"

namespace baselines::sarsa {
namespace {

// d = 2, order 1, s = (0.25, 0.5): c in index order (0,0), (1,0), (0,1),
// (1,1) gives cos 0, cos(pi/4), cos(pi/2), cos(3 pi/4).
TEST(FourierBasis, HandComputedOrderOne) {
  FourierBasis b(2, 1);
  ASSERT_EQ(b.size(), 4);
  auto ws = b.workspace();
  std::vector<double> phi(4);
  const double s[2] = {0.25, 0.5};
  b.features(s, phi, ws);
  const double h = std::sqrt(0.5);
  EXPECT_NEAR(phi[0], 1.0, 1e-15);
  EXPECT_NEAR(phi[1], h, 1e-15);
  EXPECT_NEAR(phi[2], 0.0, 1e-15);
  EXPECT_NEAR(phi[3], -h, 1e-15);
}

// d = 3, order 2, s = (1/3, 1/6, 1/2): c = (2, 1, 1) (index 2 + 3 + 9 = 14)
// gives cos(pi (2/3 + 1/6 + 1/2)) = cos(4 pi / 3) = -1/2; c = (0, 2, 0)
// (index 6) gives cos(pi / 3) = 1/2.
TEST(FourierBasis, HandComputedOrderTwo) {
  FourierBasis b(3, 2);
  ASSERT_EQ(b.size(), 27);
  EXPECT_EQ(b.coefficient(14, 0), 2);
  EXPECT_EQ(b.coefficient(14, 1), 1);
  EXPECT_EQ(b.coefficient(14, 2), 1);
  auto ws = b.workspace();
  std::vector<double> phi(27);
  const double s[3] = {1.0 / 3.0, 1.0 / 6.0, 0.5};
  b.features(s, phi, ws);
  EXPECT_NEAR(phi[14], -0.5, 1e-14);
  EXPECT_NEAR(phi[6], 0.5, 1e-14);
}

// The thesis's basis: 625 functions; every one equals cos(pi c . s) on
// random states, and the rates are alpha / ||c||.
TEST(FourierBasis, OrderFourMatchesDirectCosines) {
  FourierBasis b(4, 4);
  ASSERT_EQ(b.size(), 625);
  auto ws = b.workspace();
  std::vector<double> phi(625);
  sbb::Rng rng(7, 7);
  for (int trial = 0; trial < 50; ++trial) {
    double s[4];
    for (double& v : s) v = rng.uniform();
    b.features(s, phi, ws);
    for (int i = 0; i < 625; ++i) ASSERT_NEAR(phi[static_cast<size_t>(i)], b.feature_direct(i, s), 1e-12) << i;
  }
  // c = (1, 2, 0, 2): index 1 + 2*5 + 0 + 2*125 = 261, ||c|| = 3.
  EXPECT_EQ(b.coefficient(261, 3), 2);
  EXPECT_DOUBLE_EQ(b.norm(261), 3.0);
  EXPECT_DOUBLE_EQ(b.rate(261, 0.003), 0.001);
  EXPECT_DOUBLE_EQ(b.rate(0, 0.003), 0.003);  // c = 0 keeps alpha
}

TEST(FourierBasis, RejectsBadShapes) {
  EXPECT_THROW(FourierBasis(0, 4), std::invalid_argument);
  EXPECT_THROW(FourierBasis(4, -1), std::invalid_argument);
  EXPECT_THROW(FourierBasis(10, 9), std::invalid_argument);
}

}  // namespace
}  // namespace baselines::sarsa
