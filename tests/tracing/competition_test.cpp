#include "tracing/competition.hpp"

#include <gtest/gtest.h>

#include "tracing_test_support.hpp"

namespace tracing {
namespace {

using namespace tracing::testing;

std::string record(long t, const std::string& ws, unsigned long long winner) {
  return line(t, ws, "competition",
              ",\"threshold\":0.05,\"j\":[[1.5,2,0]],\"winners\":[" + std::to_string(winner) +
                  "],\"candidates\":{\"ping\":{\"n\":12,\"best\":[[" + std::to_string(winner) + ",0.75],[9,0.5]]},"
                  "\"pong\":{\"n\":1,\"best\":[[4,0.25]]}}");
}

TEST(Competition, ParsesARecord) {
  const std::optional<Competition> c = parse_competition(record(2500, "physical", 7));
  ASSERT_TRUE(c);
  EXPECT_EQ(c->t, 2500);
  EXPECT_EQ(c->workspace, "physical");
  EXPECT_DOUBLE_EQ(c->threshold, 0.05);
  ASSERT_EQ(c->context.size(), 1u);
  EXPECT_DOUBLE_EQ(c->context[0][0], 1.5);
  EXPECT_EQ(c->winners, std::vector<std::uint64_t>{7});
  ASSERT_EQ(c->candidates.size(), 2u);
  EXPECT_EQ(c->candidates[0].type, "ping");
  EXPECT_EQ(c->candidates[0].count, 12u);
  ASSERT_EQ(c->candidates[0].best.size(), 2u);
  EXPECT_DOUBLE_EQ(c->candidates[0].best[0].activation, 0.75);
  EXPECT_TRUE(c->won(7));
  EXPECT_FALSE(c->won(9));
  EXPECT_FALSE(parse_competition(line(0, "physical", "win", ",\"winners\":[]")));
  EXPECT_THROW(parse_competition(line(0, "physical", "competition", ",\"winners\":[]")), TraceError);
}

TEST(Competition, NearestIsPerWorkspaceAndTakesTheEarlierOnATie) {
  TempDir dir;
  std::vector<std::string> lines;
  for (long t = 0; t < 10000; t += 10) {
    lines.push_back(record(t, "physical", 1000 + t));
    if (t % 100 == 0) lines.push_back(record(t, "mission", 2000 + t));
  }
  write_trace(dir.path(), lines);
  const TraceReader trace(dir.path());
  const std::vector<Competition> at = competitions_nearest(trace, 4255);
  ASSERT_EQ(at.size(), 2u);
  EXPECT_EQ(at[0].workspace, "physical");
  EXPECT_EQ(at[0].t, 4250);  // 4250 and 4260 are 5 ms away: the earlier
  EXPECT_EQ(at[1].workspace, "mission");
  EXPECT_EQ(at[1].t, 4300);
  EXPECT_EQ(at[1].winners, std::vector<std::uint64_t>{6300});
}

TEST(Competition, NearestLooksFurtherWhenTheFramesAroundHaveNone) {
  TempDir dir;
  std::vector<std::string> lines = {record(100, "physical", 5)};
  for (long t = 0; t < 30000; t += 10) lines.push_back(line(t, "physical", "win", ",\"winners\":[]"));
  write_trace(dir.path(), lines);
  const TraceReader trace(dir.path());
  const std::vector<Competition> at = competitions_nearest(trace, 29000);
  ASSERT_EQ(at.size(), 1u);
  EXPECT_EQ(at[0].t, 100);
}

TEST(Competition, FormatMarksTheWinnersAmongTheCandidates) {
  const std::string text = format_competition(*parse_competition(record(2500, "physical", 7)));
  EXPECT_NE(text.find("physical at t = 2.500 s: threshold 0.05, context (1.5, 2)"), std::string::npos) << text;
  EXPECT_NE(text.find("ping  12 competing: 7 0.75* 9 0.5"), std::string::npos) << text;
  EXPECT_NE(text.find("winners: 7 (ping, 0.75)"), std::string::npos) << text;
}

}  // namespace
}  // namespace tracing
