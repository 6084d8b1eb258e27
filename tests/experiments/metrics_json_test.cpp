// metrics.json: every field the brief asks for, in a fixed order, nulls where there is no data.
#include <algorithm>

#include <nlohmann/json.hpp>

#include <gtest/gtest.h>

#include "experiments/metrics.hpp"

namespace experiments {
namespace {

EpisodeMetrics sample_metrics() {
  EpisodeMetrics m;
  m.status = "completed";
  m.message = "ran for 20 s";
  m.scenario = "short";
  m.seed = 7;
  m.model = "curiosity";
  m.world = "office";
  m.mode = "lockstep";
  m.workers = 1;
  m.sim_time_s = 20.0;
  m.wall_time_s = 3.5;
  m.steps = 10000;
  m.cycles = 2000;
  m.reachable_area_m2 = 80.25;
  m.coverage_final = 0.125;
  m.map.false_free_m2 = 0.5;
  m.map.false_occupied_m2 = 1.25;
  m.map.accuracy = 0.96;
  m.odometry_error_final_m = 0.2;
  m.odometry_error_max_m = 0.3;
  m.time_to_coverage_s = {{0.5, 12.0}, {0.8, std::nullopt}};
  m.path_length_m = 4.5;
  m.bumper_events = 2;
  m.bump_max_duration_s = 0.25;
  m.reflex_latency = summarize_latencies({0.0, 2.0});
  m.avoidance_latency = {2, 3.0, 4.0, 4.0};
  cera::AgentCounts counts;
  counts.core_cycles = 200;
  counts.physical.posted = 1234;
  counts.mission.wins = 56;
  m.counts = counts;
  m.video.enabled = true;
  m.video.written = true;
  m.video.frames = 600;
  m.warnings = {"a warning"};
  return m;
}

TEST(MetricsJson, HoldsEveryFieldInOrder) {
  const nlohmann::ordered_json j = nlohmann::ordered_json::parse(to_json(sample_metrics()));
  std::vector<std::string> keys;
  for (const auto& [key, value] : j.items()) keys.push_back(key);
  EXPECT_EQ(keys, (std::vector<std::string>{"status", "message", "scenario", "seed", "model", "world", "mode",
                                            "workers", "sim_time_s", "wall_time_s", "steps", "cycles", "cycles_due",
                                            "reachable_area_m2", "coverage_final", "map_false_free_m2",
                                            "map_false_occupied_m2", "map_accuracy", "odometry_error_m", "time_to_coverage_s",
                                            "path_length_m", "bumper_events", "bump_max_duration_s",
                                            "reflex_latency_ms", "avoidance_latency_ms", "counts", "video", "video_error",
                                            "warnings", "expectations"}));
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["coverage_final"], 0.125);
  EXPECT_EQ(j["time_to_coverage_s"]["0.5"], 12.0);
  EXPECT_TRUE(j["time_to_coverage_s"]["0.8"].is_null());
  EXPECT_EQ(j["reflex_latency_ms"]["p50"], 0.0);
  EXPECT_EQ(j["reflex_latency_ms"]["p99"], 2.0);
  EXPECT_EQ(j["reflex_latency_ms"]["max"], 2.0);
  EXPECT_EQ(j["reflex_latency_ms"]["count"], 2);
  EXPECT_EQ(j["avoidance_latency_ms"]["p99"], 4.0);
  EXPECT_EQ(j["avoidance_latency_ms"]["count"], 2);
  EXPECT_EQ(j["map_false_free_m2"], 0.5);
  EXPECT_EQ(j["map_false_occupied_m2"], 1.25);
  EXPECT_EQ(j["map_accuracy"], 0.96);
  EXPECT_EQ(j["odometry_error_m"]["final"], 0.2);
  EXPECT_EQ(j["odometry_error_m"]["max"], 0.3);
  EXPECT_EQ(j["counts"]["core_cycles"], 200);
  EXPECT_EQ(j["counts"]["physical"]["posted"], 1234);
  EXPECT_EQ(j["counts"]["mission"]["wins"], 56);
  EXPECT_EQ(j["video"]["frames"], 600);
  EXPECT_TRUE(j["video_error"].is_null());
  EXPECT_EQ(j["warnings"][0], "a warning");
}

TEST(MetricsJson, ExpectationsAreListedWithTheirMeasuredValueBoundAndMargin) {
  EpisodeMetrics m = sample_metrics();
  m.expectations.push_back({"bumper_events <= 3", "s.xml:9", 5.0, 3.0, false, -2.0, "bumper_events = 5"});
  m.expectations.push_back({"every bumper press answered", "s.xml:10", std::nullopt, 20.0, false, std::nullopt, "none"});
  const nlohmann::json x = nlohmann::json::parse(to_json(m))["expectations"];
  ASSERT_EQ(x.size(), 2u);
  EXPECT_EQ(x[0].dump(), "{\"at\":\"s.xml:9\",\"bound\":3.0,\"expectation\":\"bumper_events <= 3\",\"margin\":-2.0,"
                         "\"measured\":5.0,\"note\":\"bumper_events = 5\",\"passed\":false}");
  EXPECT_TRUE(x[1]["measured"].is_null());
  EXPECT_TRUE(x[1]["margin"].is_null());
}

TEST(MetricsJson, MetricValuesAreFoundByTheirDottedPath) {
  const std::string json = to_json(sample_metrics());
  const nlohmann::json j = nlohmann::json::parse(json);
  EXPECT_EQ(metric_value(json, "bumper_events"), j["bumper_events"].get<double>());
  EXPECT_EQ(metric_value(json, "reflex_latency_ms.max"), j["reflex_latency_ms"]["max"].get<double>());
  EXPECT_EQ(metric_value(json, "counts.physical.evicted"), j["counts"]["physical"]["evicted"].get<double>());
  EXPECT_EQ(metric_value(json, "time_to_coverage_s.0.5"), j["time_to_coverage_s"]["0.5"].get<double>());
  EXPECT_FALSE(metric_value(json, "time_to_coverage_s.0.8").has_value());  // never reached: null
  for (const char* bad : {"", "counts", "status", "counts.physical", "bumper_events.x", "no_such_metric"}) {
    EXPECT_THROW(metric_value(json, bad), std::invalid_argument) << bad;
  }
  const std::vector<std::string> paths = metric_paths();
  EXPECT_NE(std::find(paths.begin(), paths.end(), "counts.mismatch_percepts"), paths.end());
  EXPECT_EQ(std::find(paths.begin(), paths.end(), "wall_time_s"), paths.end());
}

TEST(MetricsJson, MissingDataIsNull) {
  EpisodeMetrics m = sample_metrics();
  m.reflex_latency = summarize_latencies({});
  m.counts.reset();
  m.video.error = "render_error: no GL";
  const nlohmann::json j = nlohmann::json::parse(to_json(m));
  EXPECT_TRUE(j["reflex_latency_ms"]["p50"].is_null());
  EXPECT_TRUE(j["reflex_latency_ms"]["max"].is_null());
  EXPECT_EQ(j["reflex_latency_ms"]["count"], 0);
  EXPECT_TRUE(j["counts"].is_null());
  EXPECT_EQ(j["video_error"], "render_error: no GL");
}

TEST(MetricsJson, EndsWithANewlineAndIsTheSameForTheSameMetrics) {
  const std::string a = to_json(sample_metrics());
  EXPECT_EQ(a.back(), '\n');
  EXPECT_EQ(a, to_json(sample_metrics()));
}

}  // namespace
}  // namespace experiments

namespace experiments {
namespace {

TEST(CycleShortfall, WarnsBelowNinetyPercentOfTheCyclesDue) {
  EXPECT_EQ(cycle_shortfall(500, 500), std::nullopt);
  EXPECT_EQ(cycle_shortfall(450, 500), std::nullopt);
  EXPECT_EQ(cycle_shortfall(0, 0), std::nullopt);
  EXPECT_EQ(cycle_shortfall(111, 500),
            "CERA ran 111 of the 500 cycles due (22%): the machine could not keep up (fewer workers, --mode lockstep, "
            "or a lower realtime_factor)");
  EXPECT_TRUE(cycle_shortfall(449, 500).has_value());
}

}  // namespace
}  // namespace experiments
