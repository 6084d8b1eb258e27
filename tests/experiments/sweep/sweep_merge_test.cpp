// A sweep folder's summary (src/experiments/src/sweep_merge.cpp, sweep_summary.cpp,
// sweep_records.cpp, sweep_plots.cpp) from episode folders written by hand: rows, statuses,
// statistics per condition, plots.
#include <sstream>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "sweep_test_support.hpp"

namespace experiments {
namespace {

// A sweep of 2 models x 3 seeds, written into `dir` as `cera sweep` leaves it.
Sweep write_sweep_folder(const std::filesystem::path& dir) {
  Sweep s;
  s.name = "handmade";
  s.scenario = "/nowhere/short.xml";  // --merge does not need the scenario
  s.seeds = {1, 2, 3};
  s.varied = {{"model.name", {"null", "frontier"}, ""}};
  testing::write_file(dir / "sweep.xml", to_xml(s));
  return s;
}

void write_episode(const std::filesystem::path& dir, const std::string& status, double coverage, double wall_s) {
  std::filesystem::create_directories(dir);
  nlohmann::json m;
  m["status"] = status;
  m["message"] = status == "completed" ? "" : "stop requested, at t = 1.5 s";
  m["coverage_final"] = coverage;
  m["time_to_coverage_s"] = {{"0.5", coverage >= 0.5 ? nlohmann::json(4.0) : nlohmann::json(nullptr)}, {"0.8", nullptr}};
  m["path_length_m"] = 10.0 * coverage;
  m["bumper_events"] = 1;
  m["wall_time_s"] = wall_s;
  testing::write_file(dir / "metrics.json", m.dump(2));
  testing::write_file(dir / "coverage.csv", "time_s,coverage\n0,0\n1," + std::to_string(coverage / 2) + "\n2," +
                                                std::to_string(coverage) + "\n");
}

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(testing::read_file(file));
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    bool quoted = false;
    for (char c : line) {
      if (c == '"') {
        quoted = !quoted;
      } else if (c == ',' && !quoted) {
        fields.push_back(field);
        field.clear();
      } else {
        field += c;
      }
    }
    fields.push_back(field);
    rows.push_back(fields);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  EXPECT_NE(it, header.end()) << name;
  return static_cast<std::size_t>(it - header.begin());
}

TEST(SweepMerge, SummaryHasOneRowPerEpisodeWithItsStatusAndMetrics) {
  testing::TempDir dir;
  const Sweep s = write_sweep_folder(dir.path());
  const std::vector<SweepEpisode> e = expand_grid(s);
  write_episode(dir / e[0].folder, "completed", 0.2, 1.0);
  write_episode(dir / e[1].folder, "completed", 0.4, 1.0);
  write_episode(dir / e[2].folder, "interrupted", 0.1, 1.0);
  // e[3]: crashed (only the sweep's record of its process), e[4]: never ran
  std::filesystem::create_directories(dir / e[3].folder);
  testing::write_file(dir / e[3].folder / "exit.json",
                      R"json({"exit_code": 0, "signal": 11, "description": "killed by signal 11 (SIGSEGV)", "reason": ""})json");
  write_episode(dir / e[5].folder, "completed", 0.9, 1.0);

  merge_sweep(dir.path());
  const auto rows = read_csv(dir / "summary.csv");
  ASSERT_EQ(rows.size(), 7u);
  const std::vector<std::string>& h = rows[0];
  EXPECT_EQ(h[0], "episode");
  EXPECT_EQ(h[1], "model.name");
  EXPECT_EQ(h[2], "seed");
  const std::size_t status = column(h, "status"), message = column(h, "message"), coverage = column(h, "coverage_final");
  EXPECT_EQ(rows[1][0], e[0].folder);
  EXPECT_EQ(rows[1][1], "null");
  EXPECT_EQ(rows[1][2], "1");
  EXPECT_EQ(rows[1][status], "completed");
  EXPECT_EQ(rows[1][coverage], "0.2");
  EXPECT_EQ(rows[3][status], "interrupted");
  EXPECT_EQ(rows[3][message], "stop requested, at t = 1.5 s");  // a comma: quoted in the file
  EXPECT_EQ(rows[4][1], "frontier");
  EXPECT_EQ(rows[4][status], "crashed");
  EXPECT_EQ(rows[4][message], "killed by signal 11 (SIGSEGV)");
  EXPECT_EQ(rows[4][coverage], "");
  EXPECT_EQ(rows[5][status], "missing");
  EXPECT_EQ(rows[1][column(h, "time_to_coverage_0.5_s")], "");  // never reached
}

TEST(SweepMerge, AggregateCountsOnlyCompleteEpisodesPerCondition) {
  testing::TempDir dir;
  const Sweep s = write_sweep_folder(dir.path());
  const std::vector<SweepEpisode> e = expand_grid(s);
  write_episode(dir / e[0].folder, "completed", 0.2, 1.0);
  write_episode(dir / e[1].folder, "failed_expectations", 0.4, 1.0);
  write_episode(dir / e[2].folder, "interrupted", 0.9, 1.0);
  for (std::size_t i = 3; i < 6; ++i) write_episode(dir / e[i].folder, "completed", 0.5 + 0.1 * static_cast<double>(i - 3), 2.0);

  merge_sweep(dir.path());
  const auto rows = read_csv(dir / "aggregate.csv");
  ASSERT_EQ(rows.size(), 3u);
  const std::vector<std::string>& h = rows[0];
  EXPECT_EQ(h[0], "model.name");
  EXPECT_EQ(rows[1][0], "null");
  EXPECT_EQ(rows[1][column(h, "episodes")], "3");
  EXPECT_EQ(rows[1][column(h, "complete")], "2");
  EXPECT_NEAR(std::stod(rows[1][column(h, "coverage_final_mean")]), 0.3, 1e-12);
  EXPECT_NEAR(std::stod(rows[1][column(h, "coverage_final_sd")]), std::sqrt(0.02), 1e-12);
  // t(0.975, 1) = 12.7062: the mean 0.3 +- 12.7062 * 0.1414 / sqrt(2)
  EXPECT_NEAR(std::stod(rows[1][column(h, "coverage_final_ci95_low")]), 0.3 - 12.7062 * 0.1, 1e-4);
  EXPECT_NEAR(std::stod(rows[2][column(h, "coverage_final_mean")]), 0.6, 1e-12);
  EXPECT_NEAR(std::stod(rows[2][column(h, "coverage_final_ci95_high")]), 0.6 + 4.3027 * 0.1 / std::sqrt(3.0), 1e-4);
  EXPECT_EQ(rows[1][column(h, "time_to_coverage_0.5_s_n")], "0");
  EXPECT_EQ(rows[1][column(h, "time_to_coverage_0.5_s_mean")], "");
  EXPECT_EQ(rows[2][column(h, "time_to_coverage_0.5_s_n")], "3");
}

TEST(SweepMerge, PairedDifferencesSetEachConditionAgainstTheFirstLevelOfTheFirstParameterSeedBySeed) {
  testing::TempDir dir;
  Sweep s;
  s.name = "fault";
  s.scenario = "/nowhere/short.xml";
  s.seeds = {1, 2, 3};
  s.varied = {{"noise.sonar.dropout_probability", {"0", "0.3"}, ""}, {"model.name", {"null", "curiosity"}, ""}};
  testing::write_file(dir / "sweep.xml", to_xml(s));
  const std::vector<SweepEpisode> e = expand_grid(s);
  ASSERT_EQ(e.size(), 12u);  // conditions (0, null), (0, curiosity), (0.3, null), (0.3, curiosity); seeds inside
  // seeds differ far more than the fault does: the conditions' intervals overlap, the pairs do not
  const double healthy_null[] = {0.2, 0.5, 0.8}, healthy_curiosity[] = {0.3, 0.6, 0.9};
  for (std::size_t k = 0; k < 3; ++k) {
    write_episode(dir / e[k].folder, "completed", healthy_null[k], 1.0);
    write_episode(dir / e[3 + k].folder, "completed", healthy_curiosity[k], 1.0);
    write_episode(dir / e[6 + k].folder, "completed", healthy_null[k] - 0.05 - 0.01 * static_cast<double>(k), 9.0);
  }
  write_episode(dir / e[9].folder, "completed", 0.35, 1.0);   // seed 1: +0.05 against 0.3
  write_episode(dir / e[10].folder, "interrupted", 0.99, 1.0);  // seed 2: not complete, no pair
  write_episode(dir / e[11].folder, "completed", 0.95, 1.0);  // seed 3: +0.05 against 0.9

  merge_sweep(dir.path());
  const auto rows = read_csv(dir / "paired.csv");
  ASSERT_EQ(rows.size(), 3u);  // the two conditions at 0.3; the reference level has no row
  const std::vector<std::string>& h = rows[0];
  EXPECT_EQ(h[0], "noise.sonar.dropout_probability");
  EXPECT_EQ(h[1], "model.name");
  EXPECT_EQ(h[2], "reference");
  EXPECT_EQ(h[3], "pairs");
  EXPECT_EQ(std::find(h.begin(), h.end(), "wall_time_s_diff_mean"), h.end());  // the machine's, not the episode's
  EXPECT_EQ(rows[1][0], "0.3");
  EXPECT_EQ(rows[1][1], "null");
  EXPECT_EQ(rows[1][2], "0");
  EXPECT_EQ(rows[1][3], "3");
  // differences -0.05, -0.06, -0.07: mean -0.06, sd 0.01, t(0.975, 2) = 4.3027
  EXPECT_NEAR(std::stod(rows[1][column(h, "coverage_final_diff_mean")]), -0.06, 1e-12);
  EXPECT_NEAR(std::stod(rows[1][column(h, "coverage_final_diff_sd")]), 0.01, 1e-12);
  EXPECT_NEAR(std::stod(rows[1][column(h, "coverage_final_diff_ci95_high")]), -0.06 + 4.3027 * 0.01 / std::sqrt(3.0), 1e-4);
  EXPECT_LT(std::stod(rows[1][column(h, "coverage_final_diff_ci95_high")]), 0.0);
  // a metric pairs only where both episodes have it: 0.5 is reached by seeds 2 and 3 healthy, by
  // seed 3 alone faulted (0.73); 0.8 by none (these files never have it)
  EXPECT_EQ(rows[1][column(h, "time_to_coverage_0.5_s_diff_n")], "1");
  EXPECT_EQ(rows[1][column(h, "time_to_coverage_0.5_s_diff_mean")], "0");
  EXPECT_EQ(rows[1][column(h, "time_to_coverage_0.8_s_diff_n")], "0");
  EXPECT_EQ(rows[1][column(h, "time_to_coverage_0.8_s_diff_mean")], "");
  // curiosity: seed 2's faulted episode was interrupted, so two pairs, each +0.05
  EXPECT_EQ(rows[2][1], "curiosity");
  EXPECT_EQ(rows[2][3], "2");
  EXPECT_NEAR(std::stod(rows[2][column(h, "coverage_final_diff_mean")]), 0.05, 1e-12);
  EXPECT_NEAR(std::stod(rows[2][column(h, "coverage_final_diff_sd")]), 0.0, 1e-12);
  EXPECT_EQ(rows[2][column(h, "path_length_m_diff_n")], "2");
  // the report's paired table holds the same numbers
  const nlohmann::json d = testing::report_page_data(dir / "report.html");
  ASSERT_EQ(d["paired"].size(), 2u);
  std::size_t coverage = 0;
  while (d["columns"][coverage]["name"] != "coverage_final") ++coverage;
  for (std::size_t p = 0; p < 2; ++p) {
    EXPECT_EQ(d["paired"][p]["values"][1], rows[p + 1][1]);
    EXPECT_EQ(d["paired"][p]["reference"][0], "0");
    EXPECT_EQ(std::to_string(d["paired"][p]["pairs"].get<int>()), rows[p + 1][3]);
    const nlohmann::json& m = d["paired"][p]["metrics"][coverage];  // [n, mean, sd, ci_low, ci_high]
    EXPECT_NEAR(m[1].get<double>(), std::stod(rows[p + 1][column(h, "coverage_final_diff_mean")]), 1e-9);
  }
}

TEST(SweepMerge, WithoutVariedParametersPairedHasOnlyItsHeader) {
  testing::TempDir dir;
  Sweep s;
  s.name = "plain";
  s.scenario = "/nowhere/short.xml";
  s.seeds = {1, 2};
  testing::write_file(dir / "sweep.xml", to_xml(s));
  for (const SweepEpisode& e : expand_grid(s)) write_episode(dir / e.folder, "completed", 0.5, 1.0);
  merge_sweep(dir.path());
  const auto rows = read_csv(dir / "paired.csv");
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0][0], "reference");
}

TEST(SweepMerge, WritesTheCoverageAndFinalCoveragePlots) {
  testing::TempDir dir;
  const Sweep s = write_sweep_folder(dir.path());
  const std::vector<SweepEpisode> e = expand_grid(s);
  for (std::size_t i = 0; i < e.size(); ++i) write_episode(dir / e[i].folder, "completed", 0.1 * static_cast<double>(i + 1), 1.0);
  merge_sweep(dir.path());
  EXPECT_GT(std::filesystem::file_size(dir / "coverage_vs_time.png"), 1000u);
  EXPECT_GT(std::filesystem::file_size(dir / "final_coverage_vs_model.name.png"), 1000u);
}

TEST(SweepMerge, ItsReportHasEachEpisodeWithItsStatusMessageAndLinkAndEachConditionsCI) {
  testing::TempDir dir;
  const Sweep s = write_sweep_folder(dir.path());
  const std::vector<SweepEpisode> e = expand_grid(s);
  write_episode(dir / e[0].folder, "completed", 0.2, 1.0);
  testing::write_file(dir / e[0].folder / "report.html", "<!DOCTYPE html>");
  write_episode(dir / e[1].folder, "completed", 0.4, 1.0);
  write_episode(dir / e[2].folder, "interrupted", 0.1, 1.0);
  std::filesystem::create_directories(dir / e[3].folder);
  testing::write_file(dir / e[3].folder / "exit.json",
                      R"json({"exit_code": 0, "signal": 11, "description": "killed by signal 11 (SIGSEGV)", "reason": ""})json");
  write_episode(dir / e[4].folder, "completed", 0.5, 1.0);
  write_episode(dir / e[5].folder, "completed", 0.7, 1.0);

  merge_sweep(dir.path());
  const nlohmann::json d = testing::report_page_data(dir / "report.html");
  EXPECT_EQ(d["format"], "cera-sweep-report");
  ASSERT_EQ(d["episodes"].size(), 6u);
  EXPECT_EQ(d["episodes"][0]["folder"], e[0].folder);
  EXPECT_TRUE(d["episodes"][0]["report"].get<bool>());
  EXPECT_FALSE(d["episodes"][1]["report"].get<bool>());
  EXPECT_EQ(d["episodes"][2]["status"], "interrupted");
  EXPECT_EQ(d["episodes"][2]["message"], "stop requested, at t = 1.5 s");
  EXPECT_EQ(d["episodes"][3]["status"], "crashed");
  EXPECT_EQ(d["episodes"][3]["message"], "killed by signal 11 (SIGSEGV)");
  // each condition's statistics as aggregate.csv has them
  const auto rows = read_csv(dir / "aggregate.csv");
  const std::vector<std::string>& h = rows[0];
  std::size_t coverage = 0;
  while (d["columns"][coverage]["name"] != "coverage_final") ++coverage;
  ASSERT_EQ(d["conditions"].size(), 2u);
  for (std::size_t c = 0; c < 2; ++c) {
    const nlohmann::json& m = d["conditions"][c]["metrics"][coverage];  // [n, mean, sd, ci_low, ci_high]
    EXPECT_EQ(d["conditions"][c]["values"][0], rows[c + 1][0]);
    EXPECT_EQ(std::to_string(m[0].get<int>()), rows[c + 1][column(h, "coverage_final_n")]);
    EXPECT_NEAR(m[1].get<double>(), std::stod(rows[c + 1][column(h, "coverage_final_mean")]), 1e-9);
    EXPECT_NEAR(m[3].get<double>(), std::stod(rows[c + 1][column(h, "coverage_final_ci95_low")]), 1e-9);
    EXPECT_NEAR(m[4].get<double>(), std::stod(rows[c + 1][column(h, "coverage_final_ci95_high")]), 1e-9);
  }
  std::vector<std::string> plots = d["plots"].get<std::vector<std::string>>();
  EXPECT_NE(std::find(plots.begin(), plots.end(), "coverage_vs_time.png"), plots.end());
  for (const std::string& p : plots) EXPECT_TRUE(std::filesystem::exists(dir / p)) << p;
}

TEST(SweepMerge, AFolderWithoutASweepIsBadInput) {
  testing::TempDir dir;
  EXPECT_EQ(testing::scenario_error([&] { merge_sweep(dir.path()); }),
            (dir / "sweep.xml").string() + ": no sweep here (expected the sweep.xml that `cera sweep` writes)");
}

TEST(SweepMerge, ACompleteResultIsCompletedOrFailedExpectations) {
  testing::TempDir dir;
  write_episode(dir / "a", "completed", 0.5, 1.0);
  write_episode(dir / "b", "failed_expectations", 0.5, 1.0);
  write_episode(dir / "c", "interrupted", 0.5, 1.0);
  write_episode(dir / "d", "model_error", 0.5, 1.0);
  std::filesystem::create_directories(dir / "e");
  testing::write_file(dir / "e/metrics.json", "{\"status\": \"compl");  // torn: not complete
  EXPECT_TRUE(has_complete_result(dir / "a"));
  EXPECT_TRUE(has_complete_result(dir / "b"));
  EXPECT_FALSE(has_complete_result(dir / "c"));
  EXPECT_FALSE(has_complete_result(dir / "d"));
  EXPECT_FALSE(has_complete_result(dir / "e"));
  EXPECT_FALSE(has_complete_result(dir / "none"));
}

}  // namespace
}  // namespace experiments
