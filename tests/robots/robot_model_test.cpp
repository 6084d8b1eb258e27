// The Pioneer 3DX model (models/mjcf/pioneer3dx.xml) as the services see it.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::radians;
using testing::world_file;

struct TableRow {
  double x, y, heading_deg;
};
// Stage's pioneer.inc / ARIA's p3dx.p (shared/design/platform-notes.md)
constexpr std::array<TableRow, 8> aria_sonars = {{{0.069, 0.136, 90}, {0.114, 0.119, 50},
                                                  {0.148, 0.078, 30}, {0.166, 0.027, 10},
                                                  {0.166, -0.027, -10}, {0.148, -0.078, -30},
                                                  {0.114, -0.119, -50}, {0.069, -0.136, -90}}};

TEST(RobotModel, SonarTransducersMatchTheAriaTable) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, world.default_start());
  const auto transducers = sim.sonar_transducers();
  ASSERT_EQ(transducers.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i) {
    EXPECT_NEAR(transducers[i].x, aria_sonars[i].x, 1e-9) << i;
    EXPECT_NEAR(transducers[i].y, aria_sonars[i].y, 1e-9) << i;
    EXPECT_NEAR(transducers[i].heading, radians(aria_sonars[i].heading_deg), 1e-6) << i;
    EXPECT_NEAR(transducers[i].cone_half_angle, radians(15.0), 1e-12) << i;
    EXPECT_EQ(transducers[i].min_range, 0.1);
    EXPECT_EQ(transducers[i].max_range, 5.0);
  }
}

TEST(RobotModel, BumperPanelsSitAtThePaperAngles) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, world.default_start());
  const auto panels = sim.bumper_panels();
  ASSERT_EQ(panels.size(), 10u);
  const double front[5] = {-52, -19, 0, 19, 52};
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(panels[i].index, i);
    EXPECT_EQ(panels[i].front, i < 5);
    const double expected = radians(front[i % 5] + (i < 5 ? 0.0 : 180.0));
    EXPECT_NEAR(testing::wrap(panels[i].angle - expected), 0.0, 1e-9) << i;
    EXPECT_GT(panels[i].radius, 0.18) << i;
    EXPECT_LT(panels[i].radius, 0.28) << i;
    EXPECT_GT(panels[i].half_width, radians(5)) << i;
  }
  // neighbouring panels of an array do not overlap
  for (int array = 0; array < 2; ++array) {
    for (int k = 0; k < 4; ++k) {
      const auto& a = panels[5 * array + k];
      const auto& b = panels[5 * array + k + 1];
      EXPECT_LE(a.half_width + b.half_width, testing::wrap(b.angle - a.angle) + 1e-3) << 5 * array + k;
    }
  }
}

TEST(RobotModel, BodyMatchesTheWebotsPioneer) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{});
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  const int root = mj_name2id(m, mjOBJ_BODY, "pioneer");
  EXPECT_NEAR(m->body_subtreemass[root], 9.0, 1e-6);

  // extent of the drawn geoms that collide with walls
  double xmin = 1, xmax = -1, ymin = 1, ymax = -1, zmax = -1;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->body_rootid[m->geom_bodyid[g]] != root) continue;
    const bool deck = std::string(mj_id2name(m, mjOBJ_GEOM, g)) == "deck";
    if (!deck && !(m->geom_contype[g] & 2)) continue;
    // an axis-aligned bound of the geom: centre +- its rotated half sizes
    for (int c = 0; c < 8; ++c) {
      const mjtNum* s = m->geom_size + 3 * g;
      mjtNum half[3] = {s[0], s[1], s[2]};
      if (m->geom_type[g] == mjGEOM_CYLINDER) half[1] = s[0], half[2] = s[1];
      const mjtNum local[3] = {(c & 1 ? 1 : -1) * half[0], (c & 2 ? 1 : -1) * half[1], (c & 4 ? 1 : -1) * half[2]};
      mjtNum p[3];
      mju_mulMatVec(p, d->geom_xmat + 9 * g, local, 3, 3);
      mju_addTo3(p, d->geom_xpos + 3 * g);
      xmin = std::min(xmin, p[0]), xmax = std::max(xmax, p[0]);
      ymin = std::min(ymin, p[1]), ymax = std::max(ymax, p[1]);
      zmax = std::max(zmax, p[2]);
    }
  }
  EXPECT_NEAR(xmax - xmin, 0.485, 0.015);
  EXPECT_NEAR(ymax - ymin, 0.381, 0.015);
  EXPECT_NEAR(zmax, 0.217, 0.002);

  const int left = mj_name2id(m, mjOBJ_GEOM, "left_tyre");
  const int right = mj_name2id(m, mjOBJ_GEOM, "right_tyre");
  EXPECT_NEAR(m->geom_size[3 * left], 0.0975, 1e-9);
  EXPECT_NEAR(d->geom_xpos[3 * left + 1] - d->geom_xpos[3 * right + 1], 0.33, 1e-9);
  // a rear caster, and the wheels on the axle through the robot's origin
  EXPECT_LT(d->geom_xpos[3 * mj_name2id(m, mjOBJ_GEOM, "caster")], -0.1);
  EXPECT_NEAR(d->geom_xpos[3 * left], 0.0, 1e-9);
}

// A ray shot at the robot from outside, along a panel's direction, meets the panel first:
// the panels stand outside the chassis.
TEST(RobotModel, BumperPanelsAreMetBeforeTheChassis) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{});
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  const mjtByte robot_group[mjNGROUP] = {0, 0, 1, 0, 0, 0};
  for (const auto& panel : sim.bumper_panels()) {
    const std::string expected = (panel.front ? "bumper_front_" : "bumper_rear_") +
                                 std::to_string(panel.index % 5) + "_panel";
    for (double offset : {-0.5, 0.0, 0.5}) {
      const double a = panel.angle + offset * panel.half_width;
      const mjtNum from[3] = {std::cos(a), std::sin(a), 0.075};
      const mjtNum towards[3] = {-std::cos(a), -std::sin(a), 0.0};
      int geom = -1;
      ASSERT_GE(mj_ray(m, d, from, towards, robot_group, 0, -1, &geom), 0.0);
      EXPECT_EQ(mj_id2name(m, mjOBJ_GEOM, geom), expected) << "panel " << panel.index << " offset " << offset;
    }
  }
}

// Seen from outside at bumper height, the front array covers -60..60 degrees and the rear one
// 120..240 without a gap: nothing else of the robot is met first there.
TEST(RobotModel, BumperArraysCoverTheirArcsWithoutGaps) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, Pose2D{});
  const mjModel* m = sim.model();
  const mjtByte robot_group[mjNGROUP] = {0, 0, 1, 0, 0, 0};
  for (int deg = -60; deg <= 240; ++deg) {
    if (deg > 60 && deg < 120) continue;  // the left tyre
    const double a = radians(deg);
    const mjtNum from[3] = {std::cos(a), std::sin(a), 0.075};
    const mjtNum towards[3] = {-std::cos(a), -std::sin(a), 0.0};
    int geom = -1;
    ASSERT_GE(mj_ray(m, sim.data(), from, towards, robot_group, 0, -1, &geom), 0.0);
    const std::string name = mj_id2name(m, mjOBJ_GEOM, geom);
    EXPECT_EQ(name.rfind(deg <= 60 ? "bumper_front_" : "bumper_rear_", 0), 0u) << deg << " degrees: " << name;
  }
}

}  // namespace
}  // namespace robots
