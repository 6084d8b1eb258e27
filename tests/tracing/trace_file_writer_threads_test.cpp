// The writer's thread and several tracing threads at once (run under ThreadSanitizer).
#include "tracing/trace_file_writer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <thread>
#include <vector>

#include "tracing_test_support.hpp"

namespace tracing {
namespace {

using namespace tracing::testing;

TEST(TraceFileWriterThreads, EveryLineOfEveryThreadReachesTheFileWhole) {
  TempDir dir;
  TraceFileOptions o;
  o.frame_span_ms = 50;  // many frames, so the queue fills and tracing threads wait
  TraceFileWriter w(dir / "t.zst", "t.zst", o);
  constexpr int kThreads = 4, kLines = 3000;
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) {
    threads.emplace_back([&w, k] {
      for (int i = 0; i < kLines; ++i) w.write_line(line(i, "ws" + std::to_string(k), "win", ",\"n\":" + std::to_string(i)));
    });
  }
  for (std::thread& t : threads) t.join();
  const TraceIndex index = w.close();
  EXPECT_EQ(index.lines(), static_cast<std::uint64_t>(kThreads * kLines));
  std::istringstream text(zstd_decompress_file(dir / "t.zst"));
  std::vector<std::string> got;
  for (std::string l; std::getline(text, l);) got.push_back(l);
  std::vector<std::string> want;
  for (int k = 0; k < kThreads; ++k) {
    for (int i = 0; i < kLines; ++i) want.push_back(line(i, "ws" + std::to_string(k), "win", ",\"n\":" + std::to_string(i)));
  }
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_EQ(got, want);
}

// on_frame sees every frame's lines on the writer's thread, in file order, before close() returns:
// what it was given is the file's text.
TEST(TraceFileWriterThreads, OnFrameIsGivenEveryFrameInFileOrderBeforeCloseReturns) {
  TempDir dir;
  TraceFileOptions o;
  o.frame_span_ms = 50;
  std::string seen;  // the writer's thread's, read after close()
  std::size_t frames = 0;
  o.on_frame = [&](const std::string& lines) {
    seen += lines;
    ++frames;
  };
  TraceFileWriter w(dir / "t.zst", "t.zst", o);
  std::thread tracer([&w] {
    for (int i = 0; i < 3000; ++i) w.write_line(line(i, "ws", "win", ",\"n\":" + std::to_string(i)));
  });
  tracer.join();
  const TraceIndex index = w.close();
  EXPECT_GT(index.frames.size(), 10u);
  EXPECT_EQ(frames, index.frames.size());
  EXPECT_EQ(seen, zstd_decompress_file(dir / "t.zst"));
}

}  // namespace
}  // namespace tracing
