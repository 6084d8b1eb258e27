// Surface normals at ray hits, seen through the sonar's specular-loss model: a ray meeting a
// surface more than 22.5 degrees from its normal returns nothing. One world per geom type.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::inline_world;
using testing::no_echo;
using testing::radians;

constexpr int forward_sonar = 3;  // at (0.166, 0.027), heading 10 degrees

// The robot at the origin turned so that the forward sonar looks along +x; returns where the
// sonar sits in the world.
Pose2D robot_pose() { return Pose2D{0.0, 0.0, radians(-10.0)}; }
std::pair<double, double> sonar_position() {
  const double c = std::cos(radians(-10.0)), s = std::sin(radians(-10.0));
  return {0.166 * c - 0.027 * s, 0.166 * s + 0.027 * c};
}

std::string fmt(const char* format, double a, double b, double c) {
  char text[256];
  std::snprintf(text, sizeof text, format, a, b, c);
  return text;
}

// The forward sonar's reading in a world holding only `geom`, with or without specular loss.
double reading(const std::string& geom, bool specular_loss) {
  const World world = inline_world(geom, "specular");
  RobotConfig config;
  config.sonar.specular_loss = specular_loss;
  Simulation sim(world, robot_pose(), config);
  sim.step();  // the scan at t = 0
  return sim.sonar_scan().range_m[forward_sonar];
}

// A box whose near face is 1 m ahead of the sonar, turned by `yaw_deg`.
std::string box(double yaw_deg) {
  const auto [sx, sy] = sonar_position();
  return fmt("<geom class=\"wall\" type=\"box\" pos=\"%f %f 0.25\" size=\"0.05 0.6 0.25\" euler=\"0 0 %f\"/>",
             sx + 1.05, sy, yaw_deg);
}

TEST(SurfaceNormal, BoxFaceSquareToTheSonarEchoes) {
  EXPECT_NEAR(reading(box(0), true), 1.0, 0.02);
}

TEST(SurfaceNormal, BoxFaceAt45DegreesIsLostOnlyWithSpecularLoss) {
  EXPECT_EQ(reading(box(45), true), no_echo);
  EXPECT_LT(reading(box(45), false), 1.2);
}

TEST(SurfaceNormal, BoxFaceAt30DegreesEchoesFromTheRaysNearItsNormal) {
  // rays at +7.5 and +15 degrees meet the face 22.5 and 15 degrees from its normal
  EXPECT_LT(reading(box(30), true), 1.3);

}

TEST(SurfaceNormal, CylinderSideFacesEveryRayThatHitsItsMiddle) {
  const auto [sx, sy] = sonar_position();
  const std::string pillar =
      fmt("<geom class=\"wall\" type=\"cylinder\" pos=\"%f %f 0.5\" size=\"%f 0.5\"/>", sx + 1.3, sy, 0.3);
  EXPECT_NEAR(reading(pillar, true), 1.0, 0.02);
}

TEST(SurfaceNormal, CylinderGrazedAtItsEdgeIsLost) {
  // only the +15-degree ray meets the pillar, 0.95 radii off its centre (72 degrees incidence)
  const auto [sx, sy] = sonar_position();
  const double reach = 1.2, r = 0.2, aside = std::asin(0.95 * r / reach);
  const double a = radians(15.0) + aside;
  const std::string pillar = fmt("<geom class=\"wall\" type=\"cylinder\" pos=\"%f %f 0.5\" size=\"0.2 0.5\"/>",
                                 sx + reach * std::cos(a), sy + reach * std::sin(a), 0);
  EXPECT_EQ(reading(pillar, true), no_echo);
  EXPECT_LT(reading(pillar, false), 1.2);
}

TEST(SurfaceNormal, CylinderCapFacingTheSonarEchoes) {
  // a drum lying on its side, its flat end 1 m ahead; the rays meet the cap off its centre
  const auto [sx, sy] = sonar_position();
  const std::string drum =
      fmt("<geom class=\"wall\" type=\"cylinder\" pos=\"%f %f 0.3\" size=\"0.3 0.3\" zaxis=\"1 0 0\"/>",
          sx + 1.3, sy, 0);
  EXPECT_NEAR(reading(drum, true), 1.0, 0.02);
}

TEST(SurfaceNormal, PlaneWallFacesUsAlongItsZAxis) {
  const auto [sx, sy] = sonar_position();
  const std::string square = fmt(
      "<geom group=\"1\" contype=\"0\" conaffinity=\"0\" type=\"plane\" pos=\"%f %f 0.5\" size=\"2 2 0.1\" "
      "zaxis=\"-1 0 0\"/>", sx + 1.0, sy, 0);
  EXPECT_NEAR(reading(square, true), 1.0, 0.02);
  const std::string slanted = fmt(
      "<geom group=\"1\" contype=\"0\" conaffinity=\"0\" type=\"plane\" pos=\"%f %f 0.5\" size=\"2 2 0.1\" "
      "zaxis=\"-0.7071 -0.7071 0\"/>", sx + 1.0, sy, 0);
  EXPECT_EQ(reading(slanted, true), no_echo);
  EXPECT_LT(reading(slanted, false), 1.2);
}

TEST(SurfaceNormal, SpecularLossThresholdFollowsTheConfig) {
  // at 30 degrees the face still echoes through the rays near its normal; with a 10-degree
  // threshold none of the rays (15 degrees at best) qualifies
  const World world = inline_world(box(30), "threshold");
  RobotConfig config;
  config.sonar.specular_loss = true;
  config.sonar.max_incidence_deg = 10.0;
  Simulation sim(world, robot_pose(), config);
  sim.step();
  EXPECT_EQ(sim.sonar_scan().range_m[forward_sonar], no_echo);
}

}  // namespace
}  // namespace robots
