// cera/geometry.hpp: the angle wrap.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "cera/geometry.hpp"

namespace cera {
namespace {

// The definition: the IEEE remainder by 2 pi, with -pi taken to +pi.
double wrapped_by_definition(double a) {
  const double r = std::remainder(a, 2.0 * kPi);
  return r <= -kPi ? r + 2.0 * kPi : r;
}

TEST(WrapAngle, IsTheRemainderByTwoPiInMinusPiToPi) {
  std::vector<double> angles{0.0, -0.0, 1e-300, -1e-300, 1.0, -1.0, 3.0, -3.0, 4.0, -4.0, 7.0, -7.0, 1e6, -1e6, 1e17};
  for (const double edge : {kPi, -kPi, 2.0 * kPi, -2.0 * kPi, 3.0 * kPi, -3.0 * kPi}) {
    angles.push_back(edge);
    angles.push_back(std::nextafter(edge, 0.0));
    angles.push_back(std::nextafter(edge, edge * 2.0));
  }
  for (int i = -2000; i <= 2000; ++i) angles.push_back(i * 0.00713);
  for (const double a : angles) {
    const double w = wrap_angle(a);
    EXPECT_EQ(w, wrapped_by_definition(a)) << "angle " << a;
    EXPECT_EQ(std::signbit(w), std::signbit(wrapped_by_definition(a))) << "angle " << a;
    EXPECT_GT(w, -kPi) << "angle " << a;
    EXPECT_LE(w, kPi) << "angle " << a;
  }
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_EQ(wrap_angle(kPi), kPi);
}

TEST(WrapAngle, LeavesNoNumberForNanAndInfinity) {
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(wrap_angle(kInf)));
  EXPECT_TRUE(std::isnan(wrap_angle(-kInf)));
}

}  // namespace
}  // namespace cera
