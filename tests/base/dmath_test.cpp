// tests/base/dmath_test.cpp: base/dmath.h's functions return the same bits
// on one lane and on four (AVX), whatever the argument, and stay within
// their stated error bounds of long-double references.
#include "base/dmath.h"

#include <gtest/gtest.h>

#include <cstring>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "base/rng.h"

namespace {

// Arguments of every kind: small and huge magnitudes of both signs, the
// special values, subnormals, near multiples of pi/2.
std::vector<double> arguments(uint64_t seed, int n) {
  sbb::Rng rng(seed, 1);
  std::vector<double> x = {0.0, -0.0, 1.0, -1.0, M_PI / 2, M_PI, 1e-310, -1e-310, 1e300, -1e300,
                           std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity(),
                           std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::max(),
                           std::numeric_limits<double>::denorm_min()};
  for (int i = 0; i < n; ++i) {
    const double e = rng.uniform(-12.0, 22.0);  // 1e-12 .. 1e22
    double v = std::pow(10.0, e) * (rng.chance(0.5) ? 1.0 : -1.0);
    x.push_back(v);
    x.push_back(std::nextafter(M_PI / 2 * std::floor(rng.uniform(0.0, 1e6)), 0.0));
  }
  while (x.size() % 8) x.push_back(0.5);
  return x;
}

uint64_t bits(double v) { return std::bit_cast<uint64_t>(v); }

// Same bits, NaNs counted equal (their payload is not a result).
void expect_same(double a, double b, double x, const char* what) {
  if (std::isnan(a) && std::isnan(b)) return;
  EXPECT_EQ(bits(a), bits(b)) << what << "(" << x << "): " << a << " against " << b;
}

TEST(Dmath, FourLanesGiveTheScalarBits) {
  if (!dmath::has_avx()) GTEST_SKIP() << "no AVX on this CPU";
  const std::vector<double> x = arguments(1, 20000);
  double out[4];
  for (size_t i = 0; i < x.size(); i += 4) {
    dmath::cos35_x4(&x[i], out);
    for (int k = 0; k < 4; ++k) expect_same(out[k], dmath::cos35(x[i + k]), x[i + k], "cos35");
    dmath::log35_x4(&x[i], out);
    for (int k = 0; k < 4; ++k) expect_same(out[k], dmath::log35(x[i + k]), x[i + k], "log35");
    dmath::exp_x4(&x[i], out);
    for (int k = 0; k < 4; ++k) expect_same(out[k], dmath::exp(x[i + k]), x[i + k], "exp");
    double sines[4], cosines[4];
    dmath::sincos35_x4(&x[i], sines, cosines);
    dmath::atan2_35_x4(&x[i], &x[x.size() - i - 4], out);
    for (int k = 0; k < 4; ++k) {
      const dmath::SinCos2 t = dmath::sincos35(x[i + k], 0.25);
      expect_same(sines[k], t.sin_a, x[i + k], "sincos35 sin");
      expect_same(cosines[k], t.cos_a, x[i + k], "sincos35 cos");
      expect_same(out[k], dmath::atan2_35(x[i + k], x[x.size() - i - 4 + k]), x[i + k], "atan2_35");
    }
  }
}

TEST(Dmath, EightLanesGiveTheScalarBits) {
  if (!dmath::has_avx512()) GTEST_SKIP() << "no AVX-512 on this CPU";
  const std::vector<double> x = arguments(2, 20000);
  double out[8];
  for (size_t i = 0; i < x.size(); i += 8) {
    dmath::cos35_x8(&x[i], out);
    for (int k = 0; k < 8; ++k) expect_same(out[k], dmath::cos35(x[i + k]), x[i + k], "cos35");
    dmath::log35_x8(&x[i], out);
    for (int k = 0; k < 8; ++k) expect_same(out[k], dmath::log35(x[i + k]), x[i + k], "log35");
    dmath::exp_x8(&x[i], out);
    for (int k = 0; k < 8; ++k) expect_same(out[k], dmath::exp(x[i + k]), x[i + k], "exp");
    double sines[8], cosines[8];
    dmath::sincos35_x8(&x[i], sines, cosines);
    dmath::atan2_35_x8(&x[i], &x[x.size() - i - 8], out);
    for (int k = 0; k < 8; ++k) {
      const dmath::SinCos2 t = dmath::sincos35(x[i + k], 0.25);
      expect_same(sines[k], t.sin_a, x[i + k], "sincos35 sin");
      expect_same(cosines[k], t.cos_a, x[i + k], "sincos35 cos");
      expect_same(out[k], dmath::atan2_35(x[i + k], x[x.size() - i - 8 + k]), x[i + k], "atan2_35");
    }
  }
}

// The truck plant's many-episode forms: every count (so every tail of a
// vector call), each value the one-value call's bits.
TEST(Dmath, ManyValuesGiveTheOneValueBits) {
  const std::vector<double> x = arguments(3, 4000);
  const std::vector<double> y = arguments(4, 4000);
  std::vector<double> s(40), c(40), a(40);
  for (size_t start = 0; start + 40 < x.size(); start += 40) {
    const int n = 1 + static_cast<int>(start / 40 % 39);
    dmath::sincos35_n(&x[start], n, s.data(), c.data());
    dmath::atan2_35_n(&y[start], &x[start], n, a.data());
    for (int i = 0; i < n; ++i) {
      const double v = x[start + static_cast<size_t>(i)], w = y[start + static_cast<size_t>(i)];
      const dmath::SinCos2 t = dmath::sincos35(v, 0.25);
      expect_same(s[static_cast<size_t>(i)], t.sin_a, v, "sincos35_n sin");
      expect_same(c[static_cast<size_t>(i)], t.cos_a, v, "sincos35_n cos");
      expect_same(a[static_cast<size_t>(i)], dmath::atan2_35(w, v), v, "atan2_35_n");
    }
  }
}

// The error of `got` against the reference `ref`, in units of the last
// place of the double nearest ref.
double ulps(double got, long double ref) {
  const double r = static_cast<double>(ref);
  if (got == r) return 0.0;
  const double ulp = std::fabs(std::nextafter(r, std::numeric_limits<double>::infinity()) - r);
  const double u = ulp > 0 ? ulp : std::numeric_limits<double>::denorm_min();
  return static_cast<double>(std::fabs(static_cast<long double>(got) - ref) / u);
}

template <class F, class R>
double worst(const std::vector<double>& xs, F f, R ref) {
  double w = 0.0;
  for (double x : xs) {
    const long double r = ref(static_cast<long double>(x));
    if (!std::isfinite(static_cast<double>(r)) || !std::isfinite(x)) continue;
    w = std::max(w, ulps(f(x), r));
  }
  return w;
}

// The 2-lane sincos35: each lane's bits are a 1-lane call's on that angle
// (the other lane does not matter), and the atan2s within their bounds.
TEST(Dmath, TwoAnglesAtOnceGiveEachAnglesBits) {
  const std::vector<double> x = arguments(4, 5000);
  for (size_t i = 0; i + 1 < x.size(); ++i) {
    const dmath::SinCos2 both = dmath::sincos35(x[i], x[i + 1]);
    const dmath::SinCos2 first = dmath::sincos35(x[i], 0.0);
    const dmath::SinCos2 second = dmath::sincos35(1.0, x[i + 1]);
    expect_same(both.sin_a, first.sin_a, x[i], "sin a");
    expect_same(both.cos_a, first.cos_a, x[i], "cos a");
    expect_same(both.sin_b, second.sin_b, x[i + 1], "sin b");
    expect_same(both.cos_b, second.cos_b, x[i + 1], "cos b");
  }
}

TEST(Dmath, ErrorsWithinTheStatedBounds) {
  std::vector<double> xs = arguments(2, 20000);
  std::vector<double> small;  // |x| < 1e4: where the plants and most bids live
  sbb::Rng rng(3, 1);
  for (int i = 0; i < 20000; ++i) small.push_back(rng.uniform(-1e4, 1e4));
  std::vector<double> positive, exps;
  for (double x : xs) {
    if (x > 0) positive.push_back(x);
    if (std::fabs(x) < 700) exps.push_back(x);
  }
  for (int i = 0; i < 20000; ++i) exps.push_back(rng.uniform(-745.0, 709.0));
  for (const auto* set : {&xs, &small}) {
    EXPECT_LE(worst(*set, dmath::cos35, [](long double v) { return cosl(v); }), 3.5);
    EXPECT_LE(worst(*set, dmath::cos, [](long double v) { return cosl(v); }), 1.0);
    EXPECT_LE(worst(*set, dmath::sin, [](long double v) { return sinl(v); }), 1.0);
    EXPECT_LE(worst(*set, dmath::atan, [](long double v) { return atanl(v); }), 1.0);
  }
  EXPECT_LE(worst(positive, dmath::log35, [](long double v) { return logl(v); }), 3.5);
  EXPECT_LE(worst(positive, dmath::log, [](long double v) { return logl(v); }), 1.0);
  EXPECT_LE(worst(exps, dmath::exp, [](long double v) { return expl(v); }), 1.0);
  double w = 0.0;
  for (size_t i = 0; i + 1 < small.size(); i += 2)
    w = std::max(w, ulps(dmath::atan2(small[i], small[i + 1]),
                         atan2l(small[i], small[i + 1])));
  EXPECT_LE(w, 1.0);
  double w35 = 0.0, ws = 0.0;
  for (size_t i = 0; i + 1 < small.size(); i += 2) {
    w35 = std::max(w35, ulps(dmath::atan2_35(small[i], small[i + 1]),
                             atan2l(small[i], small[i + 1])));
    const dmath::SinCos2 t = dmath::sincos35(small[i], small[i + 1]);
    ws = std::max({ws, ulps(t.sin_a, sinl(small[i])), ulps(t.cos_a, cosl(small[i])),
                   ulps(t.sin_b, sinl(small[i + 1])), ulps(t.cos_b, cosl(small[i + 1]))});
  }
  EXPECT_LE(w35, 3.5);
  EXPECT_LE(ws, 3.5);
}

TEST(Dmath, SpecialValuesAsC99Says) {
  EXPECT_EQ(dmath::cos35(0.0), 1.0);
  EXPECT_TRUE(std::isnan(dmath::cos35(std::numeric_limits<double>::infinity())));
  EXPECT_EQ(dmath::log35(0.0), -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(dmath::log35(-1.0)));
  EXPECT_EQ(dmath::log35(1.0), 0.0);
  EXPECT_EQ(dmath::exp(0.0), 1.0);
  EXPECT_EQ(dmath::exp(-1000.0), 0.0);
  EXPECT_EQ(dmath::exp(1000.0), std::numeric_limits<double>::infinity());
  EXPECT_EQ(dmath::atan2(0.0, -1.0), M_PI);
  EXPECT_EQ(dmath::name(), "sleef-cinz-" + std::string(dmath::sleef_version()));
  EXPECT_EQ(dmath::sleef_version().substr(0, 2), "3.");
}

// The 8-lane log's masked constant is found in SLEEF 3.5.1's code (the
// version Debian ships): the double that instruction broadcasts, 1024 ln 2
// (read from that address; a wrong decode lands elsewhere).
TEST(Dmath, TheEightLaneLogsMaskedConstantIsFound) {
  if (!dmath::has_avx512()) GTEST_SKIP() << "no AVX-512F";
  const void* c = dmath::log35_avx512_masked_constant();
  if (dmath::sleef_version() != "3.5.1") GTEST_SKIP() << "pattern known for SLEEF 3.5.1 only";
  ASSERT_NE(c, nullptr);
  double v;
  std::memcpy(&v, c, sizeof v);
  EXPECT_EQ(std::bit_cast<uint64_t>(v), std::bit_cast<uint64_t>(0x1.62e42fefa39efp+9)) << v;
  EXPECT_EQ(c, dmath::log35_avx512_masked_constant());                // found once
}

}  // namespace
