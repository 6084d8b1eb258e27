#include "tracing/item_post.hpp"

#include <gtest/gtest.h>

#include "tracing_test_support.hpp"

namespace tracing {
namespace {

using namespace tracing::testing;

TEST(ItemPost, ReadsTheDocumentedFields) {
  const std::string text =
      R"({"t":2500,"ws":"mission","ev":"post","id":562949953421317,"type":"novelty_mission_percept","by":"novelty_detector",)"
      R"("activation":0.8125,"salience":0.5,"signal":"novelty","from":[562949953421313,281474976710661],)"
      R"("j":[[1.5,-2.25,0],[3,4]],"data":{"from":[7]}})";
  const std::optional<ItemPost> p = parse_post(text);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->id, 562949953421317u);
  EXPECT_EQ(p->t, 2500);
  EXPECT_EQ(p->workspace, "mission");
  EXPECT_EQ(p->type, "novelty_mission_percept");
  EXPECT_EQ(p->by, "novelty_detector");
  EXPECT_DOUBLE_EQ(p->activation, 0.8125);
  EXPECT_EQ(p->signal, "novelty");
  EXPECT_EQ(p->from, (std::vector<std::uint64_t>{562949953421313u, 281474976710661u}));  // not data's "from"
  ASSERT_EQ(p->j.size(), 2u);
  EXPECT_EQ(p->j[0], (std::array<double, 3>{1.5, -2.25, 0.0}));
  EXPECT_EQ(p->j[1], (std::array<double, 3>{3.0, 4.0, 0.0}));
}

TEST(ItemPost, ANullActivationIsZeroAndNoSignalIsEmpty) {
  const std::optional<ItemPost> p = parse_post(
      R"({"t":0,"ws":"physical","ev":"post","id":1,"type":"raw_sonar_range","by":"sensory_motor_services","activation":null,"from":[],"j":[]})");
  ASSERT_TRUE(p);
  EXPECT_EQ(p->activation, 0.0);
  EXPECT_TRUE(p->signal.empty());
  EXPECT_TRUE(p->from.empty());
}

TEST(ItemPost, OtherLinesAreNotPostsAndAPostWithoutItsFieldsIsAnError) {
  EXPECT_FALSE(parse_post(R"({"t":0,"ws":"physical","ev":"win","id":1})"));
  EXPECT_FALSE(parse_post("not json"));
  try {
    parse_post(R"({"t":40,"ws":"physical","ev":"post","id":3,"type":"x","activation":0.5,"from":[],"j":[]})");
    FAIL() << "a post without its producer was read";
  } catch (const TraceError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with("the post of item 3 at t = 40 ms: expected the documented fields")) << e.what();
  }
}

TEST(ItemPost, ReadPostFindsItThroughTheIndexAndNamesTheFileOnError) {
  TempDir dir;
  write_trace(dir.path(), {post(0, "physical", 1, "raw_bumper_contact", "sensory_motor_services", ""),
                           post(10, "physical", 3, "bumper_single_percept", "bumper_preprocessor", "1", 0.6),
                           line(20, "physical", "post", ",\"id\":4,\"type\":\"t\",\"from\":[]")});
  const TraceReader trace(dir.path());
  const std::optional<ItemPost> p = read_post(trace, 3);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->from, std::vector<std::uint64_t>{1});
  EXPECT_FALSE(read_post(trace, 2));
  try {
    read_post(trace, 4);
    FAIL() << "a post without its fields was read";
  } catch (const TraceError& e) {
    EXPECT_TRUE(std::string(e.what()).starts_with(trace.trace_path().string() + ": the post of item 4 at t = 20 ms")) << e.what();
  }
}

}  // namespace
}  // namespace tracing
