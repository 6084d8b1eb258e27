#include "render/chase_camera.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

namespace render {
namespace {


TEST(ChaseCamera, FirstUpdateSnapsToTheRobot) {
  ChaseCamera camera;
  const CameraPose pose = camera.update(3.0, 1.5, -2.0, 0.12, 0.7);
  EXPECT_DOUBLE_EQ(pose.lookat[0], 1.5);
  EXPECT_DOUBLE_EQ(pose.lookat[1], -2.0);
  EXPECT_DOUBLE_EQ(pose.lookat[2], 0.12 + camera.options().look_height_m);
  EXPECT_NEAR(pose.azimuth_deg, 0.7 * 180.0 / std::numbers::pi, 1e-12);
}

TEST(ChaseCamera, SitsBehindAndAboveTheRobot) {
  ChaseCameraOptions options;
  options.distance_m = 3.0;
  options.elevation_deg = -30.0;
  ChaseCamera camera(options);
  const CameraPose pose = camera.update(0.0, 0.0, 0.0, 0.0, std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(pose.distance, 3.0);
  EXPECT_DOUBLE_EQ(pose.elevation_deg, -30.0);
  // MuJoCo puts a free camera at lookat - distance * (cos el cos az, cos el sin az, sin el)
  const double az = pose.azimuth_deg * std::numbers::pi / 180.0, el = pose.elevation_deg * std::numbers::pi / 180.0;
  const double eye_y = pose.lookat[1] - pose.distance * std::cos(el) * std::sin(az);
  const double eye_z = pose.lookat[2] - pose.distance * std::sin(el);
  EXPECT_LT(eye_y, -2.0);  // the robot heads +y, so the camera is on the -y side
  EXPECT_GT(eye_z, 1.0);
}

TEST(ChaseCamera, ConvergesOnAStillRobot) {
  ChaseCamera camera;
  camera.update(0.0, 0.0, 0.0, 0.0, 0.0);
  CameraPose pose;
  for (int i = 1; i <= 300; ++i) pose = camera.update(i / 30.0, 0.3, 0.2, 0.0, 1.0);
  EXPECT_NEAR(pose.lookat[0], 0.3, 1e-4);
  EXPECT_NEAR(pose.lookat[1], 0.2, 1e-4);
  EXPECT_NEAR(pose.azimuth_deg, 180.0 / std::numbers::pi, 1e-3);
}

TEST(ChaseCamera, LagsBehindAMovingRobotButSmoothly) {
  ChaseCamera camera;
  camera.update(0.0, 0.0, 0.0, 0.0, 0.0);
  const CameraPose pose = camera.update(1.0 / 30.0, 0.02, 0.0, 0.0, 0.0);
  EXPECT_GT(pose.lookat[0], 0.0);
  EXPECT_LT(pose.lookat[0], 0.02);
}

TEST(ChaseCamera, NeverTrailsTheRobotByMoreThanMaxLag) {
  ChaseCameraOptions options;
  options.max_lag_m = 0.35;
  ChaseCamera camera(options);
  camera.update(0.0, 0.0, 0.0, 0.0, 0.0);
  const CameraPose pose = camera.update(1.0 / 30.0, 10.0, -4.0, 0.0, 0.0);  // pushed far in one frame
  EXPECT_LE(std::hypot(pose.lookat[0] - 10.0, pose.lookat[1] + 4.0), 0.35 + 1e-9);
}

TEST(ChaseCamera, TurnsTheShortWayAcrossPi) {
  ChaseCamera camera;
  const double from = std::numbers::pi - 0.05, to = -std::numbers::pi + 0.05;  // 0.1 rad apart across +-pi
  camera.update(0.0, 0.0, 0.0, 0.0, from);
  const CameraPose pose = camera.update(0.1, 0.0, 0.0, 0.0, to);
  const double heading = pose.azimuth_deg * std::numbers::pi / 180.0;
  EXPECT_GT(std::abs(heading), std::numbers::pi - 0.06);  // near +-pi, never swinging through 0
}

TEST(ChaseCamera, DependsOnSimulatedTimeNotOnTheNumberOfFrames) {
  ChaseCamera every_frame, every_other_frame;
  every_frame.update(0.0, 0.0, 0.0, 0.0, 0.0);
  every_other_frame.update(0.0, 0.0, 0.0, 0.0, 0.0);
  every_frame.update(0.05, 0.2, 0.1, 0.0, 0.4);
  const CameraPose a = every_frame.update(0.10, 0.2, 0.1, 0.0, 0.4);
  const CameraPose b = every_other_frame.update(0.10, 0.2, 0.1, 0.0, 0.4);  // the frame at 0.05 dropped
  EXPECT_NEAR(a.lookat[0], b.lookat[0], 1e-12);
  EXPECT_NEAR(a.lookat[1], b.lookat[1], 1e-12);
  EXPECT_NEAR(a.azimuth_deg, b.azimuth_deg, 1e-9);
}

TEST(ChaseCamera, TimeGoingBackwardsSnapsToTheRobot) {
  ChaseCamera camera;
  camera.update(5.0, 0.0, 0.0, 0.0, 0.0);
  const CameraPose pose = camera.update(1.0, 2.0, 3.0, 0.0, 0.0);  // a new episode
  EXPECT_DOUBLE_EQ(pose.lookat[0], 2.0);
  EXPECT_DOUBLE_EQ(pose.lookat[1], 3.0);
}

TEST(ChaseCamera, RejectsBadOptions) {
  const auto rejects = [](auto change) {
    ChaseCameraOptions options;
    change(options);
    EXPECT_THROW(ChaseCamera camera(options), std::invalid_argument);
  };
  rejects([](ChaseCameraOptions& o) { o.distance_m = 0.0; });
  rejects([](ChaseCameraOptions& o) { o.position_time_constant_s = -1.0; });
  rejects([](ChaseCameraOptions& o) { o.heading_time_constant_s = 0.0; });
  rejects([](ChaseCameraOptions& o) { o.max_lag_m = -0.1; });
  rejects([](ChaseCameraOptions& o) { o.elevation_deg = -90.0; });
}

}  // namespace
}  // namespace render
