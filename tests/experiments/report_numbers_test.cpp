// significant4 (report_data.hpp) against its definition, "%.4g" read back by strtod, bit for bit.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include "report_data.hpp"

namespace experiments::detail {
namespace {

// The same double, bit for bit; any NaN for a NaN of the same sign (strtod's "nan", "-nan").
::testing::AssertionResult same_as_text(double v) {
  const double fast = significant4(v), text = significant4_by_text(v);
  const bool same = std::isnan(text) ? std::isnan(fast) && std::signbit(fast) == std::signbit(text)
                                     : std::bit_cast<std::uint64_t>(fast) == std::bit_cast<std::uint64_t>(text);
  if (same) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "v = " << std::hexfloat << v << std::defaultfloat << " (" << v << "): "
                                       << std::hexfloat << fast << " but the text gives " << text;
}

TEST(Significant4, EdgeValuesAsTheTextReadsThem) {
  const double inf = std::numeric_limits<double>::infinity();
  for (const double v : {0.0, -0.0, inf, -inf, std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::min(), 1e-300, 1e-25, 1e-19, 1e-18,
                         1e22, 1e25, 1e26, 1e300, std::numeric_limits<double>::max()}) {
    EXPECT_TRUE(same_as_text(v));
    EXPECT_TRUE(same_as_text(-v));
  }
  EXPECT_TRUE(std::signbit(significant4(-0.0)));
}

// Exact binary halves between two 4-digit decimals: printf rounds them to even.
TEST(Significant4, TiesGoToEvenAsPrintfRounds) {
  for (const double v : {1000.5, 1001.5, 9999.5, 12.125, 12.375, 0.5, 1.0625, 100.25, 99995.0, 99985.0, 1234500.0}) {
    EXPECT_TRUE(same_as_text(v));
    EXPECT_TRUE(same_as_text(-v));
  }
  EXPECT_EQ(significant4(1000.5), 1000.0);
  EXPECT_EQ(significant4(1001.5), 1002.0);
  EXPECT_EQ(significant4(12.125), 12.12);
  EXPECT_EQ(significant4(9999.5), 10000.0);
}

// Around every power of ten the reach takes, where the number of digits before the point
// changes, and a few ulps either side of halves that are not exact.
TEST(Significant4, NearPowersOfTenAndHalves) {
  for (int p = -30; p <= 30; ++p) {
    const double ten = std::pow(10.0, p);
    for (const double base : {ten, 9.9995 * ten, 1.0005 * ten, 1.2345 * ten, 5.0005 * ten}) {
      double v = base;
      for (int i = 0; i < 4; ++i) v = std::nextafter(v, 0.0);
      for (int i = 0; i < 9; ++i, v = std::nextafter(v, std::numeric_limits<double>::infinity())) EXPECT_TRUE(same_as_text(v));
    }
  }
}

// What a report rounds: activations in [0, 1], most of them small, and values far outside.
TEST(Significant4, RandomValuesOverManyDecades) {
  std::mt19937_64 random(20261225);
  std::uniform_real_distribution<double> unit(0.0, 1.0), decades(-25.0, 25.0);
  int checked = 0;
  for (int i = 0; i < 200000; ++i) {
    const double v = i % 2 == 0 ? unit(random) : std::pow(10.0, decades(random)) * (i % 3 == 0 ? -1.0 : 1.0);
    if (!same_as_text(v)) {
      ADD_FAILURE() << same_as_text(v).message();
      if (++checked > 10) break;
    }
  }
}

}  // namespace
}  // namespace experiments::detail
