#include "tracing/trace_reader.hpp"

#include <gtest/gtest.h>

#include "tracing_test_support.hpp"

namespace tracing {
namespace {

using namespace tracing::testing;

// Lines at 0, 7, 14, ... ms, two workspaces taking turns.
std::vector<std::string> lines_until(long until_ms) {
  std::vector<std::string> lines;
  for (long t = 0; t < until_ms; t += 7) lines.push_back(line(t, t % 2 ? "mission" : "physical", "win", ",\"winners\":[]"));
  return lines;
}

std::string expect_trace_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const TraceError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a TraceError";
  return {};
}

class TraceReaderTest : public ::testing::TestWithParam<Compression> {
 protected:
  TraceFileOptions options() const {
    TraceFileOptions o;
    o.compression = GetParam();
    return o;
  }
};

TEST_P(TraceReaderTest, SeekLandsOnTheFirstLineAtOrAfterTheTime) {
  TempDir dir;
  const std::vector<std::string> lines = lines_until(9000);
  write_trace(dir.path(), lines, options());
  const TraceReader trace(dir.path());
  for (const TimeMs t : {0L, 1L, 6999L, 7000L, 2000L, 1999L, 4004L, 8995L}) {
    const std::optional<TraceReader::Position> at = trace.seek(t);
    ASSERT_TRUE(at) << t;
    std::string first;
    trace.scan_from(*at, [&](std::string_view l, const LineHead&) {
      first = l;
      return false;
    });
    const TimeMs want = (t + 6) / 7 * 7;  // the first multiple of 7 at or after t
    EXPECT_EQ(first, lines[static_cast<std::size_t>(want / 7)]) << t;
  }
  EXPECT_FALSE(trace.seek(8996));  // after the last line (8995)
}

// scan_from reads the next frame on another thread while the visitor takes this one's lines: every
// line comes once and in order across more frames than the cache holds, also when the visitor
// itself reads frames meanwhile, and the posts it passed are found afterwards.
TEST_P(TraceReaderTest, ScanFromGivesEveryLaterLineOnceAndInOrderAcrossFrames) {
  TempDir dir;
  std::vector<std::string> lines = lines_until(30000);
  lines.insert(lines.begin() + 2000, post(14000, "physical", 281474976710700u, "ping", "sonar", ""));
  write_trace(dir.path(), lines, options());
  const TraceReader trace(dir.path());
  ASSERT_GE(trace.index().frames.size(), 12u);  // more than the 8 frames the reader caches
  const std::optional<TraceReader::Position> at = trace.seek(0);
  ASSERT_TRUE(at);
  std::vector<std::string> got;
  trace.scan_from(*at, [&](std::string_view l, const LineHead& h) {
    got.emplace_back(l);
    if (h.t % 1000 == 0) trace.frame(std::min<std::size_t>(trace.index().frames.size() - 1, h.t / 2000 + 1));
    return true;
  });
  EXPECT_EQ(got, lines);
  EXPECT_EQ(trace.find_post(281474976710700u), lines[2000]);
}

TEST_P(TraceReaderTest, ScanGivesTheLinesOfATimeRangeInOrder) {
  TempDir dir;
  const std::vector<std::string> lines = lines_until(9000);
  write_trace(dir.path(), lines, options());
  const TraceReader trace(dir.path());
  std::vector<std::string> got;
  trace.scan(1995, 4011, [&](std::string_view l, const LineHead&) {
    got.emplace_back(l);
    return true;
  });
  const std::vector<std::string> want(lines.begin() + 285, lines.begin() + 574);  // 1995 .. 4011
  EXPECT_EQ(got, want);
}

TEST_P(TraceReaderTest, FindsThePostOfAnItem) {
  TempDir dir;
  std::vector<std::string> lines = lines_until(5000);
  lines.push_back(post(5000, "physical", 281474976710700u, "ping", "sonar", ""));
  lines.push_back(post(7000, "mission", 562949953421313u, "pong", "link:physical", "281474976710700"));
  write_trace(dir.path(), lines, options());
  const TraceReader trace(dir.path());
  EXPECT_EQ(trace.find_post(562949953421313u), lines.back());
  EXPECT_EQ(trace.find_post(281474976710700u), lines[lines.size() - 2]);
  EXPECT_FALSE(trace.find_post(281474976710701u));
}

INSTANTIATE_TEST_SUITE_P(BothFormats, TraceReaderTest, ::testing::Values(Compression::zstd, Compression::none));

TEST(TraceReader, AMissingIndexIsAnErrorNamingIt) {
  TempDir dir;
  write_trace(dir.path(), lines_until(100));
  std::filesystem::remove(dir / "trace.index.json");
  const std::string what = expect_trace_error([&] { TraceReader trace(dir.path()); });
  EXPECT_NE(what.find((dir / "trace.index.json").string() + ": cannot open"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos);
}

TEST(TraceReader, ATruncatedTraceIsAnErrorNamingIt) {
  TempDir dir;
  write_trace(dir.path(), lines_until(5000));
  const std::filesystem::path file = dir / "trace.jsonl.zst";
  std::filesystem::resize_file(file, std::filesystem::file_size(file) - 10);
  const std::string what = expect_trace_error([&] { TraceReader trace(dir.path()); });
  EXPECT_NE(what.find(file.string() + ": truncated"), std::string::npos) << what;
}

TEST(TraceReader, ACorruptFrameIsAnErrorNamingTheFileAndTheFrame) {
  TempDir dir;
  write_trace(dir.path(), lines_until(5000));
  const std::filesystem::path file = dir / "trace.jsonl.zst";
  std::string bytes = read_file(file);
  for (std::size_t i = 100; i < 200; ++i) bytes[i] = static_cast<char>(bytes[i] ^ 0x5a);
  write_file(file, bytes);
  const TraceReader trace(dir.path());
  const std::string what = expect_trace_error([&] { trace.frame(0); });
  EXPECT_NE(what.find(file.string() + ": frame 0 at byte 0"), std::string::npos) << what;
}

TEST(TraceReader, AMalformedIndexIsAnErrorNamingIt) {
  TempDir dir;
  write_trace(dir.path(), lines_until(100));
  write_file(dir / "trace.index.json", "{\"format\":\"cera-trace-index\"");
  const std::string what = expect_trace_error([&] { TraceReader trace(dir.path()); });
  EXPECT_NE(what.find((dir / "trace.index.json").string() + ": expected"), std::string::npos) << what;
}

TEST(TraceReader, ItemTypeIsTheTypeOfItemLinesOnly) {
  const std::string p = post(0, "physical", 1, "ping", "s", "");
  EXPECT_EQ(item_type(p, *read_head(p)), "ping");
  const std::string w = line(0, "physical", "win", ",\"winners\":[]");
  EXPECT_EQ(item_type(w, *read_head(w)), "");
}

}  // namespace
}  // namespace tracing
