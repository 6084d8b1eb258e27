// What only the loaded world and the built model can tell: start pose, cycle period, model
// parameters, workers for the mode, the world file's contents. Errors name the scenario line.
#include <gtest/gtest.h>

#include "experiments/episode.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

using testing::scenario_error;

const std::string kOffice = "  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n";

std::string resolve_error(const std::string& xml) {
  return scenario_error([&] { resolve_scenario(testing::parse(xml)); });
}

TEST(EpisodeSetup, WithoutAStartTheWorldsDefaultStartIsUsed) {
  const Scenario s = resolve_scenario(testing::parse("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/maze.xml\"/>\n</scenario>"));
  ASSERT_TRUE(s.start.has_value());
  const robots::Pose2D expected = robots::World::from_mjcf(testing::world_file("maze")).default_start();
  EXPECT_EQ(s.start->x, expected.x);
  EXPECT_EQ(s.start->y, expected.y);
  EXPECT_EQ(s.start->theta, expected.theta);
  EXPECT_NE(to_xml(s).find("<start x="), std::string::npos);  // the resolved scenario says it
}

TEST(EpisodeSetup, AGivenStartIsKept) {
  const Scenario s = resolve_scenario(testing::parse("<scenario>\n" + kOffice + "  <start x=\"-4\" y=\"0.1\" theta=\"3\"/>\n</scenario>"));
  EXPECT_EQ(s.start->x, -4.0);
  EXPECT_EQ(s.start->theta, 3.0);
}

TEST(EpisodeSetup, AStartInsideAWallNamesTheStartLine) {
  const std::string message = resolve_error("<scenario>\n" + kOffice + "\n  <start x=\"6.05\" y=\"0\"/>\n</scenario>");
  EXPECT_EQ(message.rfind("test.xml:4: ", 0), 0u) << message;
  EXPECT_NE(message.find("inside a wall"), std::string::npos) << message;
  EXPECT_NE(message.find("'wall_east'"), std::string::npos) << message;
}

TEST(EpisodeSetup, AStartOutsideTheWallsNamesTheStartLine) {
  // On the open ground around the building: not inside any wall, but nowhere to explore.
  for (const char* start : {"x=\"100\" y=\"100\"", "x=\"-8\" y=\"0\""}) {
    const std::string message =
        resolve_error("<scenario>\n" + kOffice + "\n  <start " + std::string(start) + "/>\n</scenario>");
    EXPECT_EQ(message.rfind("test.xml:4: start: (", 0), 0u) << message;
    EXPECT_NE(message.find("is not inside the world's walls"), std::string::npos) << message;
  }
}

TEST(EpisodeSetup, AStartOutsideAFloorPlansWallsIsRefusedToo) {
  const std::string map = "  <world map=\"../models/mjcf/maps/simple_rooms.yaml\"/>\n";
  const std::string message = resolve_error("<scenario>\n" + map + "  <start x=\"-50\" y=\"-50\"/>\n</scenario>");
  EXPECT_NE(message.find("is not inside the world's walls"), std::string::npos) << message;
  EXPECT_NO_THROW(resolve_scenario(testing::parse("<scenario>\n" + map + "</scenario>")));
}

// Worlds with no room at all (an all-black, all-grey or tiny floor plan, an MJCF without walls)
// said "start (-2.55,-2.55) is not inside the world's walls", with no line and about a start the
// user never gave. They say what is wrong with the world, on the world's line; a default start
// outside the walls is the world's fault too.
TEST(EpisodeSetup, AWorldWithoutARoomSaysSoOnItsLine) {
  testing::TempDir dir;
  const auto pgm = [&](const std::string& name, int w, int h, char level) {
    testing::write_file(dir / (name + ".pgm"), "P5\n" + std::to_string(w) + " " + std::to_string(h) + "\n255\n" +
                                                   std::string(static_cast<std::size_t>(w) * h, level));
    testing::write_file(dir / (name + ".yaml"), "image: " + name + ".pgm\nresolution: 0.05\norigin: [-2.5, -2.5, 0]\n"
                                                "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
    return (dir / (name + ".yaml")).string();
  };
  const std::string models = std::filesystem::relative(testing::source_dir() / "models/mjcf", dir.path()).string();
  const auto mjcf = [&](const std::string& name, const std::string& body) {
    testing::write_file(dir / (name + ".xml"), "<mujoco model=\"" + name + "\">\n  <include file=\"" + models +
                                                   "/pioneer3dx.xml\"/>\n  <include file=\"" + models +
                                                   "/scene.xml\"/>\n" + body + "</mujoco>\n");
    return (dir / (name + ".xml")).string();
  };
  const std::string no_room = "the world has no free space enclosed by walls (";
  for (const std::string& map : {pgm("black", 100, 100, '\0'), pgm("grey", 100, 100, '\x80'), pgm("tiny", 8, 8, '\xff')}) {
    const std::string message = resolve_error("<scenario>\n  <world map=\"" + map + "\"/>\n</scenario>");
    EXPECT_EQ(message.rfind("test.xml:2: world.map: " + no_room + "the floor plan is all walls or unknown pixels", 0), 0u)
        << message;
  }
  const std::string bare = resolve_error("<scenario>\n\n  <world mjcf=\"" + mjcf("bare", "") + "\"/>\n</scenario>");
  EXPECT_EQ(bare.rfind("test.xml:3: world.mjcf: " + no_room + "its MJCF has no walls", 0), 0u) << bare;

  const std::string room =
      "  <custom><numeric name=\"start_pose\" data=\"5 5 0\"/></custom>\n  <worldbody>\n"
      "    <geom class=\"wall\" pos=\"0 1.05 0.25\" size=\"1.1 0.05 0.25\"/>\n"
      "    <geom class=\"wall\" pos=\"0 -1.05 0.25\" size=\"1.1 0.05 0.25\"/>\n"
      "    <geom class=\"wall\" pos=\"1.05 0 0.25\" size=\"0.05 1 0.25\"/>\n"
      "    <geom class=\"wall\" pos=\"-1.05 0 0.25\" size=\"0.05 1 0.25\"/>\n  </worldbody>\n";
  const std::string outside = resolve_error("<scenario>\n  <world mjcf=\"" + mjcf("room", room) + "\"/>\n</scenario>");
  EXPECT_EQ(outside, "test.xml:2: world.mjcf: the world's default start (5, 5) is not inside its walls: the free space "
                     "around it reaches the world's edge (give the scenario a <start x=\"...\" y=\"...\"/> in one of its rooms)");
  EXPECT_NO_THROW(resolve_scenario(testing::parse("<scenario>\n  <world mjcf=\"" + (dir / "room.xml").string() +
                                                  "\"/>\n  <start x=\"0\" y=\"0\"/>\n</scenario>")));
}

TEST(EpisodeSetup, TheCyclePeriodMustBeAMultipleOfTheTimestep) {
  EXPECT_EQ(resolve_error("<scenario>\n" + kOffice + "  <run cycle_period_ms=\"5\"/>\n</scenario>"),
            "test.xml:3: run.cycle_period_ms: expected a multiple of the world's physics timestep (2 ms), got 5");
  EXPECT_NO_THROW(resolve_scenario(testing::parse("<scenario>\n" + kOffice + "  <run cycle_period_ms=\"4\"/>\n</scenario>")));
}

TEST(EpisodeSetup, AParameterTheModelDoesNotKnowNamesItsLine) {
  EXPECT_EQ(resolve_error("<scenario>\n" + kOffice + "  <model name=\"curiosity\">\n    <params fear_gain=\"2\"\n"
                          "            courage=\"1\"/>\n  </model>\n</scenario>"),
            "test.xml:5: model.params.courage: cognitive model 'curiosity' has no parameter 'courage'");
  EXPECT_NO_THROW(resolve_scenario(testing::parse("<scenario>\n" + kOffice +
                                                  "  <model name=\"curiosity\"><params fear_gain=\"2\"/></model>\n</scenario>")));
}

TEST(EpisodeSetup, FreeRunningModesNeedAWorker) {
  EXPECT_EQ(resolve_error("<scenario>\n" + kOffice + "  <cranium workers=\"0\"/>\n  <run mode=\"fast\"/>\n</scenario>"),
            "test.xml:3: cranium.workers: fast mode needs at least 1 worker (free-running CRANIUM scheduling runs on "
            "a thread pool)");
  EXPECT_NO_THROW(resolve_scenario(testing::parse("<scenario>\n" + kOffice + "  <cranium workers=\"0\"/>\n</scenario>")));
}

TEST(EpisodeSetup, AWorldFileThatDoesNotLoadNamesTheWorldLine) {
  testing::TempDir dir;
  testing::write_file(dir / "broken.xml", "<mujoco>\n  <worldbody>\n</mujoco>\n");
  testing::write_file(dir / "s.xml", "<scenario>\n\n  <world mjcf=\"broken.xml\"/>\n</scenario>\n");
  const std::string message = scenario_error([&] { resolve_scenario(load_scenario(dir / "s.xml")); });
  EXPECT_EQ(message.rfind((dir / "s.xml").string() + ":3: world.mjcf: ", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

TEST(EpisodeSetup, MapWorldsLoadFromTheirYaml) {
  const Scenario s = resolve_scenario(testing::parse("<scenario>\n  <world map=\"../models/mjcf/maps/simple_rooms.yaml\"/>\n</scenario>"));
  EXPECT_EQ(s.world_format, WorldFormat::map_yaml);
  EXPECT_TRUE(s.start.has_value());
}

TEST(EpisodeSetup, TheResolvedScenarioCarriesEveryParameterTheModelRead) {
  const Scenario given = testing::parse("<scenario>\n" + kOffice +
                                        "  <model name=\"curiosity\"><params fear_gain=\"2\"/></model>\n</scenario>");
  const Scenario resolved = resolve_scenario(given);
  EXPECT_EQ(resolved.model_params.at("fear_gain"), 2.0);
  EXPECT_GT(resolved.model_params.size(), 1u);  // the model's defaults, written out
  // resolving is a fixed point: the resolved file resolves to itself
  const Scenario again = resolve_scenario(parse_scenario(to_xml(resolved), "resolved.xml", "/"));
  EXPECT_EQ(to_xml(again), to_xml(resolved));
}

TEST(EpisodeSetup, EveryBuiltInScenarioResolves) {
  int count = 0;
  for (const auto& e : std::filesystem::directory_iterator(builtin_scenarios_dir())) {
    if (e.path().extension() != ".xml") continue;
    EXPECT_NO_THROW(resolve_scenario(load_scenario(e.path()))) << e.path();
    ++count;
  }
  EXPECT_GE(count, 5);
}

}  // namespace
}  // namespace experiments
