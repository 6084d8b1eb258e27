// One episode's physics: driving accuracy, clean contact, obstacles, pushes, divergence.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::degrees;
using testing::drive;
using testing::radians;
using testing::world_file;

World empty_arena() { return World::from_mjcf(world_file("empty_arena")); }

TEST(Simulation, StartsAtRestAtTheStartPose) {
  const World world = empty_arena();
  Simulation sim(world, Pose2D{1.0, -0.5, radians(30.0)});
  const Pose2D p = sim.ground_truth_pose();
  EXPECT_NEAR(p.x, 1.0, 1e-12);
  EXPECT_NEAR(p.y, -0.5, 1e-12);
  EXPECT_NEAR(p.theta, radians(30.0), 1e-12);
  EXPECT_EQ(sim.time_ms(), 0);
  EXPECT_EQ(sim.timestep(), 0.002);
}

TEST(Simulation, ThreeTenthsMetrePerSecondForTwoSecondsTravelsSixTenths) {
  const World world = empty_arena();
  Simulation sim(world, Pose2D{-1.0, 0.0, 0.0});
  drive(sim, 0.3, 0.0, 2.0);
  EXPECT_NEAR(sim.ground_truth_pose().x - -1.0, 0.6, 0.6 * 0.05);  // at the 2 s mark, moving
  drive(sim, 0.0, 0.0, 1.0);
  const Pose2D p = sim.ground_truth_pose();
  EXPECT_NEAR(p.x - -1.0, 0.6, 0.6 * 0.02);  // at rest: the start and stop ramps cancel
  EXPECT_NEAR(p.y, 0.0, 0.005);
  EXPECT_NEAR(degrees(p.theta), 0.0, 0.5);
}

TEST(Simulation, NinetyDegreeTurnInPlaceTurnsNinetyDegrees) {
  const World world = empty_arena();
  for (double rate : {1.0, -2.0}) {
    Simulation sim(world, Pose2D{});
    drive(sim, 0.0, rate, (std::numbers::pi / 2) / std::abs(rate));
    drive(sim, 0.0, 0.0, 1.0);
    const Pose2D p = sim.ground_truth_pose();
    EXPECT_NEAR(degrees(p.theta), std::copysign(90.0, rate), 3.0) << rate;
    EXPECT_LT(std::hypot(p.x, p.y), 0.02) << rate;  // in place
  }
}

// Full speed, hard stops, reversing, spinning: the chassis stays level and the wheels on the floor.
TEST(Simulation, DrivesWithoutHopTiltOrJitter) {
  const World world = empty_arena();
  Simulation sim(world, Pose2D{-2.0, 0.0, 0.0});
  const mjModel* m = sim.model();
  const int root = mj_name2id(m, mjOBJ_BODY, "pioneer");
  double zmin = 1, zmax = -1, max_tilt = 0;
  const std::pair<double, double> program[] = {{1.2, 0.0}, {0.0, 0.0}, {-1.2, 0.0}, {0.0, 0.0},
                                               {0.0, 5.2}, {0.0, -5.2}, {0.6, 2.0}, {0.0, 0.0}};
  for (auto [v, w] : program) {
    cera::MotorCommand command;
    command.v = v;
    command.w = w;
    sim.set_motor_command(command);
    for (int i = 0; i < 400; ++i) {
      sim.step();
      const mjtNum* q = sim.data()->qpos + m->jnt_qposadr[m->body_jntadr[root]];
      zmin = std::min(zmin, q[2]);
      zmax = std::max(zmax, q[2]);
      // the body's z axis against the world's
      max_tilt = std::max(max_tilt, std::acos(std::clamp(sim.data()->xmat[9 * root + 8], -1.0, 1.0)));
    }
  }
  EXPECT_GT(zmin, -0.002);
  EXPECT_LT(zmax, 0.002);
  EXPECT_LT(degrees(max_tilt), 1.0);
  // at rest at the end, it stays put
  const Pose2D before = sim.ground_truth_pose();
  drive(sim, 0.0, 0.0, 1.0);
  EXPECT_LT(std::hypot(sim.ground_truth_pose().x - before.x, sim.ground_truth_pose().y - before.y), 1e-4);
}

TEST(Simulation, APlacedObstacleStandsOnTheFloorAndStopsTheRobot) {
  const World world = empty_arena();
  Simulation sim(world, Pose2D{-1.0, 0.0, 0.0});
  sim.place_obstacle(2, Pose2D{0.0, 0.0, radians(10.0)});
  drive(sim, 0.3, 0.0, 5.0);
  const int geom = mj_name2id(sim.model(), mjOBJ_GEOM, "obstacle2_box");
  EXPECT_NEAR(sim.data()->geom_xpos[3 * geom + 2], 0.25, 1e-9);
  // the robot's front bumper (0.215 m ahead of its origin) rests against the obstacle's face
  EXPECT_NEAR(sim.ground_truth_pose().x, -0.15 - 0.215, 0.03);
  EXPECT_TRUE(sim.bumper_pressed()[2]);

  sim.park_obstacle(2);
  drive(sim, 0.3, 0.0, 1.0);
  EXPECT_GT(sim.ground_truth_pose().x, -0.2);  // the way is free again
  EXPECT_LT(sim.data()->geom_xpos[3 * geom + 2], -1.0);
}

TEST(Simulation, BadObstacleIndexIsRejected) {
  const World world = empty_arena();
  Simulation sim(world, Pose2D{});
  EXPECT_EQ(sim.obstacle_count(), 4);
  EXPECT_THROW(sim.place_obstacle(4, Pose2D{}), std::out_of_range);
  EXPECT_THROW(sim.park_obstacle(-1), std::out_of_range);
}

TEST(Simulation, APushMovesTheRobotForItsDurationOnly) {
  const World world = empty_arena();
  Simulation sim(world, Pose2D{});
  sim.push(60.0, 0.0, 200);  // more than the wheel servos hold (about 37 N)
  drive(sim, 0.0, 0.0, 0.2);
  const double pushed = sim.ground_truth_pose().x;
  EXPECT_GT(pushed, 0.02);
  drive(sim, 0.0, 0.0, 1.0);  // the servos stop it once the push ends
  EXPECT_LT(sim.ground_truth_pose().x - pushed, 0.1);
  EXPECT_LT(std::abs(sim.data()->qvel[0]), 1e-3);
  EXPECT_EQ(sim.data()->xfrc_applied[6 * mj_name2id(sim.model(), mjOBJ_BODY, "pioneer")], 0.0);
}

TEST(Simulation, StartPoseInAWallIsRejected) {
  const World world = empty_arena();
  EXPECT_THROW(Simulation(world, Pose2D{2.9, 0.0, 0.0}), std::runtime_error);
}

TEST(Simulation, SenseAndAdvanceMustAlternate) {
  const World world = empty_arena();
  Simulation sim(world, Pose2D{});
  EXPECT_THROW(sim.advance(), std::logic_error);
  sim.sense();
  EXPECT_THROW(sim.sense(), std::logic_error);
  sim.advance();
  EXPECT_EQ(sim.time_ms(), 2);
  EXPECT_EQ(sim.step_count(), 1u);
}

TEST(Simulation, NaNInTheStateDivergesAndWritesNoLog) {
  std::filesystem::remove("MUJOCO_LOG.TXT");
  const World world = empty_arena();
  Simulation sim(world, Pose2D{});
  drive(sim, 0.3, 0.0, 0.1);
  sim.mutable_data()->qvel[0] = std::nan("");
  sim.step();
  EXPECT_EQ(sim.health(), SimulationHealth::diverged);
  EXPECT_NE(sim.health_message().find("mjWARN_BADQVEL"), std::string::npos) << sim.health_message();
  EXPECT_NE(sim.health_message().find("at t = 100 ms"), std::string::npos) << sim.health_message();
  EXPECT_THROW(sim.step(), std::logic_error);
  EXPECT_FALSE(sim.warnings().empty());
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

// A world whose robot has absurd, unlimited wheel servos: the first steps blow up.
World world_with_absurd_gain(const std::filesystem::path& folder) {
  std::ifstream in(World::models_dir() / "pioneer3dx.xml");
  std::stringstream text;
  text << in.rdbuf();
  std::string robot = text.str();
  for (auto [from, to] : {std::pair<std::string, std::string>{"kv=\"3\"", "kv=\"1e12\""},
                          {"forcelimited=\"true\"", "forcelimited=\"false\""}}) {
    for (auto at = robot.find(from); at != std::string::npos; at = robot.find(from, at + to.size())) {
      robot.replace(at, from.size(), to);
    }
  }
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "absurd_pioneer.xml") << robot;
  const std::string world = "<mujoco>\n  <include file=\"" + (folder / "absurd_pioneer.xml").string() +
                            "\"/>\n  <include file=\"" + (World::models_dir() / "scene.xml").string() +
                            "\"/>\n</mujoco>\n";
  return World::from_mjcf_string(world, "absurd_gain");
}

TEST(Simulation, AbsurdActuatorGainDivergesAndWritesNoLog) {
  std::filesystem::remove("MUJOCO_LOG.TXT");
  const auto folder = std::filesystem::temp_directory_path() / ("robots_absurd_gain_" + std::to_string(::getpid()));
  const World world = world_with_absurd_gain(folder);
  std::filesystem::remove_all(folder);
  Simulation sim(world, Pose2D{});
  cera::MotorCommand command;
  command.v = 1.0;
  sim.set_motor_command(command);
  for (int i = 0; i < 1000 && sim.health() == SimulationHealth::running; ++i) sim.step();
  EXPECT_EQ(sim.health(), SimulationHealth::diverged);
  EXPECT_NE(sim.health_message().find("mjWARN_BAD"), std::string::npos) << sim.health_message();
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

}  // namespace
}  // namespace robots
