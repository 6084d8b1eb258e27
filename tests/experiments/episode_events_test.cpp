// Scripted events in whole episodes (label "episode"): each happens at its time and is traced,
// a killed transducer stops echoing until revived, a model parameter change leaves the episode
// as it was before it, and scripted episodes stay pure functions of the scenario in lockstep.
#include <sstream>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments/episode.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

Scenario office_with(const std::string& events, double seconds = 3.0) {
  return testing::parse("<scenario name=\"events\">\n"
                        "  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                        "  <run duration_s=\"" + std::to_string(seconds) + "\" seed=\"5\"/>\n"
                        "  <video enabled=\"false\"/>\n"
                        "  <events>\n" + events + "  </events>\n</scenario>");
}

EpisodeResult run_in(const std::filesystem::path& dir, const Scenario& s) {
  EpisodeOptions o;
  o.out_dir = dir;
  return run_episode(s, o);
}

std::vector<std::string> lines_of(const std::filesystem::path& dir) {  // the trace's
  std::vector<std::string> lines;
  std::istringstream in(testing::read_trace(dir));
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<std::string> scripted_lines(const std::filesystem::path& dir) {
  std::vector<std::string> out;
  for (const std::string& line : lines_of(dir)) {
    if (line.find("\"ev\":\"scripted\"") != std::string::npos) out.push_back(line);
  }
  return out;
}

const std::string kEveryKind =
    "    <kill_sonar at_s=\"1\" index=\"3\"/>\n"
    "    <set at_s=\"1.05\" path=\"model.params.fear_gain\" value=\"0.5\"/>\n"
    "    <set at_s=\"1.5\" path=\"noise.sonar.range_sd_m\" value=\"0.05\"/>\n"
    "    <stick_sonar at_s=\"1.5\" index=\"4\"/>\n"
    "    <drop_obstacle at_s=\"2\" index=\"0\" x=\"4.5\" y=\"-2\"/>\n"
    "    <revive_sonar at_s=\"2\" index=\"3\"/>\n"
    "    <kill_bumper at_s=\"2.25\" index=\"7\"/>\n"
    "    <park_obstacle at_s=\"2.5\" index=\"0\"/>\n"
    "    <push at_s=\"2.5\" fx=\"10\" fy=\"0\" duration_ms=\"20\"/>\n"
    "    <revive_bumper at_s=\"2.75\" index=\"7\"/>\n";

TEST(EpisodeEvents, EachHappensAtItsTimeAndIsTraced) {
  testing::TempDir dir;
  const EpisodeResult r = run_in(dir.path(), office_with(kEveryKind));
  ASSERT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  const std::string e = "\"ws\":\"episode\",\"ev\":\"scripted\",";
  EXPECT_EQ(scripted_lines(dir.path()),
            (std::vector<std::string>{
                "{\"t\":1000," + e + "\"do\":\"kill_sonar\",\"index\":\"3\"}",
                // the model's change waits for its next core step (every 100 ms)
                "{\"t\":1100," + e + "\"do\":\"set\",\"path\":\"model.params.fear_gain\",\"value\":\"0.5\"}",
                "{\"t\":1500," + e + "\"do\":\"set\",\"path\":\"noise.sonar.range_sd_m\",\"value\":\"0.05\"}",
                "{\"t\":1500," + e + "\"do\":\"stick_sonar\",\"index\":\"4\"}",
                "{\"t\":2000," + e + "\"do\":\"drop_obstacle\",\"index\":\"0\",\"x\":\"4.5\",\"y\":\"-2\",\"theta\":\"0\"}",
                "{\"t\":2000," + e + "\"do\":\"revive_sonar\",\"index\":\"3\"}",
                "{\"t\":2250," + e + "\"do\":\"kill_bumper\",\"index\":\"7\"}",
                "{\"t\":2500," + e + "\"do\":\"park_obstacle\",\"index\":\"0\"}",
                "{\"t\":2500," + e + "\"do\":\"push\",\"fx\":\"10\",\"fy\":\"0\",\"duration_ms\":\"20\"}",
                "{\"t\":2750," + e + "\"do\":\"revive_bumper\",\"index\":\"7\"}",
            }));
  // the resolved scenario carries them, so that it reruns the episode alone
  const std::string xml = testing::read_file(dir / "scenario.xml");
  EXPECT_NE(xml.find("<stick_sonar at_s=\"1.5\" index=\"4\"/>"), std::string::npos) << xml;
}

// Echo ranges of one transducer in the trace, by time: finite or not.
struct Echoes {
  int finite = 0;
  int lost = 0;
};
Echoes echoes_of(const std::filesystem::path& dir, int transducer, TimeMs from, TimeMs to) {
  Echoes out;
  for (const std::string& line : lines_of(dir)) {
    if (line.find("\"type\":\"raw_sonar_echo\"") == std::string::npos) continue;
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j["data"]["transducer"] != transducer || j["t"] < from || j["t"] >= to) continue;
    ++(j["data"]["range"].is_null() ? out.lost : out.finite);
  }
  return out;
}

TEST(EpisodeEvents, AKilledTransducerStopsEchoingUntilRevived) {
  testing::TempDir dir;
  const EpisodeResult r = run_in(dir.path(), office_with("    <kill_sonar at_s=\"1\" index=\"0\"/>\n"
                                                         "    <revive_sonar at_s=\"2\" index=\"0\"/>\n"));
  ASSERT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  const Echoes before = echoes_of(dir.path(), 0, 0, 1000);
  const Echoes killed = echoes_of(dir.path(), 0, 1000, 2000);
  const Echoes revived = echoes_of(dir.path(), 0, 2100, 3000);
  EXPECT_GT(before.finite, 0);
  EXPECT_EQ(killed.finite, 0);
  EXPECT_GT(killed.lost, 0);
  EXPECT_GT(revived.finite, 0);
}

TEST(EpisodeEvents, AModelParameterChangeLeavesTheEpisodeAsItWasBeforeIt) {
  testing::TempDir dir;
  run_in(dir / "plain", office_with(""));
  run_in(dir / "changed", office_with("    <set at_s=\"1.5\" path=\"model.params.curiosity_gain\" value=\"3\"/>\n"));
  const std::vector<std::string> plain = lines_of(dir / "plain");
  const std::vector<std::string> changed = lines_of(dir / "changed");
  const auto before = [](const std::string& line) { return nlohmann::json::parse(line)["t"].get<TimeMs>() < 1500; };
  std::vector<std::string> plain_before, changed_before;
  std::copy_if(plain.begin(), plain.end(), std::back_inserter(plain_before), before);
  std::copy_if(changed.begin(), changed.end(), std::back_inserter(changed_before), before);
  EXPECT_GT(plain_before.size(), 100u);
  EXPECT_EQ(plain_before, changed_before);
  EXPECT_EQ(scripted_lines(dir / "changed").size(), 1u);
}

TEST(EpisodeEvents, AScriptedEpisodeIsAPureFunctionOfTheScenarioWhateverTheWorkerCount) {
  testing::TempDir dir;
  Scenario s = office_with(kEveryKind);
  run_in(dir / "first", s);
  run_in(dir / "again", s);
  set_parameter(s, "cranium.workers", "2", "test");
  run_in(dir / "two_workers", s);
  const std::string trace = testing::read_trace(dir / "first");
  EXPECT_EQ(trace, testing::read_trace(dir / "again"));
  EXPECT_EQ(trace, testing::read_trace(dir / "two_workers"));
  EXPECT_EQ(testing::read_file(dir / "first/coverage.csv"), testing::read_file(dir / "two_workers/coverage.csv"));
}

}  // namespace
}  // namespace experiments
