#include "robots/world.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <fstream>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::inline_world;
using testing::world_file;

class EveryWorld : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryWorld, LoadsWithoutWarnings) {
  const World world = World::from_mjcf(world_file(GetParam()));
  EXPECT_TRUE(world.load_warnings().empty()) << world.load_warnings().front();
}

TEST_P(EveryWorld, HasTheContractNames) {
  const World world = World::from_mjcf(world_file(GetParam()));
  const mjModel* m = world.model();
  const int root = mj_name2id(m, mjOBJ_BODY, "pioneer");
  ASSERT_GE(root, 0);
  const int joint = mj_name2id(m, mjOBJ_JOINT, "pioneer_root");
  ASSERT_GE(joint, 0);
  EXPECT_EQ(m->jnt_type[joint], mjJNT_FREE);
  for (int i = 0; i < 8; ++i) EXPECT_GE(mj_name2id(m, mjOBJ_SITE, ("sonar" + std::to_string(i)).c_str()), 0) << i;
  for (int i = 0; i < 5; ++i) {
    EXPECT_GE(mj_name2id(m, mjOBJ_SITE, ("bumper_front_" + std::to_string(i)).c_str()), 0) << i;
    EXPECT_GE(mj_name2id(m, mjOBJ_SITE, ("bumper_rear_" + std::to_string(i)).c_str()), 0) << i;
  }
  for (const char* name : {"left_wheel", "right_wheel"}) EXPECT_GE(mj_name2id(m, mjOBJ_JOINT, name), 0);
  for (const char* name : {"left_wheel_motor", "right_wheel_motor"}) {
    EXPECT_GE(mj_name2id(m, mjOBJ_ACTUATOR, name), 0);
  }
}

TEST_P(EveryWorld, PutsWallsInGroupOneAndTheRobotInGroupTwo) {
  const World world = World::from_mjcf(world_file(GetParam()));
  const mjModel* m = world.model();
  const int root = mj_name2id(m, mjOBJ_BODY, "pioneer");
  int walls = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const bool robot = m->body_rootid[m->geom_bodyid[g]] == root;
    if (robot) {
      EXPECT_EQ(m->geom_group[g], 2) << mj_id2name(m, mjOBJ_GEOM, g);
    } else if (m->geom_type[g] != mjGEOM_PLANE) {
      EXPECT_EQ(m->geom_group[g], 1) << mj_id2name(m, mjOBJ_GEOM, g);
      ++walls;
    }
  }
  EXPECT_GT(walls, 4 + 3);  // the spare obstacles and at least four walls
}

TEST_P(EveryWorld, ParksFourSpareObstaclesUnderTheFloor) {
  const World world = World::from_mjcf(world_file(GetParam()));
  const mjModel* m = world.model();
  for (int i = 0; i < 4; ++i) {
    const int body = mj_name2id(m, mjOBJ_BODY, ("obstacle" + std::to_string(i)).c_str());
    ASSERT_GE(body, 0) << i;
    EXPECT_GE(m->body_mocapid[body], 0);
    EXPECT_LT(m->body_pos[3 * body + 2], -1.0);
    ASSERT_EQ(m->body_geomnum[body], 1);
    const int geom = m->body_geomadr[body];
    EXPECT_EQ(m->geom_type[geom], mjGEOM_BOX);
    EXPECT_NEAR(m->geom_size[3 * geom + 0], 0.15, 1e-9);
    EXPECT_NEAR(m->geom_size[3 * geom + 1], 0.15, 1e-9);
    EXPECT_NEAR(m->geom_size[3 * geom + 2], 0.25, 1e-9);
  }
  EXPECT_LT(mj_name2id(m, mjOBJ_BODY, "obstacle4"), 0);
}

TEST_P(EveryWorld, DefaultStartIsFreeAndReachesMostOfTheFloor) {
  const World world = World::from_mjcf(world_file(GetParam()));
  const Pose2D start = world.default_start();
  EXPECT_NO_THROW(world.check_start_pose(start));
  const GroundTruthGrid grid = world.ground_truth(start);
  EXPECT_GT(grid.reachable_area(), 30.0);
}

TEST_P(EveryWorld, HasRendererSettings) {
  const World world = World::from_mjcf(world_file(GetParam()));
  EXPECT_EQ(world.model()->vis.global.offwidth, 640);
  EXPECT_EQ(world.model()->vis.global.offheight, 480);
  EXPECT_EQ(world.model()->vis.quality.shadowsize, 1024);
  EXPECT_GE(world.model()->nlight, 1);
  EXPECT_GE(world.model()->ntex, 1);
}

INSTANTIATE_TEST_SUITE_P(Worlds, EveryWorld, ::testing::Values("empty_arena", "office", "maze"));

TEST(World, RobotAloneLoadsWithoutWarnings) {
  const World world = World::from_mjcf(World::models_dir() / "pioneer3dx.xml");
  EXPECT_TRUE(world.load_warnings().empty());
}

TEST(World, OfficeIsTwelveByNineWithFiveRooms) {
  const World world = World::from_mjcf(world_file("office"));
  const GroundTruthGrid grid = world.ground_truth(world.default_start());
  // 12 x 9 m inside, less walls and furniture
  EXPECT_GT(grid.reachable_area(), 80.0);
  EXPECT_LT(grid.reachable_area(), 108.0);
  // a point in each room is reachable from the corridor
  for (auto [x, y] : {std::pair{-4.0, 2.5}, {0.0, 2.5}, {4.0, 2.0}, {-3.0, -2.5}, {3.0, -2.0}}) {
    EXPECT_TRUE(grid.reachable(x, y)) << x << ", " << y;
  }
}

TEST(World, StartPoseCommentsMatchTheNumericStartPose) {
  EXPECT_NEAR(World::from_mjcf(world_file("office")).default_start().x, 0.0, 1e-12);
  EXPECT_NEAR(World::from_mjcf(world_file("maze")).default_start().theta, std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(World::from_mjcf(world_file("empty_arena")).default_start().y, 0.0, 1e-12);
}

TEST(World, MissingFileIsANamedError) {
  try {
    World::from_mjcf("/nonexistent/world.xml");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/world.xml"), std::string::npos) << e.what();
  }
}

TEST(World, BadXmlNamesTheWorldAndTheLine) {
  const std::string xml = "<mujoco>\n  <worldbody>\n    <geom type=\"box\" size=\"1 1\" bogus=\"1\"/>\n"
                          "  </worldbody>\n</mujoco>\n";
  try {
    World::from_mjcf_string(xml, "broken_world");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("broken_world: ", 0), 0u) << what;
    EXPECT_NE(what.find("line 3"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
}

TEST(World, AWorldWithoutTheRobotIsANamedError) {
  const std::string xml = "<mujoco><worldbody><geom type=\"plane\" size=\"1 1 1\"/></worldbody></mujoco>";
  try {
    World::from_mjcf_string(xml, "robotless");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("robotless: the robot has no body 'pioneer'"), std::string::npos)
        << e.what();
  }
}

TEST(World, StartPoseInsideAWallIsRejected) {
  const World world = World::from_mjcf(world_file("office"));
  try {
    world.check_start_pose(Pose2D{-2.0, 0.85, 0.0});  // on the corridor's north wall
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("office.xml: start pose (x -2.000, y 0.850) is inside a wall"), std::string::npos) << what;
    EXPECT_NE(what.find("corridor_north"), std::string::npos) << what;
  }
  // the robot's radius counts, not just its centre
  EXPECT_THROW(world.check_start_pose(Pose2D{-2.0, 0.65, 0.0}), std::runtime_error);
  EXPECT_NO_THROW(world.check_start_pose(Pose2D{-2.0, 0.45, 0.0}));
}

TEST(World, NumericStartPoseInAWallFailsTheLoad) {
  const auto models = World::models_dir();
  const std::string xml = "<mujoco>\n  <include file=\"" + (models / "pioneer3dx.xml").string() +
                          "\"/>\n  <include file=\"" + (models / "scene.xml").string() +
                          "\"/>\n  <custom><numeric name=\"start_pose\" data=\"2 0 0\"/></custom>\n"
                          "  <worldbody><geom name=\"block\" class=\"wall\" pos=\"2 0 0.25\" size=\"0.5 0.5 0.25\"/></worldbody>\n"
                          "</mujoco>\n";
  try {
    World::from_mjcf_string(xml, "blocked_start");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("blocked_start: start_pose (x 2.000, y 0.000) is inside a wall"),
              std::string::npos)
        << e.what();
  }
}

TEST(World, WithoutANumericStartPoseStartsAtTheMostOpenPoint) {
  const World world = inline_world(
      "<geom class=\"wall\" pos=\"-0.5 2.05 0.25\" size=\"3.6 0.05 0.25\"/>"
      "<geom class=\"wall\" pos=\"-0.5 -2.05 0.25\" size=\"3.6 0.05 0.25\"/>"
      "<geom class=\"wall\" pos=\"3.05 0 0.25\" size=\"0.05 2 0.25\"/>"
      "<geom class=\"wall\" pos=\"-4.05 0 0.25\" size=\"0.05 2 0.25\"/>"
      "<geom class=\"wall\" pos=\"-1 0 0.25\" size=\"0.05 2 0.25\"/>");
  // two rooms: x -4..-1 (3 m wide) and -1..3 (4 m, the larger); the larger one's centre
  EXPECT_NEAR(world.default_start().x, 1.0, 0.15);
  EXPECT_NEAR(world.default_start().y, 0.0, 0.15);
}

}  // namespace
}  // namespace robots
