// The trace line format (src/cranium/src/trace_writer.cpp), through a workspace.
#include <cranium/cranium.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <nlohmann/json.hpp>
#include <set>

#include "test_support.hpp"

namespace cranium {
namespace {

using namespace cranium::testing;
using nlohmann::json;

// Counts describe() calls, to prove that no line is formatted when none is wanted.
struct Counted : Payload {
  static constexpr std::string_view kTypeName = "counted";
  static inline std::atomic<int> described{0};
  void describe(JsonWriter& out) const override {
    ++described;
    out.field("x", 1);
  }
};

std::vector<json> parsed(const MemoryTraceSink& sink) {
  std::vector<json> out;
  for (const std::string& line : sink.lines()) out.push_back(json::parse(line));
  return out;
}

std::vector<json> events(const MemoryTraceSink& sink, const std::string& ev) {
  std::vector<json> out;
  for (const json& j : parsed(sink)) {
    if (j["ev"] == ev) out.push_back(j);
  }
  return out;
}

class TraceFormatTest : public ::testing::Test {
 protected:
  AgentClock clock;
  SequentialExecutor executor;
  MemoryTraceSink sink;
  WorkspaceBuilder builder(const std::string& name = "physical") {
    return WorkspaceBuilder(name, clock, executor);
  }
};

TEST_F(TraceFormatTest, PostLineDescribesTheItem) {
  auto ws = builder().set_trace(&sink).set_id(1).accept_external<Ping>("sonar").build();
  clock.advance_to(1500);
  PostOptions o = located(1, 2);
  o.index.set(Dimension("range"), 3.5);
  o.provenance = {7, 9};
  ws->post(Ping(7), o);
  ws->run_cycle();
  const auto lines = sink.lines();
  ASSERT_GE(lines.size(), 1u);
  EXPECT_EQ(lines[0],
            R"({"t":1500,"ws":"physical","ev":"post","id":281474976710657,"type":"ping",)"
            R"("by":"sonar","activation":0.5,"salience":0.5,"from":[7,9],"j":[[1,2,0]],)"
            R"("dims":{"range":3.5},"data":{"n":7}})");  // indexed at "t": no "time"
}

TEST_F(TraceFormatTest, PostLineGivesTheIndexTimeWhenItDiffersFromTheLineTime) {
  auto ws = builder().set_trace(&sink).accept_external<Ping>().build();
  clock.advance_to(1500);
  PostOptions o;
  o.index.set_time(1200);  // e.g. a reading taken before it was posted
  ws->post(Ping(1), o);
  ws->run_cycle();
  const auto posts = events(sink, "post");
  ASSERT_EQ(posts.size(), 1u);
  EXPECT_EQ(posts[0]["t"], 1500);
  EXPECT_EQ(posts[0]["time"], 1200);
  ASSERT_TRUE(ws->find(posts[0]["id"].get<ItemId>()));
  EXPECT_EQ(ws->find(posts[0]["id"].get<ItemId>())->item->index.time(), 1200);
}

TEST_F(TraceFormatTest, SignalIsWrittenOnlyWhenThereIsOne) {
  auto ws = builder().set_trace(&sink).accept_external<Ping>().accept_external<Mismatch>().build();
  ws->post(Ping());
  ws->post(Mismatch());
  ws->run_cycle();
  const auto posts = events(sink, "post");
  ASSERT_EQ(posts.size(), 2u);
  EXPECT_FALSE(posts[0].contains("signal"));
  EXPECT_EQ(posts[1]["signal"], "mismatch");
  EXPECT_EQ(posts[1]["activation"], 0.75);
  EXPECT_EQ(posts[1]["data"], json::object());
  EXPECT_EQ(posts[1]["j"], json::array());
  EXPECT_FALSE(posts[1].contains("dims"));
}

TEST_F(TraceFormatTest, ContextCommandWritesTheCommandAndEveryItemsNewActivation) {
  auto ws = builder().set_trace(&sink).accept_external<Ping>().build();
  ws->post(Ping(1), located(0, 0));
  ws->post(Ping(2), located(4, 0));
  ws->run_cycle();
  clock.advance_to(2000);
  ContextCommand c = focus_on(1, 0, Kernel{Kernel::Shape::gaussian, 2.0});
  c.weights.time = 0.5;
  c.weights.dimensions = {{Dimension("range"), 2.0}};
  c.target.set_time(1000);
  ws->command(c);
  ws->run_cycle();
  std::string context_line;
  for (const std::string& line : sink.lines()) {
    if (line.find(R"("ev":"context")") != std::string::npos) context_line = line;
  }
  EXPECT_EQ(context_line,
            R"({"t":2000,"ws":"physical","ev":"context","target":{"j":[[1,0,0]],"time":1000},)"
            R"("weights":{"location":1,"time":0.5,"dims":{"range":2}},"metric":"euclidean",)"
            R"("kernel":"gaussian","scale":2})");
  const auto activation = events(sink, "activation");
  ASSERT_EQ(activation.size(), 1u);
  const json& items = activation[0]["items"];
  ASSERT_EQ(items.size(), 2u);
  for (const json& pair : items) {
    const auto view = ws->find(pair[0].get<ItemId>());
    ASSERT_TRUE(view);
    EXPECT_EQ(pair[1].get<double>(), view->activation);
  }
  EXPECT_LT(items[1][1].get<double>(), items[0][1].get<double>());  // the far one fell
}

TEST_F(TraceFormatTest, ParameterCommandWritesTheFieldsItSets) {
  auto ws = builder().set_trace(&sink).accept_external<Ping>().build();
  ParameterCommand c;
  c.capacity = 5;
  c.item_threshold = 0.25;
  ws->command(c);
  ws->run_cycle();
  const auto lines = events(sink, "params");
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(lines[0]["capacity"], 5);
  EXPECT_EQ(lines[0]["item_threshold"], 0.25);
  EXPECT_FALSE(lines[0].contains("decay_rate_per_s"));
}

TEST_F(TraceFormatTest, WinLineIsWrittenWhenTheWinnerSetChanges) {
  auto ws = builder().set_trace(&sink).accept_external<Ping>().build();
  ws->post(Ping(1), with_salience(0.4));
  ws->run_cycle();
  ws->run_cycle();
  ws->run_cycle();
  EXPECT_EQ(events(sink, "win").size(), 1u);
  ws->post(Ping(2), with_salience(0.9));
  ws->run_cycle();
  const auto wins = events(sink, "win");
  ASSERT_EQ(wins.size(), 2u);
  ASSERT_EQ(wins[1]["winners"].size(), 2u);
  EXPECT_EQ(sequence_of(wins[1]["winners"][0][0].get<ItemId>()), 2u);  // rank order
  EXPECT_DOUBLE_EQ(wins[1]["winners"][0][1].get<double>(), 0.7);
}

TEST_F(TraceFormatTest, DispatchForwardAndErrorLines) {
  auto mission = builder("mission").set_trace(&sink).accept_external<Composite>().build();
  auto ws = builder().set_trace(&sink)
                .accept_external<Ping>()
                .add(processor("aggregator",
                               {.inputs = {type_of<Ping>()}, .outputs = {type_of<Composite>()}},
                               [](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 if (in[0]->as<Ping>().n < 0) throw std::runtime_error("bad \"ping\"");
                                 ctx.post(Composite(1));
                               }))
                .build();
  ws->link(*mission, {type_of<Composite>()}, LinkPolicy::every_item);
  ws->post(Ping(1));
  ws->run_cycle();
  const auto dispatches = events(sink, "dispatch");
  ASSERT_EQ(dispatches.size(), 1u);
  EXPECT_EQ(dispatches[0]["proc"], "aggregator");
  EXPECT_EQ(dispatches[0]["activation"], 0.5);
  EXPECT_EQ(dispatches[0]["inputs"], json::array({(ItemId{0} << 48) | 1}));
  const auto forwards = events(sink, "forward");
  ASSERT_EQ(forwards.size(), 1u);
  EXPECT_EQ(forwards[0]["to"], "mission");
  EXPECT_EQ(forwards[0]["type"], "composite");
  EXPECT_EQ(forwards[0]["policy"], "every_item");
  mission->run_cycle();
  const auto mission_posts = events(sink, "post");
  EXPECT_EQ(mission_posts.back()["ws"], "mission");
  EXPECT_EQ(mission_posts.back()["by"], "link:physical");
  EXPECT_EQ(mission_posts.back()["from"], json::array({forwards[0]["id"]}));

  ws->post(Ping(-1));
  EXPECT_THROW(ws->run_cycle(), std::runtime_error);
  const auto errors = events(sink, "error");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0]["proc"], "aggregator");
  EXPECT_EQ(errors[0]["what"], "bad \"ping\"");
}

TEST_F(TraceFormatTest, EveryLineHasTimeWorkspaceAndEvent) {
  WorkspaceParams p;
  p.capacity = 2;
  p.item_ttl_ms = 100;
  auto ws = builder().set_trace(&sink).set_params(p).accept_external<Ping>().build();
  for (int n = 0; n < 4; ++n) ws->post(Ping(n));
  ws->command(focus_on(0, 0));
  ws->run_cycle();
  clock.advance_to(100);
  ws->run_cycle();
  std::set<std::string> seen;
  for (const json& j : parsed(sink)) {
    ASSERT_TRUE(j.is_object());
    ASSERT_TRUE(j["t"].is_number_integer()) << j;
    ASSERT_EQ(j["ws"], "physical") << j;
    seen.insert(j["ev"].get<std::string>());
  }
  EXPECT_EQ(seen, (std::set<std::string>{"post", "evict", "context", "activation", "win", "expire", "competition"}));
}

TEST_F(TraceFormatTest, CompetitionLineListsEachTypesBestCandidatesTheWinnersContextAndThreshold) {
  WorkspaceParams p;
  p.winners_per_cycle = 2;
  p.item_threshold = 0.3;
  auto ws = builder().set_trace(&sink).set_params(p).accept_external<Ping>().accept_external<Pong>().build();
  for (const double s : {0.2, 0.9, 0.6, 0.7}) ws->post(Ping(1), with_salience(s));
  PostOptions near = located(1, 2);
  near.salience = 0.4;
  ws->post(Pong(1), near);
  ws->command(focus_on(1, 2));
  clock.advance_to(250);  // the activations have decayed when the competition runs
  ws->run_cycle();

  const auto records = events(sink, "competition");
  ASSERT_EQ(records.size(), 1u);
  const json& r = records[0];
  EXPECT_EQ(r["t"], 250);
  EXPECT_DOUBLE_EQ(r["threshold"].get<double>(), 0.3);
  EXPECT_EQ(r["j"], json::parse("[[1,2,0]]"));
  const auto rounded = [](double a) { return std::round(a * 1e3) / 1e3; };
  const auto activation = [&](const json& id) { return rounded(ws->find(id.get<ItemId>())->activation); };
  // every type that competed, with how many items and its best two, highest first
  ASSERT_EQ(r["candidates"].size(), 2u);
  const json& pings = r["candidates"]["ping"];
  EXPECT_EQ(pings["n"], 4);
  ASSERT_EQ(pings["best"].size(), 2u);
  EXPECT_EQ(sequence_of(pings["best"][0][0].get<ItemId>()), 2u);  // salience 0.9
  EXPECT_EQ(sequence_of(pings["best"][1][0].get<ItemId>()), 4u);  // 0.7
  for (const json& c : pings["best"]) EXPECT_DOUBLE_EQ(c[1].get<double>(), activation(c[0]));
  const json& pongs = r["candidates"]["pong"];
  EXPECT_EQ(pongs["n"], 1);
  ASSERT_EQ(pongs["best"].size(), 1u);
  EXPECT_DOUBLE_EQ(pongs["best"][0][1].get<double>(), activation(pongs["best"][0][0]));
  EXPECT_GT(pongs["best"][0][1].get<double>(), pings["best"][1][1].get<double>());  // the focus lifts it
  // the winners are the win line's, in rank order
  const auto wins = events(sink, "win");
  ASSERT_EQ(wins.size(), 1u);
  ASSERT_EQ(r["winners"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) EXPECT_EQ(r["winners"][i], wins[0]["winners"][i][0]);
}

TEST_F(TraceFormatTest, CompetitionLineListsMoreThanTwoOfATypeWhenMoreOfThemWon) {
  WorkspaceParams p;
  p.winners_per_cycle = 5;
  auto ws = builder().set_trace(&sink).set_params(p).accept_external<Ping>().build();
  for (const double s : {0.2, 0.9, 0.6, 0.7, 0.3, 0.4}) ws->post(Ping(1), with_salience(s));
  ws->run_cycle();
  const auto records = events(sink, "competition");
  ASSERT_EQ(records.size(), 1u);
  const json& pings = records[0]["candidates"]["ping"];
  EXPECT_EQ(pings["n"], 6);
  ASSERT_EQ(pings["best"].size(), 5u);
  ASSERT_EQ(records[0]["winners"].size(), 5u);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_EQ(pings["best"][i][0], records[0]["winners"][i]);
}

TEST_F(TraceFormatTest, CompetitionLineIsWrittenEveryCycleEvenWithNothingToCompete) {
  auto ws = builder().set_trace(&sink).accept_external<Ping>().build();
  ws->run_cycle();
  ws->run_cycle();
  const auto records = events(sink, "competition");
  ASSERT_EQ(records.size(), 2u);
  EXPECT_EQ(records[0]["j"], json::array());
  EXPECT_EQ(records[0]["winners"], json::array());
  EXPECT_EQ(records[0]["candidates"], json::object());
}

TEST_F(TraceFormatTest, TheFilterIsHonoured) {
  WorkspaceParams p;
  p.capacity = 1;
  auto ws = builder().set_trace(&sink, kTraceCommand | kTraceDrop).set_params(p).accept_external<Ping>().build();
  ws->post(Ping(1));
  ws->post(Ping(2));
  ws->command(focus_on(0, 0));
  ws->run_cycle();
  std::set<std::string> seen;
  for (const json& j : parsed(sink)) seen.insert(j["ev"].get<std::string>());
  EXPECT_EQ(seen, (std::set<std::string>{"context", "evict"}));
}

TEST_F(TraceFormatTest, NoLineIsFormattedWithoutASinkOrWhenFilteredOut) {
  const auto run = [&](TraceSink* s, std::uint32_t filter) {
    Counted::described = 0;
    WorkspaceBuilder b("physical", clock, executor);
    auto ws = b.set_trace(s, filter).accept_external<Counted>().build();
    ws->post(Counted());
    ws->run_cycle();
    return Counted::described.load();
  };
  EXPECT_EQ(run(nullptr, kTraceAll), 0);
  EXPECT_EQ(run(&sink, kTraceAll & ~kTracePost), 0);
  EXPECT_EQ(run(&sink, kTracePost), 1);
}

}  // namespace
}  // namespace cranium
