// Expectations checked at the end of whole episodes (label "episode"): each kind measured,
// metrics.json listing each with its measured value, bound and margin, and a failing one
// ending a completed episode as failed_expectations (exit code 4).
#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments/episode.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

// A short lockstep episode in the office with `expectations`, into `dir`.
EpisodeResult run_with(const std::filesystem::path& dir, const std::string& expectations, double seconds = 3.0,
                       const std::string& extra = "") {
  const Scenario s = testing::parse("<scenario name=\"expect\">\n"
                                    "  <world mjcf=\"../models/mjcf/worlds/office.xml\"/>\n"
                                    "  <run duration_s=\"" + std::to_string(seconds) + "\" seed=\"5\"/>\n"
                                    "  <video enabled=\"false\"/>\n" + extra +
                                    "  <expectations>\n" + expectations + "  </expectations>\n</scenario>");
  EpisodeOptions o;
  o.out_dir = dir;
  return run_episode(s, o);
}

nlohmann::json expectations_of(const std::filesystem::path& dir) {
  return nlohmann::json::parse(testing::read_file(dir / "metrics.json"))["expectations"];
}

TEST(EpisodeExpectations, PassingOnesLeaveTheEpisodeCompletedAndAreListedWithTheirMargins) {
  testing::TempDir dir;
  const EpisodeResult r = run_with(dir.path(),
                                   "    <metric path=\"sim_time_s\" min=\"2.5\" max=\"3.5\"/>\n"
                                   "    <metric path=\"bumper_events\" max=\"0\"/>\n"
                                   "    <coverage at_least=\"0\" by_s=\"2\"/>\n"
                                   "    <post type=\"body_state\" ws=\"physical\" after_s=\"1\" within_s=\"0.5\"/>\n");
  ASSERT_EQ(r.status, EpisodeStatus::completed) << r.metrics.message;
  EXPECT_EQ(exit_code(r.status), 0);
  const nlohmann::json x = expectations_of(dir.path());
  ASSERT_EQ(x.size(), 4u);
  EXPECT_EQ(x[0]["expectation"], "2.5 <= sim_time_s <= 3.5");
  EXPECT_EQ(x[0]["at"], "test.xml:6");
  EXPECT_EQ(x[0]["passed"], true);
  EXPECT_EQ(x[0]["measured"], 3.0);
  EXPECT_EQ(x[0]["margin"], 0.5);
  EXPECT_EQ(x[1]["expectation"], "bumper_events <= 0");
  EXPECT_EQ(x[1]["measured"], 0.0);
  EXPECT_EQ(x[1]["bound"], 0.0);
  EXPECT_EQ(x[1]["margin"], 0.0);
  EXPECT_EQ(x[2]["expectation"], "coverage >= 0 by t = 2 s");
  EXPECT_EQ(x[2]["passed"], true);
  EXPECT_GT(x[2]["measured"].get<double>(), 0.0);  // the sonar has mapped something by then
  EXPECT_EQ(x[3]["passed"], true);
  EXPECT_GE(x[3]["measured"].get<double>(), 0.0);  // the delay after t = 1 s
  EXPECT_LE(x[3]["measured"].get<double>(), 0.1);  // the body state is posted every cycle
  EXPECT_EQ(x[3]["bound"], 0.5);
}

TEST(EpisodeExpectations, AFailingOneEndsTheEpisodeAsFailedExpectationsAndSaysByHowMuch) {
  testing::TempDir dir;
  const EpisodeResult r = run_with(dir.path(),
                                   "    <metric path=\"sim_time_s\" max=\"2\"/>\n"
                                   "    <metric path=\"steps\" min=\"1\"/>\n"
                                   "    <coverage at_least=\"0.99\"/>\n");
  EXPECT_EQ(r.status, EpisodeStatus::failed_expectations);
  EXPECT_EQ(exit_code(r.status), 4);
  const nlohmann::json m = nlohmann::json::parse(testing::read_file(dir / "metrics.json"));
  EXPECT_EQ(m["status"], "failed_expectations");
  const std::string message = m["message"];
  EXPECT_EQ(message.rfind("2 of 3 expectations failed: sim_time_s <= 2 (sim_time_s = 3, off by 1; test.xml:6); "
                          "coverage >= 0.99 at the end (coverage ",
                          0),
            0u)
      << message;
  const nlohmann::json x = m["expectations"];
  EXPECT_EQ(x[0]["passed"], false);
  EXPECT_EQ(x[0]["margin"], -1.0);
  EXPECT_EQ(x[1]["passed"], true);
  EXPECT_EQ(x[2]["passed"], false);
  EXPECT_LT(x[2]["margin"].get<double>(), 0.0);
  EXPECT_NEAR(x[2]["measured"].get<double>() - 0.99, x[2]["margin"].get<double>(), 1e-12);
  // the rest of the folder is written as for any episode
  EXPECT_TRUE(std::filesystem::exists(dir / "trace.jsonl.zst"));
  EXPECT_TRUE(std::filesystem::exists(dir / "coverage.csv"));
}

TEST(EpisodeExpectations, APostExpectationCanNameThePostingProcessor) {
  testing::TempDir dir;
  const EpisodeResult r = run_with(dir.path(),
                                   "    <post type=\"body_state\" by=\"link:physical\" after_s=\"1\" within_s=\"0.5\"/>\n"
                                   "    <post type=\"body_state\" by=\"sonar_predictor_3\"/>\n");
  EXPECT_EQ(r.status, EpisodeStatus::failed_expectations);
  const nlohmann::json x = expectations_of(dir.path());
  ASSERT_EQ(x.size(), 2u);
  // body states reach the mission workspace through the physical workspace's link
  EXPECT_EQ(x[0]["expectation"], "a post of type body_state by link:physical within 0.5 s of t = 1 s");
  EXPECT_EQ(x[0]["passed"], true) << x[0].dump();
  EXPECT_LE(x[0]["measured"].get<double>(), 0.1);
  EXPECT_EQ(x[1]["expectation"], "a post of type body_state by sonar_predictor_3 after t = 0 s");
  EXPECT_EQ(x[1]["passed"], false) << x[1].dump();
  EXPECT_EQ(x[1]["note"], "no such post after t = 0 s");
}

TEST(EpisodeExpectations, WhatCannotBeMeasuredFails) {
  testing::TempDir dir;
  const EpisodeResult r = run_with(dir.path(),
                                   "    <bump_reflex/>\n"                         // no bumper press at all
                                   "    <metric path=\"reflex_latency_ms.max\" max=\"20\"/>\n"  // null
                                   "    <post type=\"no_such_item\"/>\n");
  EXPECT_EQ(r.status, EpisodeStatus::failed_expectations);
  const nlohmann::json x = expectations_of(dir.path());
  for (const nlohmann::json& e : x) {
    EXPECT_EQ(e["passed"], false) << e.dump();
    EXPECT_TRUE(e["measured"].is_null()) << e.dump();
    EXPECT_TRUE(e["margin"].is_null()) << e.dump();
  }
  EXPECT_EQ(x[0]["note"], "no bumper press in the interval");
  EXPECT_EQ(x[1]["note"], "reflex_latency_ms.max is null (nothing was measured)");
  EXPECT_EQ(x[2]["note"], "no such post after t = 0 s");
}

TEST(EpisodeExpectations, ABumpIsAnsweredByTheReflexWithinTheBound) {
  // facing the corridor's north wall and pushed into it at t = 1 s (as a scripted event)
  testing::TempDir dir;
  const std::string setup = "  <start x=\"1.5\" y=\"0.3\" theta=\"1.5707963267948966\"/>\n"
                            "  <events>\n    <push at_s=\"1\" fx=\"0\" fy=\"400\" duration_ms=\"400\"/>\n  </events>\n";
  const EpisodeResult r = run_with(dir.path(),
                                   "    <bump_reflex within_ms=\"20\" after_s=\"1\"/>\n"
                                   "    <bump_reflex after_s=\"3.5\"/>\n"  // none pressed since
                                   "    <metric path=\"bumper_events\" min=\"1\"/>\n",
                                   4.0, setup);
  const nlohmann::json x = expectations_of(dir.path());
  EXPECT_EQ(x[0]["passed"], true) << x[0].dump();
  EXPECT_GE(x[0]["measured"].get<double>(), 0.0);
  EXPECT_LE(x[0]["measured"].get<double>(), 20.0);
  EXPECT_EQ(x[0]["margin"].get<double>(), 20.0 - x[0]["measured"].get<double>());
  EXPECT_EQ(x[0]["note"].get<std::string>().rfind("1 press, slowest answer ", 0), 0u) << x[0].dump();
  EXPECT_EQ(x[1]["passed"], false) << x[1].dump();
  EXPECT_EQ(x[1]["note"], "no bumper press in the interval");
  EXPECT_EQ(x[2]["passed"], true);
  EXPECT_EQ(r.status, EpisodeStatus::failed_expectations);
}

}  // namespace
}  // namespace experiments
