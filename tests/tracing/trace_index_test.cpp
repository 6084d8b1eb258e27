#include "tracing/trace_index.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace tracing {
namespace {

TraceIndex two_frames() {
  TraceIndex index;
  index.trace = "trace.jsonl.zst";
  FrameInfo a;
  a.bytes = 100, a.raw_bytes = 900, a.lines = 10, a.t_first = 0, a.t_min = 0, a.t_max = 1990;
  a.posts["physical"] = {281474976710657u, 281474976710700u};
  FrameInfo b = a;
  b.offset = 100, b.first_line = 10, b.t_first = 2000, b.t_min = 1990, b.t_max = 3990;
  b.posts.clear();
  index.frames = {a, b};
  return index;
}

TEST(TraceIndex, RoundTripsThroughItsJson) {
  const TraceIndex index = two_frames();
  EXPECT_EQ(parse_index(to_json(index)), index);
  EXPECT_EQ(index.bytes(), 200u);
  EXPECT_EQ(index.lines(), 20u);
  EXPECT_EQ(index.raw_bytes(), 1800u);
}

TEST(TraceIndex, KnowsWhichFrameHoldsAPost) {
  const TraceIndex index = two_frames();
  EXPECT_TRUE(index.frames[0].holds_post(281474976710690u));
  EXPECT_FALSE(index.frames[0].holds_post(281474976710701u));
  EXPECT_FALSE(index.frames[1].holds_post(281474976710690u));
}

TEST(TraceIndex, RefusesFramesThatDoNotFollowEachOther) {
  std::string json = to_json(two_frames());
  json.replace(json.find("\"offset\":100"), 12, "\"offset\":101");
  EXPECT_THROW(parse_index(json), std::invalid_argument);
}

TEST(TraceIndex, RefusesOtherFilesAndVersions) {
  EXPECT_THROW(parse_index("not json"), std::invalid_argument);
  EXPECT_THROW(parse_index(R"({"format":"other"})"), std::invalid_argument);
  std::string json = to_json(two_frames());
  json.replace(json.find("\"version\":1"), 11, "\"version\":9");
  EXPECT_THROW(parse_index(json), std::invalid_argument);
  json = to_json(two_frames());
  json.replace(json.find("\"trace.jsonl.zst\""), 17, "\"../x\"");
  EXPECT_THROW(parse_index(json), std::invalid_argument);
}

}  // namespace
}  // namespace tracing
