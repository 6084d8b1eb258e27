// Model comparison (src/experiments/src/compare.cpp): the sweep it runs and its Markdown table.
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments/compare.hpp"
#include "sweep_test_support.hpp"

namespace experiments {
namespace {

TEST(Compare, IsASweepOverTheModelWithTheSameScenarioAndSeeds) {
  testing::TempDir dir;
  const Comparison c{testing::short_scenario(dir.path()), {"null", "frontier"}, {1, 2}, {{"run.duration_s", "3", "--duration"}}};
  const Sweep s = comparison_sweep(c);
  EXPECT_EQ(s.name, "compare-short");
  EXPECT_EQ(s.scenario, dir / "short.xml");
  EXPECT_EQ(s.seeds, (std::vector<std::uint64_t>{1, 2}));
  ASSERT_EQ(s.varied.size(), 1u);
  EXPECT_EQ(s.varied[0].path, "model.name");
  EXPECT_EQ(s.varied[0].values, (std::vector<std::string>{"null", "frontier"}));
  ASSERT_EQ(s.fixed.size(), 1u);
  EXPECT_EQ(s.fixed[0].value, "3");
}

TEST(Compare, BadModelsSeedsAndOverridesAreBadInput) {
  testing::TempDir dir;
  const std::filesystem::path scenario = testing::short_scenario(dir.path());
  const auto error = [&](Comparison c) { return testing::scenario_error([&] { comparison_sweep(c); }); };
  EXPECT_EQ(error({scenario, {"null", "no_such_model"}, {1}, {}}).rfind("--models: model.name: ", 0), 0u);
  EXPECT_EQ(error({scenario, {"null", "null"}, {1}, {}}), "--models: the model 'null' is listed twice");
  EXPECT_EQ(error({scenario, {}, {1}, {}}), "--models: expected at least one model");
  EXPECT_EQ(error({scenario, {"null"}, {}, {}}), "--seeds: expected at least one seed");
  EXPECT_EQ(error({scenario, {"null"}, {1}, {{"run.duration_s", "-2", "--duration"}}}).rfind("--duration: run.duration_s: ", 0), 0u);
}

TEST(Compare, TheTableHasARowPerModelWithMeansAndConfidenceIntervals) {
  testing::TempDir dir;
  Sweep s;
  s.name = "compare-short";
  s.scenario = "/nowhere/short.xml";
  s.seeds = {1, 2};
  s.varied = {{"model.name", {"null", "frontier"}, "--models"}};
  testing::write_file(dir / "sweep.xml", to_xml(s));
  const std::vector<SweepEpisode> e = expand_grid(s);
  const double coverages[] = {0.1, 0.3, 0.6, 0.6};
  for (std::size_t i = 0; i < e.size(); ++i) {
    std::filesystem::create_directories(dir / e[i].folder);
    nlohmann::json m{{"status", "completed"}, {"coverage_final", coverages[i]}, {"map_accuracy", 0.9},
                     {"map_false_free_m2", 0.25}, {"path_length_m", 2.0}};
    testing::write_file(dir / e[i].folder / "metrics.json", m.dump());
  }
  const std::string table = comparison_table(dir.path());
  EXPECT_EQ(table.rfind("| model.name | episodes | coverage_final | time_to_coverage_0.5_s | time_to_coverage_0.8_s | "
                        "map_accuracy | map_false_free_m2 | path_length_m |",
                        0),
            0u)
      << table;
  // null: mean 0.2, sd 0.1414, t(0.975, 1) 12.71: [-1.07, 1.47]; frontier: no spread
  EXPECT_NE(table.find("\n| null | 2/2 | 0.2 [-1.07, 1.47] | n/a | n/a | 0.9 [0.9, 0.9] | 0.25 [0.25, 0.25] | 2 [2, 2] |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("\n| frontier | 2/2 | 0.6 [0.6, 0.6] |"), std::string::npos) << table;
  // paired with null by seed: +0.5 and +0.3, mean 0.4, sd 0.1414: [-0.871, 1.67]
  const std::size_t paired = table.find("\nDifference from null, seed by seed");
  ASSERT_NE(paired, std::string::npos) << table;
  EXPECT_NE(table.find("\n| frontier | 2 | 0.4 [-0.871, 1.67] | n/a | n/a | 0 [0, 0] |", paired), std::string::npos) << table;
  EXPECT_EQ(table.find("\n| null | 2 |", paired), std::string::npos) << table;  // the reference has no row
}

TEST(Compare, OneModelHasNoPairedTable) {
  testing::TempDir dir;
  Sweep s;
  s.name = "compare-short";
  s.scenario = "/nowhere/short.xml";
  s.seeds = {1};
  s.varied = {{"model.name", {"null"}, "--models"}};
  testing::write_file(dir / "sweep.xml", to_xml(s));
  const SweepEpisode e = expand_grid(s).front();
  std::filesystem::create_directories(dir / e.folder);
  testing::write_file(dir / e.folder / "metrics.json", nlohmann::json{{"status", "completed"}, {"coverage_final", 0.5}}.dump());
  const std::string table = comparison_table(dir.path());
  EXPECT_NE(table.find("\n| null | 1/1 | 0.5 |"), std::string::npos) << table;
  EXPECT_EQ(table.find("Difference from"), std::string::npos) << table;
}

}  // namespace
}  // namespace experiments
