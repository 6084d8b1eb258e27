// Odometry: wheel encoder increments integrated with differential-drive kinematics, anchored
// at the start pose.
#include <gtest/gtest.h>

#include <cmath>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::degrees;
using testing::drive;
using testing::radians;
using testing::world_file;

// Ground truth in the odometry frame (the start pose's frame).
Pose2D relative_to_start(const Simulation& sim) {
  const Pose2D s = sim.start_pose(), p = sim.ground_truth_pose();
  const double c = std::cos(s.theta), sn = std::sin(s.theta);
  const double dx = p.x - s.x, dy = p.y - s.y;
  return Pose2D{c * dx + sn * dy, -sn * dx + c * dy, testing::wrap(p.theta - s.theta)};
}

TEST(Odometry, IsAnchoredAtTheStartPose) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{1.0, 0.5, radians(40.0)});
  sim.step();
  const cera::Odometry& o = sim.odometry();
  EXPECT_EQ(o.time_ms, 0);
  EXPECT_EQ(o.x, 0.0);
  EXPECT_EQ(o.y, 0.0);
  EXPECT_EQ(o.theta, 0.0);
}

TEST(Odometry, TracksGroundTruthWithoutNoise) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{-1.5, -1.0, radians(20.0)});
  // straight, turn in place, arc, reverse
  const struct { double v, w, seconds; } legs[] = {{0.4, 0.0, 2.5}, {0.0, 1.5, 1.0}, {0.3, 0.6, 3.0},
                                                   {-0.3, 0.0, 1.5}, {0.0, 0.0, 0.5}};
  for (const auto& leg : legs) {
    drive(sim, leg.v, leg.w, leg.seconds);
    const Pose2D truth = relative_to_start(sim);
    const cera::Odometry& o = sim.odometry();
    EXPECT_NEAR(o.x, truth.x, 0.02);
    EXPECT_NEAR(o.y, truth.y, 0.02);
    EXPECT_NEAR(degrees(testing::wrap(o.theta - truth.theta)), 0.0, 1.0);
  }
  EXPECT_GT(std::hypot(sim.odometry().x, sim.odometry().y), 1.0);  // it went somewhere
}

TEST(Odometry, ReportsSpeedsAndEncoderAngles) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{-1.0, 0.0, 0.0});
  drive(sim, 0.4, 0.0, 2.0);
  const cera::Odometry& o = sim.odometry();
  EXPECT_NEAR(o.v, 0.4, 0.01);
  EXPECT_NEAR(o.w, 0.0, 0.01);
  // encoders: the distance rolled over the wheel radius
  EXPECT_NEAR(o.left_wheel_rad, o.x / 0.0975, 0.01);
  EXPECT_NEAR(o.right_wheel_rad, o.x / 0.0975, 0.01);
  EXPECT_EQ(o.time_ms, sim.time_ms() - 2);  // read at the start of the last step
}

}  // namespace
}  // namespace robots
