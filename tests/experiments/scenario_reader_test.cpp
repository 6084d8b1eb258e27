// Scenario files: the default scenario, path resolution, and every bad input as a one-line
// "FILE:LINE: what was expected" message with the exact line.
#include <sys/stat.h>

#include <algorithm>

#include <gtest/gtest.h>

#include "experiments_test_support.hpp"

namespace experiments {
namespace {

using testing::parse;
using testing::scenario_error;
using testing::source_dir;

std::string office() { return std::filesystem::weakly_canonical(testing::world_file("office")).string(); }

// The message for `xml` (scenario_error of parse).
std::string error_of(const std::string& xml) {
  return scenario_error([&] { parse(xml); });
}

// The line of default.xml holding `text` (after the schema comment).
std::string line_of(const std::string& text) {
  const std::string file = testing::read_file(default_scenario_path());
  const std::size_t at = file.find(text, file.find("-->"));
  return std::to_string(1 + std::count(file.begin(), file.begin() + static_cast<long>(at), '\n'));
}

TEST(ScenarioReader, DefaultScenarioIsTheOfficeWithCuriosityForThreeHundredSeconds) {
  const Scenario s = load_scenario(default_scenario_path());
  EXPECT_EQ(default_scenario_path(), source_dir() / "scenarios/default.xml");
  EXPECT_EQ(s.name, "default");
  EXPECT_EQ(s.world_format, WorldFormat::mjcf);
  EXPECT_EQ(s.world_file.string(), office());
  EXPECT_FALSE(s.start.has_value());  // the world's default start
  EXPECT_EQ(s.model, "curiosity");
  EXPECT_TRUE(s.model_params.empty());
  EXPECT_EQ(s.duration_s, 300.0);
  EXPECT_EQ(s.mode, robots::LoopMode::lockstep);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.cycle_period_ms, 10);
  EXPECT_EQ(s.model_period_ms, 100);
  EXPECT_EQ(s.workers, 1);
  EXPECT_TRUE(s.video.enabled);
  EXPECT_EQ(s.video.width, 640);
  EXPECT_EQ(s.video.height, 480);
  EXPECT_EQ(s.video.fps, 30.0);
  EXPECT_EQ(s.trace, TraceLevel::standard);
  EXPECT_EQ(s.noise.sonar.range_sd_m, 0.0);
  EXPECT_EQ(s.robot.sonar.max_range, 5.0);
  // where each setting came from
  EXPECT_EQ(s.where("model.name"), default_scenario_path().string() + ":" + line_of("<model name=\"curiosity\"/>"));
  EXPECT_EQ(s.where("run.seed"), default_scenario_path().string() + ":" + line_of("<run duration_s"));
  EXPECT_EQ(s.where("video.fps"), default_scenario_path().string());  // a default: the file alone
}

TEST(ScenarioReader, EverySettingIsReadFromItsAttribute) {
  const Scenario s = parse(R"(<scenario name="full.1">
  <world mjcf="../models/mjcf/worlds/maze.xml"/>
  <start x="1.5" y="-2" theta="0.25"/>
  <robot>
    <sonar enabled="false" rays_per_cone="3" cone_aperture_deg="25" min_range_m="0.2" max_range_m="4"
           period_ms="50" specular_loss="true" max_incidence_deg="30"/>
    <bumper press_threshold_n="2.5"/>
    <motor max_speed_mps="0.8" max_turn_rate_radps="3"/>
  </robot>
  <noise>
    <sonar range_sd_m="0.02" bias_m="-0.01" dropout_probability="0.1" spurious_max_range_probability="0.05"
           dead="1 3" stuck="7"/>
    <bumper dead_panels="0 9"/>
    <odometry left_scale_error="0.01" right_scale_error="-0.02" slip_sd_per_sqrt_rad="0.003"/>
  </noise>
  <model name="frontier" period_ms="200"><params reached_m="0.5" min_frontier_cells="6"/></model>
  <cranium workers="2"/>
  <run duration_s="12.5" mode="fast" seed="18446744073709551615" cycle_period_ms="20" realtime_factor="2"/>
  <video enabled="false" width="320" height="240" fps="10"/>
  <trace level="full"/>
</scenario>)");
  EXPECT_EQ(s.name, "full.1");
  EXPECT_EQ(s.world_file, std::filesystem::weakly_canonical(testing::world_file("maze")));
  ASSERT_TRUE(s.start.has_value());
  EXPECT_EQ(s.start->x, 1.5);
  EXPECT_EQ(s.start->y, -2.0);
  EXPECT_EQ(s.start->theta, 0.25);
  EXPECT_FALSE(s.robot.sonar.enabled);
  EXPECT_EQ(s.robot.sonar.rays_per_cone, 3);
  EXPECT_EQ(s.robot.sonar.cone_aperture_deg, 25.0);
  EXPECT_EQ(s.robot.sonar.min_range, 0.2);
  EXPECT_EQ(s.robot.sonar.max_range, 4.0);
  EXPECT_EQ(s.robot.sonar.period_ms, 50);
  EXPECT_TRUE(s.robot.sonar.specular_loss);
  EXPECT_EQ(s.robot.sonar.max_incidence_deg, 30.0);
  EXPECT_EQ(s.robot.bumper.press_threshold_n, 2.5);
  EXPECT_EQ(s.robot.motor.max_speed, 0.8);
  EXPECT_EQ(s.robot.motor.max_turn_rate, 3.0);
  EXPECT_EQ(s.noise.sonar.range_sd_m, 0.02);
  EXPECT_EQ(s.noise.sonar.bias_m, -0.01);
  EXPECT_EQ(s.noise.sonar.dropout_probability, 0.1);
  EXPECT_EQ(s.noise.sonar.spurious_max_range_probability, 0.05);
  EXPECT_EQ(s.noise.sonar.dead, (std::vector<int>{1, 3}));
  EXPECT_EQ(s.noise.sonar.stuck, (std::vector<int>{7}));
  EXPECT_EQ(s.noise.bumper.dead_panels, (std::vector<int>{0, 9}));
  EXPECT_EQ(s.noise.odometry.left_scale_error, 0.01);
  EXPECT_EQ(s.noise.odometry.right_scale_error, -0.02);
  EXPECT_EQ(s.noise.odometry.slip_sd_per_sqrt_rad, 0.003);
  EXPECT_EQ(s.model, "frontier");
  EXPECT_EQ(s.model_period_ms, 200);
  EXPECT_EQ(s.model_params, (std::map<std::string, double>{{"min_frontier_cells", 6.0}, {"reached_m", 0.5}}));
  EXPECT_EQ(s.workers, 2);
  EXPECT_EQ(s.duration_s, 12.5);
  EXPECT_EQ(s.mode, robots::LoopMode::fast);
  EXPECT_EQ(s.seed, 18446744073709551615ull);
  EXPECT_EQ(s.cycle_period_ms, 20);
  EXPECT_EQ(s.realtime_factor, 2.0);
  EXPECT_FALSE(s.video.enabled);
  EXPECT_EQ(s.video.width, 320);
  EXPECT_EQ(s.video.height, 240);
  EXPECT_EQ(s.video.fps, 10.0);
  EXPECT_EQ(s.trace, TraceLevel::full);
  EXPECT_EQ(s.where("noise.sonar.dead"), "test.xml:12");
}

TEST(ScenarioReader, WithoutANameTheScenarioIsNamedAfterItsFile) {
  EXPECT_EQ(parse("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n</scenario>").name, "test");
  // a file name that is no scenario name: its other characters become '_', and a hash of it follows
  EXPECT_EQ(parse_scenario("<scenario><world mjcf=\"" + office() + "\"/></scenario>", "odd name!.xml", "/").name,
            "odd_name_-fc53dd40");
}

TEST(ScenarioReader, RelativePathsResolveAgainstTheScenarioFolder) {
  testing::TempDir dir;
  std::filesystem::create_directories(dir / "scenarios/nested");
  std::filesystem::create_directories(dir / "maps");
  testing::write_file(dir / "maps/floor.yaml", "image: floor.png\n");  // parsing only checks it exists
  testing::write_file(dir / "scenarios/nested/s.xml", "<scenario>\n  <world map=\"../../maps/floor.yaml\"/>\n</scenario>\n");
  const Scenario s = load_scenario(dir / "scenarios/nested/s.xml");
  EXPECT_EQ(s.world_format, WorldFormat::map_yaml);
  EXPECT_EQ(s.world_file, std::filesystem::weakly_canonical(dir / "maps/floor.yaml"));
  EXPECT_EQ(s.source, (dir / "scenarios/nested/s.xml").string());
}

TEST(ScenarioReader, AbsolutePathsAreKept) {
  const Scenario s = parse("<scenario><world mjcf=\"" + office() + "\"/></scenario>");
  EXPECT_EQ(s.world_file.string(), office());
}

TEST(ScenarioReader, UnknownElementNamesItsLineAndTheElementsExpected) {
  EXPECT_EQ(error_of("<scenario>\n"
                     "  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                     "  <laser range=\"3\"/>\n"
                     "</scenario>"),
            "test.xml:3: unknown element <laser> in <scenario> (expected one of: world, start, robot, noise, model, "
            "cranium, run, video, trace, events, expectations)");
}

TEST(ScenarioReader, UnknownNestedElementNamesItsParent) {
  EXPECT_EQ(error_of("<scenario>\n"
                     "  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                     "  <noise>\n"
                     "    <sonar range_sd_m=\"0.01\"/>\n"
                     "    <laser/>\n"
                     "  </noise>\n"
                     "</scenario>"),
            "test.xml:5: unknown element <laser> in <noise> (expected one of: sonar, bumper, odometry)");
  EXPECT_EQ(error_of("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"><x/></world>\n</scenario>"),
            "test.xml:2: unknown element <x> in <world> (expected one of: generate)");
  EXPECT_EQ(error_of("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n  <run><x/></run>\n</scenario>"),
            "test.xml:3: unknown element <x> in <run> (it has no child elements)");
}

TEST(ScenarioReader, UnknownAttributeNamesTheLineOfTheAttribute) {
  EXPECT_EQ(error_of("<scenario>\n"
                     "  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                     "  <run duration_s=\"10\"\n"
                     "       seed=\"3\"\n"
                     "       speed=\"2\"/>\n"
                     "</scenario>"),
            "test.xml:5: unknown attribute 'speed' of <run> (expected one of: duration_s, mode, seed, "
            "cycle_period_ms, realtime_factor, watchdog_ms)");
  EXPECT_EQ(error_of("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n  <noise level=\"1\"/>\n</scenario>"),
            "test.xml:3: unknown attribute 'level' of <noise> (it has none)");
}

TEST(ScenarioReader, MissingRequiredAttributeNamesTheElementsLine) {
  EXPECT_EQ(error_of("<scenario>\n  <world/>\n</scenario>"),
            "test.xml:2: <world> needs attribute 'mjcf' (an MJCF file) or 'map' (a map_server YAML), or a "
            "<generate> element (a generated building)");
  EXPECT_EQ(error_of("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"\n"
                     "         map=\"../models/mjcf/maps/cave.yaml\"/>\n</scenario>"),
            "test.xml:2: <world> takes one of 'mjcf', 'map' and <generate>, not more");
}

TEST(ScenarioReader, MissingWorldElementNamesTheScenarioLine) {
  EXPECT_EQ(error_of("<?xml version=\"1.0\"?>\n<scenario name=\"x\">\n  <run seed=\"2\"/>\n</scenario>"),
            "test.xml:2: <scenario> needs a <world> element");
}

TEST(ScenarioReader, MalformedNumbersSayWhatWasExpected) {
  const std::string head = "<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n";
  EXPECT_EQ(error_of(head + "  <run duration_s=\"ten\"/>\n</scenario>"),
            "test.xml:3: run.duration_s: expected a number in (0, 10000000], got 'ten'");
  EXPECT_EQ(error_of(head + "  <run duration_s=\"5s\"/>\n</scenario>"),
            "test.xml:3: run.duration_s: expected a number in (0, 10000000], got '5s'");
  EXPECT_EQ(error_of(head + "  <run duration_s=\"nan\"/>\n</scenario>"),
            "test.xml:3: run.duration_s: expected a number in (0, 10000000], got 'nan'");
  EXPECT_EQ(error_of(head + "  <noise>\n    <sonar dropout_probability=\"1.5\"/>\n  </noise>\n</scenario>"),
            "test.xml:4: noise.sonar.dropout_probability: expected a number in [0, 1], got '1.5'");
  EXPECT_EQ(error_of(head + "  <noise><odometry slip_sd_per_sqrt_rad=\"-0.1\"/></noise>\n</scenario>"),
            "test.xml:3: noise.odometry.slip_sd_per_sqrt_rad: expected a number in [0, 1], got '-0.1'");
  EXPECT_EQ(error_of(head + "  <run seed=\"-1\"/>\n</scenario>"),
            "test.xml:3: run.seed: expected a non-negative integer below 2^64, got '-1'");
  EXPECT_EQ(error_of(head + "  <run cycle_period_ms=\"2.5\"/>\n</scenario>"),
            "test.xml:3: run.cycle_period_ms: expected an integer in [1, 10000], got '2.5'");
  EXPECT_EQ(error_of(head + "  <cranium workers=\"65\"/>\n</scenario>"),
            "test.xml:3: cranium.workers: expected an integer in [0, 64], got '65'");
  EXPECT_EQ(error_of(head + "  <model name=\"curiosity\">\n    <params fear_gain=\"high\"/>\n  </model>\n</scenario>"),
            "test.xml:4: model.params.fear_gain: expected a number, got 'high'");
}

TEST(ScenarioReader, OtherMalformedValuesSayWhatWasExpected) {
  const std::string head = "<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n";
  EXPECT_EQ(error_of(head + "  <run mode=\"fastest\"/>\n</scenario>"),
            "test.xml:3: run.mode: expected lockstep, fast or realtime, got 'fastest'");
  EXPECT_EQ(error_of(head + "  <video enabled=\"yes\"/>\n</scenario>"),
            "test.xml:3: video.enabled: expected true or false, got 'yes'");
  EXPECT_EQ(error_of(head + "  <video width=\"321\"/>\n</scenario>"),
            "test.xml:3: video.width: expected an even integer in [16, 4096], got '321'");
  EXPECT_EQ(error_of(head + "  <noise><sonar dead=\"0 8\"/></noise>\n</scenario>"),
            "test.xml:3: noise.sonar.dead: expected transducer indexes 0..7 separated by spaces, each once, got '0 8'");
  EXPECT_EQ(error_of(head + "  <noise><bumper dead_panels=\"2 2\"/></noise>\n</scenario>"),
            "test.xml:3: noise.bumper.dead_panels: expected bumper panel indexes 0..9 separated by spaces, each once, "
            "got '2 2'");
  EXPECT_EQ(error_of(head + "  <trace level=\"verbose\"/>\n</scenario>"),
            "test.xml:3: trace.level: expected none, commands, standard or full, got 'verbose'");
  EXPECT_EQ(error_of("<scenario name=\"a/b\">\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n</scenario>"),
            "test.xml:1: scenario.name: expected a name of letters, digits, '.', '_' or '-', got 'a/b'");
}

TEST(ScenarioReader, UnknownModelNameListsTheKnownOnes) {
  EXPECT_EQ(error_of("<scenario>\n  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n\n  <model name=\"hal9000\"/>\n</scenario>"),
            "test.xml:4: model.name: unknown cognitive model 'hal9000' (known: " + testing::known_models() + ")");
}

TEST(ScenarioReader, AWorldPathTheSystemRefusesIsAnErrorOnItsLine) {
  // Found by fuzz_scenario: a 300-byte path component made std::filesystem throw past the parser.
  const std::string message =
      error_of("<scenario>\n  <world map=\"../models/" + std::string(300, 'x') + "/maps/simple_rooms.yaml\"/>\n</scenario>");
  EXPECT_EQ(message.rfind("test.xml:2: world.map: cannot use the path '", 0), 0u) << message;
  EXPECT_NE(message.find("File name too long"), std::string::npos) << message;
}

TEST(ScenarioReader, MissingWorldFileNamesTheResolvedPath) {
  const std::string missing = (source_dir() / "models/mjcf/worlds/atlantis.xml").string();
  EXPECT_EQ(error_of("<scenario>\n\n  <world mjcf=\"../models/mjcf/worlds/atlantis.xml\"/>\n</scenario>"),
            "test.xml:3: world.mjcf: no such file '" + missing + "'");
  EXPECT_EQ(error_of("<scenario>\n  <world map=\"\"/>\n</scenario>"), "test.xml:2: world.map: expected a file path, got ''");
}

TEST(ScenarioReader, StructuralErrorsNameTheirLines) {
  const std::string world = "  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n";
  EXPECT_EQ(error_of("<scenario>\n" + world + "  <run seed=\"1\"/>\n  <video fps=\"10\"/>\n  <run seed=\"2\"/>\n</scenario>"),
            "test.xml:5: duplicate element <run> (first given at test.xml:3)");
  EXPECT_EQ(error_of("<scenarios>\n" + world + "</scenarios>"),
            "test.xml:1: expected the root element <scenario>, got <scenarios>");
  EXPECT_EQ(error_of("<scenario>\n" + world + "  <run>\n    300\n  </run>\n</scenario>"),
            "test.xml:4: unexpected text in <run> (settings are attributes)");  // where the text is
  EXPECT_EQ(error_of(""), "test.xml:1: malformed XML (XML_ERROR_EMPTY_DOCUMENT)");
}

TEST(ScenarioReader, MalformedXmlNamesTheParsersLine) {
  // an element left open: the line of the element
  const std::string message = error_of("<scenario>\n  <world mjcf=\"x.xml\">\n  <run seed=\"1\"/>\n\n</scenario>");
  EXPECT_EQ(message, "test.xml:2: malformed XML (XML_ERROR_MISMATCHED_ELEMENT)");
  EXPECT_EQ(error_of("<scenario>\n  <run seed=\"1\" seed=\"2\"/>\n</scenario>"),
            "test.xml:2: malformed XML (XML_ERROR_PARSING_ATTRIBUTE)");
}

TEST(ScenarioReader, UnreadableFileIsAnError) {
  testing::TempDir dir;
  EXPECT_EQ(scenario_error([&] { load_scenario(dir / "nope.xml"); }),
            (dir / "nope.xml").string() + ": no such file (expected a scenario file)");
  EXPECT_EQ(scenario_error([&] { load_scenario(dir.path()); }),
            dir.path().string() + ": is a folder, not a file (expected a scenario file)");
}

// A device or a FIFO never ends (cera run /dev/zero grew to 24 GB), a huge file was read whole:
// each is refused before it is read.
TEST(ScenarioReader, DevicesFifosAndHugeFilesAreRefusedUnread) {
  testing::TempDir dir;
  EXPECT_EQ(scenario_error([&] { load_scenario("/dev/zero"); }), "/dev/zero: is a device, not a file (expected a scenario file)");
  const std::filesystem::path fifo = dir / "fifo.xml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(scenario_error([&] { load_scenario(fifo); }), fifo.string() + ": is a FIFO, not a file (expected a scenario file)");
  const std::filesystem::path huge = dir / "huge.xml";
  testing::write_file(huge, "<scenario>");
  std::filesystem::resize_file(huge, std::uintmax_t{200} << 20);
  EXPECT_EQ(scenario_error([&] { load_scenario(huge); }),
            huge.string() + ": is 209715200 bytes, more than the 1048576 bytes allowed (expected a scenario file)");
  // a world that is a folder or a device names what it is, not "no such file"
  EXPECT_EQ(scenario_error([&] { testing::parse("<scenario><world mjcf=\"/tmp\"/></scenario>"); }),
            "test.xml:1: world.mjcf: '/tmp' is a folder, not a file");
  EXPECT_EQ(scenario_error([&] { testing::parse("<scenario><world map=\"/dev/zero\"/></scenario>"); }),
            "test.xml:1: world.map: '/dev/zero' is not a regular file (a device, a FIFO or a socket)");
}

TEST(ScenarioReader, EveryErrorIsOneLine) {
  for (const std::string& xml :
       {std::string("<scenario>\n<world mjcf=\"a\nb.xml\"/>\n</scenario>"), std::string("<scenario><laser\n/></scenario>"),
        std::string("<scenario>\n<run duration_s=\"1\n2\"/></scenario>")}) {
    const std::string message = error_of(xml);
    EXPECT_FALSE(message.empty()) << xml;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

}  // namespace
}  // namespace experiments
