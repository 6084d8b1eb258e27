// The sonar cones: range to what is in front, the cone's aperture, range limits, scan timing.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::radians;
using testing::no_echo;
using testing::world_file;


// Where transducer i's axis points, in the world, for a robot at the origin facing +x.
struct Axis {
  double x, y, heading;
};
Axis axis_of(const Simulation& sim, int i) {
  const auto& t = sim.sonar_transducers()[i];
  return Axis{t.x, t.y, t.heading};
}

// An obstacle whose near face is `distance` ahead of transducer i, `off_axis` radians aside.
void place_ahead(Simulation& sim, int i, double distance, double off_axis = 0.0, double turn = 0.0) {
  const Axis a = axis_of(sim, i);
  const double direction = a.heading + off_axis;
  const double centre = distance + 0.15;  // the box is 0.3 m deep
  sim.place_obstacle(0, Pose2D{a.x + centre * std::cos(direction), a.y + centre * std::sin(direction),
                               direction + turn});
}

// Steps until the next scan and returns it.
cera::SonarScan next_scan(Simulation& sim) {
  const auto sequence = sim.sonar_scan().sequence;
  while (sim.sonar_scan().sequence == sequence) sim.step();
  return sim.sonar_scan();
}

TEST(SonarArray, EachSonarReadsTheDistanceToAnObstacleOnItsAxis) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  for (int i = 0; i < 8; ++i) {
    for (double distance : {0.5, 1.0, 2.0}) {
      Simulation sim(world, Pose2D{});
      place_ahead(sim, i, distance);
      const cera::SonarScan scan = next_scan(sim);
      EXPECT_NEAR(scan.range_m[i], distance, 0.02) << "sonar " << i << " at " << distance << " m";
    }
  }
}

TEST(SonarArray, WallsReadWithinTheConeGeometry) {
  // facing +x at the centre of the 6 m arena (inner faces at +-3 m): a cone's nearest ray is
  // no nearer than the nearest wall's perpendicular distance and no farther than its axis ray
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{});
  const cera::SonarScan scan = next_scan(sim);
  for (int i = 0; i < 8; ++i) {
    const Axis a = axis_of(sim, i);
    const double ux = std::cos(a.heading), uy = std::sin(a.heading);
    const double to_x_wall = 3.0 - std::copysign(1.0, ux) * a.x;
    const double to_y_wall = 3.0 - std::copysign(1.0, uy) * a.y;
    const double nearest_wall = std::min(to_x_wall, to_y_wall);
    const double along_axis = std::min(std::abs(ux) > 1e-9 ? to_x_wall / std::abs(ux) : no_echo,
                                       std::abs(uy) > 1e-9 ? to_y_wall / std::abs(uy) : no_echo);
    EXPECT_GE(scan.range_m[i], nearest_wall - 0.02) << i;
    EXPECT_LE(scan.range_m[i], along_axis + 0.02) << i;
  }
  // the forward pair looks 10 degrees off the east wall's normal: its nearest ray is 2.5 degrees off
  EXPECT_NEAR(scan.range_m[3], (3.0 - 0.166) / std::cos(radians(2.5)), 0.02);
  EXPECT_NEAR(scan.range_m[4], (3.0 - 0.166) / std::cos(radians(2.5)), 0.02);
  // the side sonars look straight at the north and south walls
  EXPECT_NEAR(scan.range_m[0], 3.0 - 0.136, 0.02);
  EXPECT_NEAR(scan.range_m[7], 3.0 - 0.136, 0.02);
}

TEST(SonarArray, AnObstacleInsideTheConeIsSeenAndOneOutsideIsNot) {
  // at 2 m the obstacle's face spans +-4.3 degrees around its direction
  const World world = World::from_mjcf(world_file("empty_arena"));
  {
    Simulation sim(world, Pose2D{});
    place_ahead(sim, 3, 2.0, radians(12.0));  // the cone's edge ray (15 degrees) meets it
    EXPECT_LT(next_scan(sim).range_m[3], 2.1);
  }
  {
    Simulation sim(world, Pose2D{});
    place_ahead(sim, 3, 2.0, radians(25.0));
    EXPECT_GT(next_scan(sim).range_m[3], 2.5);  // the wall behind it
  }
  {
    // a narrower cone misses what the default one sees
    RobotConfig narrow;
    narrow.sonar.cone_aperture_deg = 10.0;
    Simulation sim(world, Pose2D{}, narrow);
    place_ahead(sim, 3, 2.0, radians(12.0));
    EXPECT_GT(next_scan(sim).range_m[3], 2.5);
  }
}

TEST(SonarArray, EchoesBeyondMaxRangeReadInfinity) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  RobotConfig config;
  config.sonar.max_range = 2.0;
  Simulation sim(world, Pose2D{}, config);
  place_ahead(sim, 7, 1.5);
  const cera::SonarScan scan = next_scan(sim);
  EXPECT_NEAR(scan.range_m[7], 1.5, 0.02);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(scan.range_m[i], no_echo) << i;  // walls are 2.8 m or more away
}

TEST(SonarArray, EchoesNearerThanMinRangeReadMinRange) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  RobotConfig config;
  config.sonar.min_range = 0.4;
  Simulation sim(world, Pose2D{}, config);
  place_ahead(sim, 0, 0.25);
  EXPECT_EQ(next_scan(sim).range_m[0], 0.4);
}

TEST(SonarArray, ScansEveryPeriodFromTimeZero) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  RobotConfig config;
  config.sonar.period_ms = 40;
  Simulation sim(world, Pose2D{}, config);
  std::vector<TimeMs> times;
  for (int i = 0; i < 60; ++i) {  // 120 ms
    sim.step();
    if (sim.sonar_scanned()) times.push_back(sim.sonar_scan().time_ms);
  }
  EXPECT_EQ(times, (std::vector<TimeMs>{0, 40, 80}));
  EXPECT_EQ(sim.sonar_scan().sequence, 3u);
}

TEST(SonarArray, DisabledSonarReadsNothing) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  RobotConfig config;
  config.sonar.enabled = false;
  Simulation sim(world, Pose2D{}, config);
  place_ahead(sim, 3, 1.0);
  for (double r : next_scan(sim).range_m) EXPECT_EQ(r, no_echo);
}

TEST(SonarArray, ConesPointAlongTheTransducersInTheWorld) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  const double theta = radians(30.0);
  Simulation sim(world, Pose2D{0.5, -0.5, theta});
  next_scan(sim);
  const auto cones = sim.sonar_cones();
  ASSERT_EQ(cones.size(), 8u);
  for (int i = 0; i < 8; ++i) {
    const Axis a = axis_of(sim, i);
    EXPECT_NEAR(cones[i].origin[0], 0.5 + a.x * std::cos(theta) - a.y * std::sin(theta), 1e-3) << i;
    EXPECT_NEAR(cones[i].origin[1], -0.5 + a.x * std::sin(theta) + a.y * std::cos(theta), 1e-3) << i;
    EXPECT_NEAR(cones[i].direction[0], std::cos(theta + a.heading), 1e-3) << i;
    EXPECT_NEAR(cones[i].direction[1], std::sin(theta + a.heading), 1e-3) << i;
    EXPECT_NEAR(cones[i].half_angle, radians(15.0), 1e-12);
  }
}

TEST(SonarArray, BadConfigIsRejected) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  RobotConfig config;
  config.sonar.rays_per_cone = 0;
  EXPECT_THROW(Simulation(world, Pose2D{}, config), std::invalid_argument);
  config = RobotConfig{};
  config.sonar.period_ms = 5;  // not a multiple of the 2 ms step
  EXPECT_THROW(Simulation(world, Pose2D{}, config), std::invalid_argument);
  config = RobotConfig{};
  config.sonar.max_range = 0.05;
  try {
    Simulation sim(world, Pose2D{}, config);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("SonarConfig.max_range"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace robots
