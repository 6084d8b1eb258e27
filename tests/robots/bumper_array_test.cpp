// Bumper panels: which panels a wall presses, dead panels, press/release events.
#include <gtest/gtest.h>

#include <set>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::radians;
using testing::world_file;

// Holds (v, w) for `seconds`, collecting every panel pressed at some point.
std::set<int> panels_pressed_while_driving(Simulation& sim, double v, double w, double seconds) {
  std::set<int> pressed;
  cera::MotorCommand command;
  command.v = v;
  command.w = w;
  sim.set_motor_command(command);
  const auto steps = static_cast<int>(seconds / sim.timestep());
  for (int i = 0; i < steps; ++i) {
    sim.step();
    for (int p = 0; p < 10; ++p) {
      if (sim.bumper_pressed()[p]) pressed.insert(p);
    }
  }
  return pressed;
}

TEST(BumperArray, DrivingStraightIntoAWallPressesTheCentreFrontPanels) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{2.0, 0.0, 0.0});  // 0.8 m from the east wall, facing it
  const std::set<int> pressed = panels_pressed_while_driving(sim, 0.3, 0.0, 4.0);
  EXPECT_EQ(pressed, (std::set<int>{1, 2, 3}));  // -19, 0 and 19 degrees; not the corners, not the rear
  EXPECT_GT(sim.ground_truth_pose().x, 2.7);     // it reached the wall
}

TEST(BumperArray, ReversingIntoAWallPressesTheCentreRearPanels) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{-2.0, 0.0, 0.0});  // the west wall behind it
  const std::set<int> pressed = panels_pressed_while_driving(sim, -0.3, 0.0, 4.0);
  EXPECT_EQ(pressed, (std::set<int>{6, 7, 8}));  // 161, 180 and 199 degrees
}

TEST(BumperArray, AWallOnTheRightPressesTheRightPanels) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{2.0, 0.0, radians(45.0)});  // the east wall is 45 degrees to its right
  const std::set<int> pressed = panels_pressed_while_driving(sim, 0.3, 0.0, 5.0);
  ASSERT_FALSE(pressed.empty());
  EXPECT_TRUE(pressed.count(0) || pressed.count(1));
  EXPECT_FALSE(pressed.count(3) || pressed.count(4));
}

TEST(BumperArray, ADeadPanelIsNeverPressed) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  NoiseConfig noise;
  noise.bumper.dead_panels = {2};
  Simulation sim(world, Pose2D{2.0, 0.0, 0.0}, {}, noise);
  const std::set<int> pressed = panels_pressed_while_driving(sim, 0.3, 0.0, 4.0);
  EXPECT_EQ(pressed, (std::set<int>{1, 3}));
}

TEST(BumperArray, PressAndReleaseBecomeEventsInTimeOrder) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{2.3, 0.0, 0.0});
  panels_pressed_while_driving(sim, 0.3, 0.0, 2.5);
  panels_pressed_while_driving(sim, -0.3, 0.0, 1.0);
  const auto events = sim.take_bumper_events();
  ASSERT_FALSE(events.empty());
  std::set<int> pressed_once, released;
  TimeMs last = 0;
  for (const auto& e : events) {
    EXPECT_GE(e.time_ms, last);
    last = e.time_ms;
    (e.pressed ? pressed_once : released).insert(e.panel);
  }
  EXPECT_TRUE(pressed_once.count(2));
  EXPECT_TRUE(released.count(2));
  for (bool p : sim.bumper_pressed()) EXPECT_FALSE(p);  // backed away: all released
  EXPECT_TRUE(sim.take_bumper_events().empty());          // taken
}

TEST(BumperArray, PressThresholdComesFromTheConfig) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  RobotConfig config;
  config.bumper.press_threshold_n = 1e6;
  Simulation sim(world, Pose2D{2.0, 0.0, 0.0}, config);
  EXPECT_TRUE(panels_pressed_while_driving(sim, 0.3, 0.0, 4.0).empty());
}

TEST(BumperArray, BadDeadPanelIndexIsRejected) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  NoiseConfig noise;
  noise.bumper.dead_panels = {10};
  try {
    Simulation sim(world, Pose2D{}, {}, noise);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("BumperNoise.dead_panels"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace robots
