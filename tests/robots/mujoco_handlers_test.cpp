// MuJoCo's error and warning handlers: errors throw, warnings are recorded, nothing waits on
// the keyboard or writes MUJOCO_LOG.TXT.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>

#include "robots_test_support.hpp"

namespace robots {
namespace {

TEST(MujocoHandlers, ErrorsThrowInsteadOfExiting) {
  std::filesystem::remove("MUJOCO_LOG.TXT");
  install_mujoco_handlers();
  try {
    mju_error("something broke");
    FAIL() << "returned";
  } catch (const MujocoError& e) {
    EXPECT_STREQ(e.what(), "MuJoCo error: something broke");
  }
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

TEST(MujocoHandlers, WarningsAreRecordedForTheSimulation) {
  std::filesystem::remove("MUJOCO_LOG.TXT");
  const World world = World::from_mjcf(testing::world_file("empty_arena"));
  Simulation sim(world, Pose2D{});
  mju_warning("a test warning\nover two lines");
  sim.step();
  ASSERT_EQ(sim.warnings().size(), 1u);
  EXPECT_EQ(sim.warnings()[0], "a test warning over two lines");
  EXPECT_EQ(sim.health(), SimulationHealth::running);  // not a divergence
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

TEST(MujocoHandlers, ErrorsWhileLoadingNameTheWorld) {
  // a model whose arena is too small for MuJoCo's compiler to run a forward pass
  const std::string xml = "<mujoco><size nstack=\"100\"/>\n<worldbody><body><freejoint/>"
                          "<geom type=\"box\" size=\"1 1 1\"/></body></worldbody></mujoco>";
  try {
    World::from_mjcf_string(xml, "tiny_stack");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("tiny_stack: ", 0), 0u) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists("MUJOCO_LOG.TXT"));
}

}  // namespace
}  // namespace robots
