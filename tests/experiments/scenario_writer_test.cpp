// The resolved scenario.xml: every setting written out, and reading it back gives the same
// scenario.
#include <gtest/gtest.h>

#include "experiments_test_support.hpp"

namespace experiments {
namespace {

TEST(ScenarioWriter, WritesEveryDefault) {
  const Scenario s = load_scenario(default_scenario_path());
  const std::string xml = to_xml(s);
  for (const char* expected :
       {"<scenario name=\"default\">", "<sonar enabled=\"true\" rays_per_cone=\"5\" cone_aperture_deg=\"30\" "
                                       "min_range_m=\"0.1\" max_range_m=\"5\" period_ms=\"40\" specular_loss=\"false\" "
                                       "max_incidence_deg=\"22.5\"/>",
        "<odometry left_scale_error=\"0\" right_scale_error=\"0\" slip_sd_per_sqrt_rad=\"0\"/>",
        "<sonar range_sd_m=\"0\" bias_m=\"0\" dropout_probability=\"0\" spurious_max_range_probability=\"0\" dead=\"\" stuck=\"\"/>",
        "<model name=\"curiosity\" period_ms=\"100\"/>", "<cranium workers=\"1\"/>",
        "<run duration_s=\"300\" mode=\"lockstep\" seed=\"1\" cycle_period_ms=\"10\" realtime_factor=\"1\" "
        "watchdog_ms=\"10000\"/>",
        "<video enabled=\"true\" width=\"640\" height=\"480\" fps=\"30\"/>", "<trace level=\"standard\" format=\"jsonl.zst\"/>"}) {
    EXPECT_NE(xml.find(expected), std::string::npos) << expected << "\n" << xml;
  }
  EXPECT_NE(xml.find("<world mjcf=\"" + s.world_file.string() + "\"/>"), std::string::npos) << xml;
  // no start pose until the world gives one: only how it will be made
  EXPECT_NE(xml.find("<start random=\"false\" clearance_m=\"0.5\"/>"), std::string::npos) << xml;
}

TEST(ScenarioWriter, ReadingTheWrittenScenarioGivesItBack) {
  Scenario s = load_scenario(default_scenario_path());
  set_parameter(s, "start.x", "0.5", "test");
  set_parameter(s, "start.theta", "-1.0471975511965976", "test");
  set_parameter(s, "noise.sonar.range_sd_m", "0.1", "test");
  set_parameter(s, "noise.sonar.dead", "2 6", "test");
  set_parameter(s, "model.params.fear_gain", "0.30000000000000004", "test");
  set_parameter(s, "run.seed", "18446744073709551615", "test");
  set_parameter(s, "scenario.name", "round-trip", "test");
  const std::string xml = to_xml(s);
  const Scenario back = parse_scenario(xml, "back.xml", "/");
  EXPECT_EQ(to_xml(back), xml);
  EXPECT_FALSE(back.start.has_value());  // x and theta given, y from the world's default start
  EXPECT_EQ(back.start_settings.x, 0.5);
  EXPECT_EQ(back.start_settings.theta, -1.0471975511965976);
  EXPECT_FALSE(back.start_settings.y.has_value());
  EXPECT_EQ(back.model_params.at("fear_gain"), 0.30000000000000004);
  EXPECT_EQ(back.seed, 18446744073709551615ull);
  EXPECT_EQ(back.noise.sonar.dead, (std::vector<int>{2, 6}));
  EXPECT_EQ(back.world_file, s.world_file);
}

TEST(ScenarioWriter, EscapesPathsThatXmlWouldMisread) {
  testing::TempDir dir;
  const std::filesystem::path odd = dir / "a&b \"c\" <d>.xml";
  testing::write_file(odd, "<mujoco/>");
  Scenario s = load_scenario(default_scenario_path());
  set_parameter(s, "world.mjcf", odd.string(), "test");
  const Scenario back = parse_scenario(to_xml(s), "back.xml", "/");
  EXPECT_EQ(back.world_file, std::filesystem::weakly_canonical(odd));
}

}  // namespace
}  // namespace experiments
