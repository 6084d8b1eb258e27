// metrics.json: every field the brief asks for, in a fixed order, nulls where there is no data.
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
  m.time_to_coverage_s = {{0.5, 12.0}, {0.8, std::nullopt}};
  m.path_length_m = 4.5;
  m.bumper_events = 2;
  m.bump_max_duration_s = 0.25;
  m.reflex_latency = summarize_latencies({0.0, 2.0});
  m.other_reflexes = 3;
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
                                            "workers", "sim_time_s", "wall_time_s", "steps", "cycles",
                                            "reachable_area_m2", "coverage_final", "time_to_coverage_s",
                                            "path_length_m", "bumper_events", "bump_max_duration_s",
                                            "reflex_latency_ms", "other_reflexes", "counts", "video", "video_error",
                                            "warnings"}));
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["coverage_final"], 0.125);
  EXPECT_EQ(j["time_to_coverage_s"]["0.5"], 12.0);
  EXPECT_TRUE(j["time_to_coverage_s"]["0.8"].is_null());
  EXPECT_EQ(j["reflex_latency_ms"]["p50"], 0.0);
  EXPECT_EQ(j["reflex_latency_ms"]["p99"], 2.0);
  EXPECT_EQ(j["reflex_latency_ms"]["max"], 2.0);
  EXPECT_EQ(j["reflex_latency_ms"]["count"], 2);
  EXPECT_EQ(j["counts"]["core_cycles"], 200);
  EXPECT_EQ(j["counts"]["physical"]["posted"], 1234);
  EXPECT_EQ(j["counts"]["mission"]["wins"], 56);
  EXPECT_EQ(j["video"]["frames"], 600);
  EXPECT_TRUE(j["video_error"].is_null());
  EXPECT_EQ(j["warnings"][0], "a warning");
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
