// Sweep files (src/experiments/src/sweep_file.cpp): what they say, and every kind of bad input
// as one line "FILE:LINE: what was expected".
#include <gtest/gtest.h>

#include "sweep_test_support.hpp"

namespace experiments {
namespace {

using testing::sweep_error;
using testing::sweep_file;

TEST(SweepFile, ReadsTheScenarioSeedsSettingsAndVariedParameters) {
  testing::TempDir dir;
  testing::short_scenario(dir.path());
  const Sweep s = load_sweep(sweep_file(dir.path(),
                                        "  <scenario file=\"short.xml\"/>\n"
                                        "  <seeds values=\"1-3, 7\"/>\n"
                                        "  <set path=\"run.duration_s\" value=\"2\"/>\n"
                                        "  <vary path=\"noise.sonar.range_sd_m\" values=\"0, 0.05\"/>\n"
                                        "  <vary path=\"model.name\" values=\"null,curiosity\"/>\n"));
  EXPECT_EQ(s.name, "test");
  EXPECT_EQ(s.scenario, dir / "short.xml");
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{1, 2, 3, 7}));
  ASSERT_EQ(s.fixed.size(), 1u);
  EXPECT_EQ(s.fixed[0].path, "run.duration_s");
  EXPECT_EQ(s.fixed[0].value, "2");
  ASSERT_EQ(s.varied.size(), 2u);
  EXPECT_EQ(s.varied[0].path, "noise.sonar.range_sd_m");
  EXPECT_EQ(s.varied[0].values, (std::vector<std::string>{"0", "0.05"}));
  EXPECT_EQ(s.varied[0].origin, (dir / "sweep_file.xml").string() + ":5");
  EXPECT_EQ(s.varied[1].values, (std::vector<std::string>{"null", "curiosity"}));
  EXPECT_EQ(episode_count(s), 16u);
}

TEST(SweepFile, TheNameDefaultsToTheFileName) {
  testing::TempDir dir;
  testing::short_scenario(dir.path());
  const std::filesystem::path file = dir / "noise_study.xml";
  testing::write_file(file, "<sweep><scenario file=\"short.xml\"/><seeds values=\"1\"/></sweep>");
  EXPECT_EQ(load_sweep(file).name, "noise_study");
}

TEST(SweepFile, TheExampleSweepLoads) {
  const Sweep s = load_sweep(testing::source_dir() / "scenarios/sweeps/sonar_noise.xml");
  EXPECT_EQ(s.name, "sonar_noise");
  EXPECT_EQ(s.scenario, testing::source_dir() / "scenarios/default.xml");
  EXPECT_EQ(episode_count(s), 40u);
}

TEST(SweepFile, WorldFilesBecomeAbsolute) {
  testing::TempDir dir;
  testing::short_scenario(dir.path());
  std::filesystem::copy_file(testing::world_file("office"), dir / "office.xml");
  const Sweep s = load_sweep(sweep_file(dir.path(),
                                        "<scenario file=\"short.xml\"/><seeds values=\"1\"/>"
                                        "<vary path=\"world.mjcf\" values=\"office.xml\"/>\n"));
  EXPECT_EQ(s.varied[0].values[0], (dir / "office.xml").string());
}

TEST(SweepFile, GeneratedBuildingSettingsStayNumbers) {
  const Sweep s = load_sweep(testing::source_dir() / "scenarios/sweeps/buildings.xml");
  EXPECT_EQ(episode_count(s), 24u);
  ASSERT_EQ(s.varied[0].path, "world.generate.seed");
  EXPECT_EQ(s.varied[0].values, (std::vector<std::string>{"1", "2", "3", "4"}));
  ASSERT_EQ(s.fixed[0].path, "world.generate.width_m");
  EXPECT_EQ(s.fixed[0].value, "20");
}

TEST(SweepFile, BadInputNamesTheFileAndLine) {
  testing::TempDir dir;
  testing::short_scenario(dir.path());
  const std::string f = (dir / "sweep_file.xml").string();
  const std::string base = "  <scenario file=\"short.xml\"/>\n  <seeds values=\"1-2\"/>\n";  // lines 2, 3
  const auto error = [&](const std::string& body) { return sweep_error(sweep_file(dir.path(), body)); };

  EXPECT_EQ(error(base + "  <vary path=\"noise.sonar.range_sd_m\" values=\"0, -1\"/>\n"),
            f + ":4: noise.sonar.range_sd_m: expected a number >= 0, got '-1'");
  EXPECT_EQ(error(base + "  <vary path=\"noise.sonar.nonsense\" values=\"1\"/>\n"),
            f + ":4: unknown parameter path 'noise.sonar.nonsense' (see `cera help` for the paths)");
  EXPECT_EQ(error(base + "  <vary path=\"model.name\" values=\"null, no_such_model\"/>\n").rfind(f + ":4: model.name: ", 0), 0u);
  EXPECT_EQ(error(base + "  <vary path=\"model.name\" values=\"null,,curiosity\"/>\n"),
            f + ":4: <vary values>: expected values separated by commas, got an empty one");
  EXPECT_EQ(error(base + "  <vary path=\"model.name\" values=\"null, null\"/>\n"),
            f + ":4: <vary values>: the value 'null' is listed twice");
  EXPECT_EQ(error(base + "  <vary path=\"model.name\" values=\"null\"/>\n  <vary path=\"model.name\" values=\"curiosity\"/>\n"),
            f + ":5: parameter model.name is varied twice (first at " + f + ":4)");
  EXPECT_EQ(error(base + "  <vary path=\"run.seed\" values=\"1, 2\"/>\n"),
            f + ":4: run.seed is not set by <vary>: list the seeds in <seeds>");
  EXPECT_EQ(error(base + "  <set path=\"run.duration_s\" value=\"abc\"/>\n").rfind(f + ":4: run.duration_s: expected ", 0), 0u);
  EXPECT_EQ(error(base + "  <set path=\"run.duration_s\"/>\n"), f + ":4: <set> needs the attribute 'value'");
  EXPECT_EQ(error(base + "  <vary path=\"model.name\" value=\"null\"/>\n"),
            f + ":4: unknown attribute 'value' of <vary> (expected path, values)");
  EXPECT_EQ(error(base + "  <repeat times=\"2\"/>\n"),
            f + ":4: unknown element <repeat> in <sweep> (expected one of: scenario, seeds, set, vary)");
  EXPECT_EQ(error(base + "  <seeds values=\"3\"/>\n"), f + ":4: duplicate element <seeds> (first given at " + f + ":3)");
  EXPECT_EQ(error("  <seeds values=\"1\"/>\n"), f + ":1: <sweep> needs a <scenario file=\"...\"/> element");
  EXPECT_EQ(error("  <scenario file=\"short.xml\"/>\n"), f + ":1: <sweep> needs a <seeds values=\"...\"/> element");
  EXPECT_EQ(error("  <scenario file=\"short.xml\"/>\n  <seeds values=\"5-2\"/>\n"), f + ":3: <seeds values>: '5-2': the range '5-2' goes down");
  EXPECT_EQ(error("  <scenario file=\"short.xml\"/>\n  <seeds values=\"1-3, 2\"/>\n"), f + ":3: <seeds values>: '2': the seed 2 is listed twice");
  EXPECT_EQ(error("  <scenario file=\"short.xml\"/>\n  <seeds values=\"x\"/>\n").rfind(f + ":3: <seeds values>: 'x': expected ", 0), 0u);
  EXPECT_EQ(error("  <scenario file=\"missing.xml\"/>\n  <seeds values=\"1\"/>\n"),
            f + ":2: scenario file: no such file '" + (dir / "missing.xml").string() + "'");
  EXPECT_EQ(error("  <scenario file=\".\"/>\n  <seeds values=\"1\"/>\n"),
            f + ":2: scenario file: '" + std::filesystem::canonical(dir.path()).string() + "' is a folder, not a file");
  EXPECT_EQ(error("  <scenario file=\"/dev/zero\"/>\n  <seeds values=\"1\"/>\n"),
            f + ":2: scenario file: '/dev/zero' is not a regular file (a device, a FIFO or a socket)");
  // Found by fuzz_sweep: a path component longer than the system allows is an error on its line.
  const std::string too_long = error("  <scenario file=\"" + std::string(300, 'x') + ".xml\"/>\n  <seeds values=\"1\"/>\n");
  EXPECT_EQ(too_long.rfind(f + ":2: scenario file: cannot use the path '", 0), 0u) << too_long;
  EXPECT_NE(too_long.find("File name too long"), std::string::npos) << too_long;
  const std::string malformed = error("  <scenario file=\"short.xml\"/>\n  <seeds values=\"1\">\n");
  EXPECT_EQ(malformed.rfind(f + ":", 0), 0u) << malformed;
  EXPECT_NE(malformed.find("malformed XML"), std::string::npos) << malformed;
}

TEST(SweepFile, ASweepOfMoreThanAHundredThousandEpisodesIsRefused) {
  testing::TempDir dir;
  testing::short_scenario(dir.path());
  const std::string f = (dir / "sweep_file.xml").string();
  // 1000 seeds x 11 x 10 = 110000 episodes
  EXPECT_EQ(sweep_error(sweep_file(dir.path(),
                                   "<scenario file=\"short.xml\"/>\n<seeds values=\"1-1000\"/>\n"
                                   "<vary path=\"noise.sonar.range_sd_m\" values=\"0,1,2,3,4,5,6,7,8,9,10\"/>\n"
                                   "<vary path=\"noise.sonar.bias_m\" values=\"0,1,2,3,4,5,6,7,8,9\"/>\n")),
            f + ":1: the sweep has 1000 x 11 x 10 episodes, more than the 100000 allowed (fewer values or seeds?)");
}

TEST(SweepFile, WrittenOutItReadsBackTheSame) {
  testing::TempDir dir;
  testing::short_scenario(dir.path());
  const Sweep s = load_sweep(sweep_file(dir.path(),
                                        "<scenario file=\"short.xml\"/><seeds values=\"4, 1-2\"/>"
                                        "<set path=\"trace.level\" value=\"none\"/>"
                                        "<vary path=\"noise.sonar.dead\" values=\"0 3, 1\"/>\n"));
  const Sweep back = parse_sweep(to_xml(s), "sweep.xml", "/elsewhere", /*check_scenario=*/false);
  EXPECT_EQ(back.name, s.name);
  EXPECT_EQ(back.scenario, s.scenario);
  EXPECT_EQ(back.seeds, s.seeds);
  ASSERT_EQ(back.fixed.size(), 1u);
  EXPECT_EQ(back.fixed[0].value, "none");
  ASSERT_EQ(back.varied.size(), 1u);
  EXPECT_EQ(back.varied[0].values, (std::vector<std::string>{"0 3", "1"}));
  EXPECT_EQ(to_xml(back), to_xml(s));
}

TEST(SeedList, TakesNumbersAndInclusiveRangesInOrder) {
  EXPECT_EQ(parse_seed_list("1-10").size(), 10u);
  EXPECT_EQ(parse_seed_list(" 9, 2-4 ,0"), (std::vector<std::uint64_t>{9, 2, 3, 4, 0}));
  EXPECT_EQ(parse_seed_list("5-5"), (std::vector<std::uint64_t>{5}));
  EXPECT_THROW(parse_seed_list(""), std::invalid_argument);
  EXPECT_THROW(parse_seed_list("1,"), std::invalid_argument);
  EXPECT_THROW(parse_seed_list("-3"), std::invalid_argument);
  EXPECT_THROW(parse_seed_list("1-2-3"), std::invalid_argument);
  EXPECT_THROW(parse_seed_list("0-100000"), std::invalid_argument);  // more seeds than a sweep may have
}

}  // namespace
}  // namespace experiments
