#include "tracing/item_post.hpp"

#include <cmath>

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

// The same bits, signs of zero included.
bool same(double a, double b) { return std::signbit(a) == std::signbit(b) && (a == b || (std::isnan(a) && std::isnan(b))); }

void expect_same_post(const ItemPost& got, const ItemPost& want) {
  EXPECT_EQ(got.id, want.id);
  EXPECT_EQ(got.t, want.t);
  EXPECT_EQ(got.workspace, want.workspace);
  EXPECT_EQ(got.type, want.type);
  EXPECT_EQ(got.by, want.by);
  EXPECT_TRUE(same(got.activation, want.activation)) << got.activation << " vs " << want.activation;
  EXPECT_EQ(got.signal, want.signal);
  EXPECT_EQ(got.from, want.from);
  ASSERT_EQ(got.j.size(), want.j.size());
  for (std::size_t i = 0; i < got.j.size(); ++i) {
    for (std::size_t k = 0; k < 3; ++k) EXPECT_TRUE(same(got.j[i][k], want.j[i][k])) << i << "," << k;
  }
}

void expect_as_reference(const std::string& text) {
  SCOPED_TRACE(text);
  // what parse_post answered before it read lines itself: nlohmann's document, field by field
  std::optional<ItemPost> want;
  std::string refused;
  try {
    want = detail::parse_post_json(text);
  } catch (const TraceError& e) {
    refused = e.what();
  }
  std::optional<ItemPost> got;
  try {
    got = parse_post(text);
  } catch (const TraceError& e) {
    EXPECT_EQ(e.what(), refused) << "read otherwise than by nlohmann's document";
    return;
  }
  ASSERT_TRUE(refused.empty()) << "a line that nlohmann's reading refuses was read";
  ASSERT_TRUE(want);
  ASSERT_TRUE(got);
  expect_same_post(*got, *want);
}

TEST(ItemPost, ReadsEveryLineAsNlohmannsDocumentDoes) {
  const std::string head = R"({"t":70,"ws":"mission","ev":"post","id":12,)";
  for (const std::string rest : {
           // the plain shape, a payload with keys of the same names, nested arrays and literals
           R"("type":"a","by":"b","activation":0.1,"from":[3,4],"j":[[1,2,3]],"data":{"from":[9],"j":[[7]],"signal":"x","ok":true,"n":null,"f":false}})",
           // numbers as nlohmann stores them: integers, "-0", exponents, long fractions
           R"("type":"a","by":"b","activation":-0,"from":[],"j":[[-0,0.0,-0.0]]})",
           R"("type":"a","by":"b","activation":1,"from":[18446744073709551615],"j":[[1e2,-2.5E-3,12345678901234567890]]})",
           R"("type":"a","by":"b","activation":0.30000000000000004441,"from":[],"j":[[9007199254740993,-9223372036854775808,1e-320]]})",
           R"("type":"a","by":"b","activation":-9223372036854775809,"from":[],"j":[[0.1,0.2]]})",
           // a referent longer than three, an empty one, a null in one, a non-number activation
           R"("type":"a","by":"b","activation":"high","from":[],"j":[[1,2,3,4],[],[null,5]]})",
           R"("type":"a","by":"b","activation":{"x":[1,{"y":2}]},"signal":"novelty","from":[1],"j":[]})",
           // escapes and non-ASCII text (read by the fallback), whitespace
           R"("type":"a\"q","by":"b\u00e9","activation":0.5,"from":[],"j":[]})",
           "\"type\":\"caf\xc3\xa9\",\"by\":\"b\",\"activation\":0.5,\"from\":[],\"j\":[]}",
           R"("type":"a", "by" : "b" ,"activation": 0.5 ,"from":[ 1 , 2 ],"j":[ [ 1 , 2 ] ] } )",
           // a key twice: the last one counts
           R"("type":"a","by":"b","activation":0.5,"from":[1],"from":[2],"j":[]})",
           // what nlohmann refuses: bad numbers, missing fields, wrong types, trailing text
           R"("type":"a","by":"b","activation":01,"from":[],"j":[]})",
           R"("type":"a","by":"b","activation":0.5,"from":[-1],"j":[]})",
           R"("type":"a","by":"b","activation":0.5,"from":[1.5],"j":[]})",
           R"("type":"a","by":"b","activation":0.5,"from":[],"j":[1]})",
           R"("type":"a","by":"b","activation":0.5,"from":[],"j":[]}x)",
           R"("type":"a","by":"b","activation":0.5,"from":[],"j":[],"data":{"k":tru}})",
           R"("type":"a","by":"b","activation":0.5,"from":[],"j":[],"data":"open})",
           R"("type":"a","by":"b","from":[],"j":[]})",
           R"("type":"a","by":7,"activation":0.5,"from":[],"j":[]})",
           R"("type":"a","by":"b","activation":0.5,"signal":1,"from":[],"j":[]})",
           R"("type":"a","by":"b","activation":1e999,"from":[],"j":[]})",
       }) {
    expect_as_reference(head + rest);
  }
}

// parse_post_fields reads the trace writer's own lines (the payload "data" last) as parse_post
// does, without looking at the payload; anything else goes to parse_post.
TEST(ItemPost, TheWritersOwnLinesAreReadUpToTheirPayloadAsParsePostReadsThem) {
  const std::string head = R"({"t":70,"ws":"mission","ev":"post","id":12,)";
  for (const std::string rest : {
           R"("type":"a","by":"b","activation":0.1,"salience":0.5,"from":[3,4],"j":[[1,2,3]],"data":{"from":[9],"j":[[7]],"signal":"x"}})",
           R"("type":"a","by":"b","activation":0.30000000000000004441,"salience":0.5,"signal":"novelty","from":[],"j":[[-0,1e-320,9007199254740993]],"dims":{"frame":2},"data":{}})",
           R"("type":"a","by":"b","activation":null,"salience":0.5,"from":[18446744073709551615],"j":[],"data":{"n":[1,2]}})",
           // no payload, or the payload before the fields: read whole by parse_post
           R"("type":"a","by":"b","activation":0.5,"from":[1],"j":[[1,2]]})",
           R"("type":"a","by":"b","activation":0.5,"data":{"x":1},"from":[5],"j":[]})",
           // escapes: parse_post's fallback
           R"("type":"a\"q","by":"b","activation":0.5,"from":[],"j":[],"data":{}})",
       }) {
    const std::string text = head + rest;
    SCOPED_TRACE(text);
    const std::optional<ItemPost> want = parse_post(text);
    const std::optional<ItemPost> got = parse_post_fields(text);
    ASSERT_TRUE(want);
    ASSERT_TRUE(got);
    expect_same_post(*got, *want);
  }
  // the payload is not read: a spoiled one is not seen (parse_post refuses the line)
  const std::string spoiled = head + R"("type":"a","by":"b","activation":0.5,"from":[2],"j":[],"data":{"k":tru}})";
  EXPECT_THROW(parse_post(spoiled), TraceError);
  const std::optional<ItemPost> fields = parse_post_fields(spoiled);
  ASSERT_TRUE(fields);
  EXPECT_EQ(fields->from, (std::vector<std::uint64_t>{2}));
  // a post without its fields is parse_post's error
  EXPECT_THROW(parse_post_fields(head + R"("type":"a","activation":0.5,"from":[],"j":[],"data":{}})"), TraceError);
  EXPECT_FALSE(parse_post_fields(R"({"t":0,"ws":"physical","ev":"win","id":1})"));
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
