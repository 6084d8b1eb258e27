// The episode's trace sink (src/experiments/src/episode_trace.cpp): lines formatted on its own
// thread reach the file in the order they were written, the same bytes as formatted at once;
// error lines are seen as they are written; what commit() leaves when a line could not be
// formatted, and after it.
#include <cranium/cranium.hpp>
#include <gtest/gtest.h>

#include <stdexcept>

#include "episode_trace.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

using testing::read_trace;
using testing::TempDir;

struct Ping : cranium::Payload {
  static constexpr std::string_view kTypeName = "ping";
  int n = 0;
  explicit Ping(int v = 0) : n(v) {}
  void describe(cranium::JsonWriter& out) const override { out.field("n", n); }
};

struct Unprintable : cranium::Payload {
  static constexpr std::string_view kTypeName = "unprintable";
  void describe(cranium::JsonWriter&) const override { throw std::runtime_error("cannot describe it"); }
};

// A workspace's lines (posts, drops, competitions, wins) with the episode's own lines among them.
template <class Extra = Ping>
void trace_a_workspace(cranium::TraceSink& sink, int cycles) {
  cranium::AgentClock clock;
  cranium::SequentialExecutor executor;
  cranium::WorkspaceParams p;
  p.capacity = 4;
  auto ws = cranium::WorkspaceBuilder("physical", clock, executor)
                .set_trace(&sink)
                .set_params(p)
                .accept_external<Ping>()
                .accept_external<Extra>()
                .build();
  for (int cycle = 0; cycle < cycles; ++cycle) {
    clock.advance_to(cycle * 50);
    ws->post(Ping(cycle));
    if (cycle == cycles / 2) ws->post(Extra());
    sink.write_line(R"({"t":)" + std::to_string(cycle * 50) + R"(,"ws":"episode","ev":"ground_truth"})");
    ws->run_cycle();
  }
}

TEST(EpisodeTrace, TheFileHasTheLinesInTheOrderTheyWereWritten) {
  const TempDir dir;
  cranium::MemoryTraceSink expected;
  trace_a_workspace(expected, 3000);  // more lines than the formatting thread takes at once
  detail::EpisodeTrace trace(dir.path(), TraceLevel::full, TraceFormat::jsonl);
  trace_a_workspace(trace, 3000);
  trace.commit(true);
  EXPECT_FALSE(trace.io_error());
  EXPECT_EQ(read_trace(dir.path()), expected.joined());
  EXPECT_TRUE(std::filesystem::exists(dir / "trace.index.json"));
}

TEST(EpisodeTrace, AnErrorLineIsSeenAsItIsWritten) {
  const TempDir dir;
  detail::EpisodeTrace trace(dir.path(), TraceLevel::none, TraceFormat::jsonl);
  EXPECT_FALSE(trace.first_processor_error());
  trace.write_line(R"({"t":5,"ws":"physical","ev":"error","proc":"mapper","what":"out of range"})");
  EXPECT_EQ(trace.first_processor_error(), "mapper in physical: out of range");  // not when formatted
  trace.commit(true);
}

TEST(EpisodeTrace, ALineThatCannotBeFormattedLeavesNoTrace) {
  const TempDir dir;
  detail::EpisodeTrace trace(dir.path(), TraceLevel::standard, TraceFormat::jsonl_zst);
  EXPECT_NO_THROW(trace_a_workspace<Unprintable>(trace, 20));  // nothing of it reaches the agent
  trace.commit(true);
  ASSERT_TRUE(trace.io_error());
  EXPECT_EQ(*trace.io_error(), (dir / "trace.jsonl.zst").string() + ": a trace line could not be formatted: cannot describe it");
  EXPECT_TRUE(trace.failed());
  EXPECT_FALSE(trace.report_summary());
  EXPECT_FALSE(std::filesystem::exists(dir / "trace.jsonl.zst"));
  EXPECT_FALSE(std::filesystem::exists(temporary_path(dir / "trace.jsonl.zst")));
  EXPECT_FALSE(std::filesystem::exists(dir / "trace.index.json"));
}

TEST(EpisodeTrace, LinesWrittenAfterTheCommitAreDropped) {
  const TempDir dir;
  cranium::MemoryTraceSink expected;
  trace_a_workspace(expected, 10);
  detail::EpisodeTrace trace(dir.path(), TraceLevel::full, TraceFormat::jsonl);
  trace_a_workspace(trace, 10);
  trace.commit(false);  // as when a cycle hung: its thread may still trace
  trace_a_workspace(trace, 10);
  EXPECT_FALSE(trace.io_error());
  EXPECT_EQ(read_trace(dir.path()), expected.joined());
}

}  // namespace
}  // namespace experiments
