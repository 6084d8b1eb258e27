// Reflex latency: nearest-rank percentiles, and the bump reflexes picked out of the physics
// loop's records by their stimulus.
#include <gtest/gtest.h>

#include "experiments/metrics.hpp"

namespace experiments {
namespace {

TEST(SummarizeLatencies, NearestRankPercentiles) {
  std::vector<double> values;
  for (int i = 100; i >= 1; --i) values.push_back(i);
  const LatencySummary s = summarize_latencies(values);
  EXPECT_EQ(s.count, 100u);
  EXPECT_EQ(s.p50_ms, 50.0);
  EXPECT_EQ(s.p99_ms, 99.0);
  EXPECT_EQ(s.max_ms, 100.0);

  const LatencySummary three = summarize_latencies({4.0, 2.0, 10.0});
  EXPECT_EQ(three.p50_ms, 4.0);
  EXPECT_EQ(three.p99_ms, 10.0);
  EXPECT_EQ(three.max_ms, 10.0);
}

TEST(SummarizeLatencies, NoDataHasNoPercentiles) {
  const LatencySummary s = summarize_latencies({});
  EXPECT_EQ(s.count, 0u);
  EXPECT_FALSE(s.p50_ms.has_value());
  EXPECT_FALSE(s.p99_ms.has_value());
  EXPECT_FALSE(s.max_ms.has_value());
}

TEST(ReflexLatencies, EachStimulusCountsOnceFromItsTimeToItsFirstCommandBumpsAndAvoidancesApart) {
  const std::vector<robots::ReflexLatency> records{
      {100, 100, 100},  // press at 100, answered in the same step
      {100, 110, 112},  // a later command of the same evasive behavior: not a new latency
      {250, 250, 260},  // a sonar stimulus (avoidance): not a bumper press
      {250, 260, 266},  // the same avoidance's next command
      {400, 400, 410},
  };
  const std::vector<TimeMs> presses{100, 400, 900};  // 900: never answered
  const ReflexLatencies l = reflex_latencies(records, presses);
  EXPECT_EQ(l.bump_ms, (std::vector<double>{0.0, 10.0}));
  EXPECT_EQ(l.avoidance_ms, (std::vector<double>{10.0}));
}

TEST(ReflexLatencies, TheEarliestApplicationWinsWhateverTheRecordOrder) {
  const std::vector<robots::ReflexLatency> records{{50, 60, 70}, {50, 52, 54}};
  EXPECT_EQ(reflex_latencies(records, std::vector<TimeMs>{50}).bump_ms, (std::vector<double>{4.0}));
}

}  // namespace
}  // namespace experiments
