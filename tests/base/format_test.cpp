// tests/base/format_test.cpp: the one number formatter reads back exactly and
// is the shortest text that does.
#include "base/format.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

#include "base/rng.h"

namespace sbb {
namespace {

TEST(Format, ShortestForms) {
  EXPECT_EQ(format_number(1e-6), "1e-06");
  EXPECT_EQ(format_number(0.1), "0.1");
  EXPECT_EQ(format_number(180), "180");
  EXPECT_EQ(format_number(-14), "-14");
  EXPECT_EQ(format_number(0.3), "0.3");
  EXPECT_EQ(format_number(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(format_number(std::numeric_limits<double>::infinity()), "inf");
}

TEST(Format, ReadsBackExactlyOnRandomDoubles) {
  Rng rng(42, 1);
  for (int i = 0; i < 20000; ++i) {
    // Random bit patterns cover every exponent; skip NaNs.
    uint64_t bits = rng.next_u64();
    double v;
    std::memcpy(&v, &bits, sizeof v);
    if (std::isnan(v)) continue;
    const std::string s = format_number(v);
    EXPECT_EQ(std::strtod(s.c_str(), nullptr), v) << s;
    // No %.*g form that reads back is shorter (the shortest-form promise).
    char buf[40];
    for (int p = 1; p <= 17; ++p) {
      std::snprintf(buf, sizeof buf, "%.*g", p, v);
      if (std::strtod(buf, nullptr) == v) break;
    }
    EXPECT_LE(s.size(), std::strlen(buf)) << s << " vs " << buf;
  }
}

}  // namespace
}  // namespace sbb
