// The motor service: (v, w) to wheel speeds, clipped to the limits.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::world_file;

constexpr double radius = 0.0975, half_track = 0.165, top_wheel_speed = 12.31;

WheelCommand applied(double v, double w, RobotConfig config = {}) {
  static const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{}, config);
  cera::MotorCommand command;
  command.v = v;
  command.w = w;
  sim.set_motor_command(command);
  sim.step();
  return sim.wheel_command();
}

TEST(Motor, ForwardSpeedTurnsBothWheelsAtVOverR) {
  const WheelCommand c = applied(0.6, 0.0);
  EXPECT_NEAR(c.left_rad_s, 0.6 / radius, 1e-9);
  EXPECT_NEAR(c.right_rad_s, 0.6 / radius, 1e-9);
  EXPECT_NEAR(c.v, 0.6, 1e-12);
}

TEST(Motor, TurnRateTurnsTheWheelsOppositely) {
  const WheelCommand c = applied(0.0, 1.0);
  EXPECT_NEAR(c.left_rad_s, -half_track / radius, 1e-9);
  EXPECT_NEAR(c.right_rad_s, half_track / radius, 1e-9);
}

TEST(Motor, SpeedAndTurnRateAreClippedToTheLimits) {
  EXPECT_NEAR(applied(5.0, 0.0).v, 1.2, 1e-12);
  EXPECT_NEAR(applied(-5.0, 0.0).v, -1.2, 1e-12);
  EXPECT_NEAR(applied(0.0, 10.0).w, 5.2, 1e-12);
  RobotConfig slow;
  slow.motor.max_speed = 0.5;
  slow.motor.max_turn_rate = 1.0;
  EXPECT_NEAR(applied(1.0, 0.0, slow).v, 0.5, 1e-12);
  EXPECT_NEAR(applied(0.0, -3.0, slow).w, -1.0, 1e-12);
}

TEST(Motor, AWheelOverItsTopSpeedScalesBothAndKeepsTheCurvature) {
  const WheelCommand c = applied(1.2, 5.2);
  EXPECT_NEAR(std::max(std::abs(c.left_rad_s), std::abs(c.right_rad_s)), top_wheel_speed, 1e-6);
  EXPECT_NEAR(c.w / c.v, 5.2 / 1.2, 1e-9);
  EXPECT_LT(c.v, 1.2);
}

TEST(Motor, NonFiniteCommandsStopTheRobot) {
  const WheelCommand c = applied(std::nan(""), INFINITY);
  EXPECT_EQ(c.left_rad_s, 0.0);
  EXPECT_EQ(c.right_rad_s, 0.0);
}

TEST(Motor, TheWheelsReachTheCommandedSpeed) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{});
  testing::drive(sim, 0.5, 0.3, 1.0);
  const mjModel* m = sim.model();
  const double left = sim.data()->qvel[m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "left_wheel")]];
  const double right = sim.data()->qvel[m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, "right_wheel")]];
  EXPECT_NEAR(left, sim.wheel_command().left_rad_s, 0.02 * std::abs(sim.wheel_command().left_rad_s));
  EXPECT_NEAR(right, sim.wheel_command().right_rad_s, 0.02 * std::abs(sim.wheel_command().right_rad_s));
}

TEST(Motor, BadLimitsAreRejected) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  RobotConfig config;
  config.motor.max_speed = 0.0;
  EXPECT_THROW(Simulation(world, Pose2D{}, config), std::invalid_argument);
}

}  // namespace
}  // namespace robots
