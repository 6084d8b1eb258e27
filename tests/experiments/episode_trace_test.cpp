// The episode's trace sink (src/experiments/src/episode_trace.hpp) as a cranium::TraceSink:
// with a trace file it formats the workspaces' lines on a thread of its own.
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "episode_trace.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("cera_episode_trace_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string line_of(int i) {
  return R"({"t":)" + std::to_string(i) + R"(,"ws":"physical","ev":"expire","id":)" + std::to_string(i) + "}";
}

TEST(EpisodeTrace, FormatsLinesMadeLaterOnItsOwnThreadInTheOrderTheyCameWithTheFormattedOnes) {
  const fs::path dir = fresh_dir("later");
  std::vector<std::thread::id> formatted_on;
  std::string expected;
  {
    detail::EpisodeTrace trace(dir, TraceLevel::full, TraceFormat::jsonl_zst);
    cranium::TraceSink& sink = trace;
    ASSERT_TRUE(sink.formats_later());
    for (int i = 0; i < 3000; ++i) {  // more than one frame's span: lines cross frames too
      if (i % 3 == 0) {
        sink.write_line(line_of(i));
      } else {
        sink.write_later([i, &formatted_on](cranium::JsonWriter& out) {
          formatted_on.push_back(std::this_thread::get_id());  // one thread formats them all, in order
          out.begin_object().field("t", i).field("ws", "physical").field("ev", "expire").field("id", i).end_object();
        });
      }
      expected += line_of(i) + "\n";
    }
    trace.commit(true);
  }
  EXPECT_EQ(testing::read_trace(dir), expected);
  ASSERT_EQ(formatted_on.size(), 2000u);
  for (const std::thread::id id : formatted_on) EXPECT_NE(id, std::this_thread::get_id());
  fs::remove_all(dir);
}

TEST(EpisodeTrace, WithoutATraceFileFormatsAtOnce) {
  const fs::path dir = fresh_dir("none");
  detail::EpisodeTrace trace(dir, TraceLevel::none, TraceFormat::jsonl_zst);
  cranium::TraceSink& sink = trace;
  EXPECT_FALSE(sink.formats_later());
  std::thread::id formatted_on;
  sink.write_later([&](cranium::JsonWriter& out) {
    formatted_on = std::this_thread::get_id();
    out.begin_object().field("t", 0).end_object();
  });
  EXPECT_EQ(formatted_on, std::this_thread::get_id());
  trace.commit(true);
  EXPECT_FALSE(fs::exists(dir / "trace.jsonl.zst"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace experiments
