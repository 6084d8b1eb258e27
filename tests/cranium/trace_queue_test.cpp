// Formatting later (src/cranium/src/trace_queue.cpp, trace_records.cpp): the same lines as
// formatting at once, in the same order, with or without a formatting thread; and what a full
// queue, close(), and a line that cannot be formatted or written do.
#include <cranium/cranium.hpp>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>

#include "test_support.hpp"

namespace cranium {
namespace {

using namespace cranium::testing;

struct Unprintable : Payload {
  static constexpr std::string_view kTypeName = "unprintable";
  void describe(JsonWriter&) const override { throw std::runtime_error("cannot describe it"); }
};

// A sink that fails its nth line.
class FailingSink final : public TraceSink {
 public:
  explicit FailingSink(std::size_t fail_at) : fail_at_(fail_at) {}
  void write_line(std::string_view line) override {
    if (++written_ == fail_at_) throw std::runtime_error("disk full");
    lines.emplace_back(line);
  }
  std::vector<std::string> lines;

 private:
  std::size_t fail_at_;
  std::size_t written_ = 0;
};

// Every kind of line two linked workspaces write: posts (times, dimensions, provenance,
// signals), dispatches, forwards, evictions, expiries, competitions under a context, wins,
// context and parameter commands, activations, an error; and a line of the layer above.
// The workspaces are gone when it returns.
void trace_everything(TraceSink& sink) {
  AgentClock clock;
  SequentialExecutor executor;
  WorkspaceParams p;
  p.capacity = 3;
  p.item_ttl_ms = 250;
  auto mission = WorkspaceBuilder("mission", clock, executor).set_trace(&sink).set_id(2).accept_external<Composite>().build();
  auto ws = WorkspaceBuilder("physical", clock, executor)
                .set_trace(&sink)
                .set_id(1)
                .set_params(p)
                .accept_external<Ping>()
                .accept_external<Mismatch>()
                .add(processor("aggregator", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Composite>()}},
                               [](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 if (in[0]->as<Ping>().n < 0) throw std::runtime_error("bad \"ping\"");
                                 PostOptions o;
                                 o.provenance = {in[0]->id};
                                 ctx.post(Composite(in[0]->as<Ping>().n), o);
                               }))
                .build();
  ws->link(*mission, {type_of<Composite>()}, LinkPolicy::every_item);
  for (int cycle = 0; cycle < 8; ++cycle) {
    clock.advance_to(cycle * 100);
    PostOptions o = located(cycle, 1);
    o.index.set(Dimension("range"), 0.5 * cycle);
    if (cycle % 2) o.index.set_time(cycle * 100 - 30);
    ws->post(Ping(cycle), o);
    ws->post(Mismatch());
    if (cycle == 2) ws->command(focus_on(1, 1));
    if (cycle == 3) {
      ParameterCommand c;
      c.item_threshold = 0.2;
      ws->command(c);
    }
    sink.write_line(R"({"t":)" + std::to_string(cycle * 100) + R"(,"ws":"episode","ev":"layer"})");
    ws->run_cycle();
    mission->run_cycle();
  }
  PostOptions last = located(1, 1);  // at the focus, the most active: not evicted before it runs
  last.salience = 1.0;
  ws->post(Ping(-1), last);
  EXPECT_THROW(ws->run_cycle(), std::runtime_error);
}

std::vector<std::string> formatted_at_once() {
  MemoryTraceSink sink;
  trace_everything(sink);
  return sink.lines();
}

TEST(TraceQueue, GivesTheLinesFormattingAtOnceGivesInTheirOrder) {
  const std::vector<std::string> expected = formatted_at_once();
  std::set<std::string> kinds;
  for (const std::string& line : expected) kinds.insert(nlohmann::json::parse(line)["ev"].get<std::string>());
  EXPECT_EQ(kinds, (std::set<std::string>{"post", "dispatch", "forward", "evict", "expire", "competition", "win",
                                          "context", "params", "activation", "error", "layer"}));
  MemoryTraceSink out;
  TraceQueue queue(out);
  trace_everything(queue);  // nothing formatted yet: fewer lines than a batch, no thread
  EXPECT_TRUE(out.lines().empty());
  queue.flush();  // after the workspaces have gone: the posts kept their items, the names live on
  EXPECT_EQ(out.lines(), expected);
}

TEST(TraceQueue, WithoutAThreadTheWriterThatFindsItFullFormatsIt) {
  MemoryTraceSink out;
  TraceQueue queue(out, 3);
  queue.write_line(R"({"a":1})");
  queue.write_line(R"({"a":2})");
  EXPECT_TRUE(out.lines().empty());
  queue.write_line(R"({"a":3})");
  EXPECT_EQ(out.lines(), (std::vector<std::string>{R"({"a":1})", R"({"a":2})", R"({"a":3})"}));

  MemoryTraceSink small;
  TraceQueue tiny(small, 1);  // every line formatted by its writer
  trace_everything(tiny);
  EXPECT_EQ(small.lines(), formatted_at_once());
}

TEST(TraceQueue, AFormattingThreadGivesTheSameLines) {
  MemoryTraceSink out;
  TraceQueue queue(out, 16);
  std::thread formatter([&] { queue.run(); });
  for (int round = 0; round < 20; ++round) trace_everything(queue);
  queue.close();
  formatter.join();
  std::vector<std::string> expected;
  const std::vector<std::string> once = formatted_at_once();
  for (int round = 0; round < 20; ++round) expected.insert(expected.end(), once.begin(), once.end());
  EXPECT_EQ(out.lines(), expected);
}

TEST(TraceQueue, CloseFormatsWhatWaitsAndDropsLaterLines) {
  MemoryTraceSink out;
  TraceQueue queue(out);
  std::thread formatter([&] { queue.run(); });
  queue.write_line(R"({"before":1})");
  queue.close();
  formatter.join();  // run() returned
  EXPECT_EQ(out.lines(), (std::vector<std::string>{R"({"before":1})"}));
  queue.write_line(R"({"after":1})");  // e.g. a thread that hung in a processor, tracing later
  AgentClock clock;
  SequentialExecutor executor;
  auto ws = WorkspaceBuilder("late", clock, executor).set_trace(&queue).accept_external<Ping>().build();
  ws->post(Ping(1));
  ws->run_cycle();
  EXPECT_NO_THROW(queue.flush());
  EXPECT_EQ(out.lines().size(), 1u);
  queue.run();  // returns at once
  EXPECT_FALSE(queue.failed());
}

TEST(TraceQueue, ItNeedsRoomForALine) {
  MemoryTraceSink out;
  EXPECT_THROW(TraceQueue(out, 0), std::invalid_argument);
}

TEST(TraceQueue, APayloadThatCannotBeDescribedEndsTheLinesNotTheWorkspace) {
  MemoryTraceSink out;
  TraceQueue queue(out);
  AgentClock clock;
  SequentialExecutor executor;
  auto ws = WorkspaceBuilder("physical", clock, executor)
                .set_trace(&queue, kTracePost)
                .accept_external<Ping>()
                .accept_external<Unprintable>()
                .build();
  ws->post(Ping(1));
  ws->post(Unprintable());
  ws->post(Ping(2));
  EXPECT_NO_THROW(ws->run_cycle());  // the post is committed; its line fails later
  EXPECT_EQ(ws->stats().posted, 3u);
  EXPECT_FALSE(queue.failed());
  EXPECT_THROW(queue.flush(), std::runtime_error);
  EXPECT_TRUE(queue.failed());
  EXPECT_EQ(queue.error(), "cannot describe it");
  ASSERT_EQ(out.lines().size(), 1u);  // the line before it; none after it
  EXPECT_NE(out.lines()[0].find(R"("data":{"n":1})"), std::string::npos);
  ws->post(Ping(3));
  ws->run_cycle();
  EXPECT_THROW(queue.flush(), std::runtime_error);
  EXPECT_EQ(out.lines().size(), 1u);
}

TEST(TraceQueue, ALineTheSinkCannotTakeEndsTheLines) {
  FailingSink out(2);
  TraceQueue queue(out, 2);
  queue.write_line(R"({"a":1})");
  EXPECT_NO_THROW(queue.write_line(R"({"a":2})"));  // formatted here (full): the sink throws, kept
  EXPECT_EQ(queue.error(), "disk full");
  queue.write_line(R"({"a":3})");
  EXPECT_THROW(queue.flush(), std::runtime_error);
  EXPECT_EQ(out.lines, (std::vector<std::string>{R"({"a":1})"}));
}

TEST(TraceQueue, FreeRunningWorkersTraceIntoOneQueueInTheOrderOfTheirCommits) {
  AgentClock clock;
  ThreadPoolExecutor pool(2);
  MemoryTraceSink out;
  TraceQueue queue(out);  // larger than a batch: the formatting thread formats most lines
  std::thread formatter([&] { queue.run(); });
  WorkspaceStats stats;
  {
    auto ws = WorkspaceBuilder("physical", clock, pool)
                  .set_scheduling(Scheduling::free_running)
                  .set_trace(&queue)
                  .accept_external<Ping>()
                  .add(processor("echo", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Pong>()}},
                                 [](ProcessorContext& ctx, std::span<const ItemView> in) {
                                   for (const ItemView& v : in) {
                                     PostOptions o;
                                     o.provenance = {v->id};
                                     ctx.post(Pong(v->as<Ping>().n), o);
                                   }
                                 }))
                  .add(processor("sink", {.inputs = {type_of<Pong>()}}, [](ProcessorContext&, std::span<const ItemView>) {}))
                  .build();
    for (int n = 0; n < 2000; ++n) {
      ws->post(Ping(n), located(n, 0));
      queue.write_line(R"({"t":0,"ws":"episode","ev":"layer","n":)" + std::to_string(n) + "}");
    }
    ws->wait_idle();
    stats = ws->stats();
  }
  queue.close();
  formatter.join();
  // Every line once, and each after what it refers to: a dispatch's inputs and a post's sources
  // were posted before it; the layer's lines in the order written.
  std::set<std::uint64_t> posted;
  std::size_t posts = 0, dispatches = 0, layers = 0;
  for (const std::string& line : out.lines()) {
    const nlohmann::json j = nlohmann::json::parse(line);
    if (j["ev"] == "post") {
      ++posts;
      for (const auto& from : j["from"]) EXPECT_TRUE(posted.count(from.get<std::uint64_t>())) << line;
      EXPECT_TRUE(posted.insert(j["id"].get<std::uint64_t>()).second) << line;
    } else if (j["ev"] == "dispatch") {
      ++dispatches;
      for (const auto& in : j["inputs"]) EXPECT_TRUE(posted.count(in.get<std::uint64_t>())) << line;
    } else if (j["ev"] == "layer") {
      EXPECT_EQ(j["n"], layers) << line;
      ++layers;
    }
  }
  EXPECT_EQ(posts, stats.posted);
  EXPECT_EQ(dispatches, stats.invocations);
  EXPECT_GE(posts, 2000u);
  EXPECT_EQ(layers, 2000u);
}

// A woken formatting thread may find the lines already taken (by a flush, or by a writer that
// found the queue full) and sleep again: the next batch still wakes it. Only it can format the
// second batch of each round below (no writer fills the queue, nothing flushes it).
TEST(TraceQueue, TheFormattingThreadWakesForEveryBatchEvenAfterItsLinesWereTakenBeforeIt) {
  MemoryTraceSink out;
  TraceQueue queue(out);
  std::thread formatter([&] { queue.run(); });
  std::size_t written = 0;
  const auto batch = [&] {
    for (int i = 0; i < 256; ++i) queue.write_line(R"({"n":)" + std::to_string(written++) + "}");
  };
  // (without the fix this failed within 28 rounds; each round takes well under a millisecond)
  int slept_through = -1;
  for (int round = 0; round < 200 && slept_through < 0; ++round) {
    batch();
    queue.flush();  // most often before the thread it woke has looked
    batch();
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (out.lines().size() < written && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (out.lines().size() < written) slept_through = round;
  }
  queue.close();
  formatter.join();
  EXPECT_EQ(slept_through, -1) << "the formatting thread slept through a batch";
  const std::vector<std::string> lines = out.lines();
  for (std::size_t n = 0; n < lines.size(); ++n) EXPECT_EQ(lines[n], R"({"n":)" + std::to_string(n) + "}");
}

// A queue smaller than a batch is formatted by its thread too, when half full.
TEST(TraceQueue, ASmallQueueWakesItsThreadBeforeItIsFull) {
  MemoryTraceSink out;
  TraceQueue queue(out, 8);
  std::thread formatter([&] { queue.run(); });
  for (int i = 0; i < 4; ++i) queue.write_line(R"({"a":1})");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (out.lines().size() < 4 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  const std::size_t formatted_by_the_thread = out.lines().size();
  queue.close();
  formatter.join();
  EXPECT_EQ(formatted_by_the_thread, 4u);
}

// Formatting at once (no queue), a line the sink could not take is not written again with the
// next one.
TEST(TraceQueue, WithoutAQueueALineThatFailedIsNotWrittenAgain) {
  FailingSink out(2);
  AgentClock clock;
  SequentialExecutor executor;
  auto ws = WorkspaceBuilder("physical", clock, executor).set_trace(&out, kTracePost).accept_external<Ping>().build();
  ws->post(Ping(1));
  ws->run_cycle();
  ws->post(Ping(2));
  EXPECT_THROW(ws->run_cycle(), std::runtime_error);
  ws->post(Ping(3));
  ws->run_cycle();
  ASSERT_EQ(out.lines.size(), 2u);
  EXPECT_NE(out.lines[0].find(R"("data":{"n":1})"), std::string::npos);
  EXPECT_NE(out.lines[1].find(R"("data":{"n":3})"), std::string::npos);
}

}  // namespace
}  // namespace cranium
