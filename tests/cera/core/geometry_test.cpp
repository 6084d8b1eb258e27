// cera/geometry.hpp: the angle wrap and the frames points and J-indexes are in.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <type_traits>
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

namespace cera {
namespace {

// Points of different frames do not mix: no conversion, not even an explicit one, and no sum or
// difference across frames. A pose moves a point from one frame to the other.
template <class A, class B>
concept Subtractable = requires(const A& a, const B& b) { a - b; };
template <class A, class B>
concept Addable = requires(const A& a, const B& b) { a + b; };
static_assert(!std::is_convertible_v<RobotPoint, OdometryPoint>);
static_assert(!std::is_constructible_v<OdometryPoint, RobotPoint>);
static_assert(!std::is_constructible_v<RobotPoint, OdometryPoint>);
static_assert(!std::is_constructible_v<WorldPoint, OdometryPoint>);
static_assert(!std::is_assignable_v<OdometryPoint&, RobotPoint>);
static_assert(!std::is_assignable_v<OdometryPoint&, Vec2>);  // a plain vector needs an explicit frame
static_assert(!std::is_convertible_v<Vec2, OdometryPoint>);
static_assert(std::is_constructible_v<OdometryPoint, Vec2>);
static_assert(!Subtractable<RobotPoint, OdometryPoint>);
static_assert(!Addable<OdometryPoint, RobotPoint>);
static_assert(Subtractable<OdometryPoint, OdometryPoint>);  // a displacement

TEST(Frames, APoseMovesPointsBetweenTheRobotAndTheOdometryFrame) {
  const Pose2 robot{2.0, 1.0, kPi / 2};  // at (2, 1), facing +y
  const OdometryPoint ahead = robot.to_odometry(RobotPoint(1.0, 0.0));
  EXPECT_NEAR(ahead.x(), 2.0, 1e-12);
  EXPECT_NEAR(ahead.y(), 2.0, 1e-12);
  const RobotPoint back = robot.to_robot(ahead);
  EXPECT_NEAR(back.x(), 1.0, 1e-12);
  EXPECT_NEAR(back.y(), 0.0, 1e-12);
}

TEST(Frames, AJIndexSaysItsFrameAndIsReadOnlyInIt) {
  const cranium::ContextIndex odometry = index_at(OdometryPoint(1.0, 2.0));
  EXPECT_EQ(frame_of(odometry), "odometry");
  EXPECT_EQ(referent_in<OdometryFrame>(odometry), OdometryPoint(1.0, 2.0));
  EXPECT_THROW(referent_in<RobotFrame>(odometry), std::invalid_argument);
  EXPECT_THROW(referent_in<OdometryFrame>(odometry, 1), std::invalid_argument);  // one referent only
  cranium::ContextIndex untagged;
  untagged.add_referent({1.0, 2.0, 0.0});
  EXPECT_FALSE(frame_of(untagged).has_value());
  EXPECT_THROW(referent_in<OdometryFrame>(untagged), std::invalid_argument);
}

}  // namespace
}  // namespace cera
