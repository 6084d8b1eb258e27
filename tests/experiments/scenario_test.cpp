// Parameters by path: set_parameter (the mechanism behind command-line flags and sweeps), the
// list of paths, and where settings came from.
#include <gtest/gtest.h>

#include "experiments/episode.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

using testing::scenario_error;

Scenario office_scenario() {
  return testing::parse("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n</scenario>");
}

TEST(Scenario, SetParameterReachesNestedSettingsByPath) {
  Scenario s = office_scenario();
  set_parameter(s, "noise.sonar.range_sd_m", "0.05", "--set noise.sonar.range_sd_m");
  set_parameter(s, "model.name", "null", "--model");
  set_parameter(s, "run.duration_s", "20", "--duration");
  set_parameter(s, "robot.sonar.specular_loss", "true", "--set robot.sonar.specular_loss");
  set_parameter(s, "noise.bumper.dead_panels", "4 5", "--set noise.bumper.dead_panels");
  set_parameter(s, "model.params.fear_gain", "2.5", "--set model.params.fear_gain");
  EXPECT_EQ(s.noise.sonar.range_sd_m, 0.05);
  EXPECT_EQ(s.model, "null");
  EXPECT_EQ(s.duration_s, 20.0);
  EXPECT_TRUE(s.robot.sonar.specular_loss);
  EXPECT_EQ(s.noise.bumper.dead_panels, (std::vector<int>{4, 5}));
  set_parameter(s, "noise.bumper.dead_panels", "none", "test");  // a sweep's way to say none
  EXPECT_TRUE(s.noise.bumper.dead_panels.empty());
  EXPECT_EQ(s.model_params.at("fear_gain"), 2.5);
  EXPECT_EQ(s.where("run.duration_s"), "--duration");
  EXPECT_EQ(s.where("model.params.fear_gain"), "--set model.params.fear_gain");
}

TEST(Scenario, AStartCoordinateGivenAloneKeepsTheRestOfTheWorldsDefaultStart) {
  Scenario s = office_scenario();
  ASSERT_FALSE(s.start.has_value());
  const Scenario as_is = resolve_scenario(s, cera::ModelRegistry::builtin());
  ASSERT_TRUE(as_is.start.has_value());
  set_parameter(s, "start.theta", "1", "--set start.theta");
  EXPECT_FALSE(s.start.has_value());  // not the whole pose yet: the episode completes it
  const Scenario turned = resolve_scenario(s, cera::ModelRegistry::builtin());
  EXPECT_EQ(turned.start->x, as_is.start->x);
  EXPECT_EQ(turned.start->y, as_is.start->y);
  EXPECT_EQ(turned.start->theta, 1.0);
  // all three make the whole pose; a coordinate set after it replaces its own
  set_parameter(s, "start.x", "1", "test");
  set_parameter(s, "start.y", "-2", "test");
  ASSERT_TRUE(s.start.has_value());
  set_parameter(s, "start.y", "2", "test");
  ASSERT_TRUE(s.start.has_value());
  EXPECT_EQ(s.start->x, 1.0);
  EXPECT_EQ(s.start->y, 2.0);
  EXPECT_EQ(s.start->theta, 1.0);
}

TEST(Scenario, ARandomStartWithNoRoomForTheRobotIsBadInputNamingItsOrigin) {
  Scenario s = office_scenario();
  set_parameter(s, "start.random", "true", "--random-start");
  set_parameter(s, "start.clearance_m", "20", "--set start.clearance_m");
  try {
    resolve_scenario(s, cera::ModelRegistry::builtin());
    FAIL() << "expected a ScenarioError";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("--random-start: start.random: no free cell reachable from", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("20 m from every wall"), std::string::npos) << e.what();
  }
  EXPECT_THROW(set_parameter(s, "start.clearance_m", "-1", "test"), ScenarioError);
  EXPECT_THROW(set_parameter(s, "start.random", "maybe", "test"), ScenarioError);
}

TEST(Scenario, SettingTheWorldResolvesAgainstTheGivenFolderAndSwitchesFormat) {
  Scenario s = office_scenario();
  set_parameter(s, "world.map", "mjcf/maps/cave.yaml", "--set world.map", testing::source_dir() / "models");
  EXPECT_EQ(s.world_format, WorldFormat::map_yaml);
  EXPECT_EQ(s.world_file, std::filesystem::weakly_canonical(testing::source_dir() / "models/mjcf/maps/cave.yaml"));
  EXPECT_NE(to_xml(s).find("<world map=\""), std::string::npos);
  EXPECT_EQ(to_xml(s).find("mjcf=\""), std::string::npos);
}

TEST(Scenario, WorldGenerateSettingsMakeTheWorldAGeneratedBuilding) {
  Scenario s = office_scenario();
  set_parameter(s, "world.generate.seed", "12", "--set world.generate.seed");
  set_parameter(s, "world.generate.width_m", "30", "--set world.generate.width_m");
  EXPECT_EQ(s.world_format, WorldFormat::generated);
  EXPECT_EQ(s.building.seed, 12u);
  EXPECT_EQ(s.building.width_m, 30.0);
  EXPECT_EQ(s.building.height_m, robots::BuildingSpec{}.height_m);
  const std::string xml = to_xml(s);
  EXPECT_NE(xml.find("  <world>\n    <generate width_m=\"30\" height_m=\"15\" seed=\"12\" speckle=\"0\"/>\n  </world>\n"),
            std::string::npos)
      << xml;
  EXPECT_EQ(xml.find("mjcf=\""), std::string::npos);
  const Scenario back = parse_scenario(xml, "back.xml", testing::source_dir());
  EXPECT_EQ(back.world_format, WorldFormat::generated);
  EXPECT_EQ(to_xml(back), xml);

  // a world file given later wins
  set_parameter(s, "world.mjcf", testing::world_file("office").string(), "--set world.mjcf");
  EXPECT_EQ(s.world_format, WorldFormat::mjcf);
  EXPECT_EQ(to_xml(s).find("<generate"), std::string::npos);

  // <generate/> alone: the default building
  EXPECT_EQ(testing::parse("<scenario>\n  <world>\n    <generate/>\n  </world>\n</scenario>").world_format,
            WorldFormat::generated);
  EXPECT_EQ(scenario_error([&] { set_parameter(s, "world.generate.width_m", "7", "--set world.generate.width_m"); }),
            "--set world.generate.width_m: world.generate.width_m: expected a number in [8, 200], got '7'");
  EXPECT_EQ(scenario_error([&] { set_parameter(s, "world.generate.speckle", "2", "sweep.xml:4"); }),
            "sweep.xml:4: world.generate.speckle: expected a number in [0, 1], got '2'");
  EXPECT_EQ(scenario_error([] {
              testing::parse("<scenario>\n  <world map=\"../models/mjcf/maps/cave.yaml\">\n    <generate seed=\"2\"/>\n"
                             "  </world>\n</scenario>");
            }),
            "test.xml:2: <world> takes one of 'mjcf', 'map' and <generate>, not more");
}

TEST(Scenario, BadValuesAndUnknownPathsNameTheOrigin) {
  Scenario s = office_scenario();
  EXPECT_EQ(scenario_error([&] { set_parameter(s, "run.seed", "x", "--seed"); }),
            "--seed: run.seed: expected a non-negative integer below 2^64, got 'x'");
  EXPECT_EQ(scenario_error([&] { set_parameter(s, "run.speed", "1", "--set run.speed"); }),
            "--set run.speed: unknown parameter 'run.speed' (cera run --help lists the parameter paths)");
  EXPECT_EQ(scenario_error([&] { set_parameter(s, "model.name", "hal", "--model"); }),
            "--model: model.name: unknown cognitive model 'hal' (known: " + testing::known_models() + ")");
  EXPECT_EQ(scenario_error([&] { set_parameter(s, "model.params.a.b", "1", "--set model.params.a.b"); }),
            "--set model.params.a.b: model.params.a.b: expected a parameter name of letters, digits, '_' or '-', got 'a.b'");
  // a failed setting leaves the scenario as it was
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.model, "curiosity");
}

TEST(Scenario, ParameterPathsListEverySettingOnce) {
  const std::vector<std::string> paths = parameter_paths();
  for (const char* p : {"scenario.name", "world.mjcf", "world.map", "world.generate.seed", "start.x", "robot.sonar.rays_per_cone",
                        "noise.sonar.range_sd_m", "noise.odometry.slip_sd_per_sqrt_rad", "model.name",
                        "model.params.<name>", "cranium.workers", "run.duration_s", "run.mode", "video.fps",
                        "trace.level"}) {
    EXPECT_EQ(std::count(paths.begin(), paths.end(), p), 1) << p;
  }
  // each one (but the model's own) can be set by its path, with the value the writer gives it
  const Scenario s = testing::parse("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                                    "  <start x=\"0\" y=\"0\" theta=\"0\"/>\n</scenario>");
  const std::string xml = to_xml(s);
  for (const std::string& path : paths) {
    // the model's own, and the world settings of the formats not in use
    if (path == "model.params.<name>" || path == "world.map" || path.starts_with("world.generate.")) continue;
    const std::string attribute = path.substr(path.rfind('.') + 1);
    const std::size_t at = xml.find(" " + attribute + "=\"");
    ASSERT_NE(at, std::string::npos) << path;
  }
}

TEST(Scenario, NamesOfEnumsAreTheFilesWords) {
  EXPECT_STREQ(to_string(robots::LoopMode::lockstep), "lockstep");
  EXPECT_STREQ(to_string(robots::LoopMode::fast), "fast");
  EXPECT_STREQ(to_string(robots::LoopMode::realtime), "realtime");
  EXPECT_STREQ(to_string(TraceLevel::commands), "commands");
  EXPECT_STREQ(to_string(WorldFormat::map_yaml), "map");
  EXPECT_STREQ(to_string(WorldFormat::generated), "generate");
}

}  // namespace
}  // namespace experiments
