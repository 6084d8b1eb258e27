#include "tracing/trace_file_writer.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

#include "tracing_test_support.hpp"

namespace tracing {
namespace {

using namespace tracing::testing;

std::vector<std::string> lines_every_10_ms(long until_ms) {
  std::vector<std::string> lines;
  for (long t = 0; t < until_ms; t += 10) lines.push_back(line(t, "physical", "win", ",\"winners\":[]"));
  return lines;
}

TEST(TraceFileWriter, WritesIndependentZstdFramesThatDecompressToTheLines) {
  TempDir dir;
  const std::vector<std::string> lines = lines_every_10_ms(7000);
  const TraceIndex index = write_trace(dir.path(), lines);
  EXPECT_EQ(zstd_decompress_file(dir / "trace.jsonl.zst"), joined(lines));
  EXPECT_EQ(std::filesystem::file_size(dir / "trace.jsonl.zst"), index.bytes());
  EXPECT_EQ(index.lines(), lines.size());
  EXPECT_EQ(index.raw_bytes(), joined(lines).size());
}

TEST(TraceFileWriter, CutsAFrameForEachSpanOfTime) {
  TempDir dir;
  const TraceIndex index = write_trace(dir.path(), lines_every_10_ms(7000));
  ASSERT_EQ(index.frames.size(), 4u);  // [0, 2 s), [2, 4 s), [4, 6 s), [6, 7 s)
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(index.frames[i].t_first, static_cast<TimeMs>(2000 * i));
    EXPECT_EQ(index.frames[i].t_min, static_cast<TimeMs>(2000 * i));
    EXPECT_EQ(index.frames[i].t_max, std::min<TimeMs>(2000 * i + 1990, 6990));
  }
  // each frame decompresses alone
  const std::string file = read_file(dir / "trace.jsonl.zst");
  const FrameInfo& f = index.frames[2];
  std::string text(f.raw_bytes, '\0');
  ASSERT_EQ(ZSTD_decompress(text.data(), text.size(), file.data() + f.offset, f.bytes), f.raw_bytes);
  EXPECT_TRUE(text.starts_with(line(4000, "physical", "win", ",\"winners\":[]") + "\n"));
}

TEST(TraceFileWriter, CutsAFrameThatReachesItsSizeLimit) {
  TempDir dir;
  TraceFileOptions o;
  o.max_frame_bytes = 1000;
  const std::vector<std::string> lines = lines_every_10_ms(1000);  // one span, ~5 kB
  const TraceIndex index = write_trace(dir.path(), lines, o);
  EXPECT_GT(index.frames.size(), 4u);
  for (const FrameInfo& f : index.frames) EXPECT_LE(f.raw_bytes, 1000u);
  EXPECT_EQ(zstd_decompress_file(dir / "trace.jsonl.zst"), joined(lines));
}

TEST(TraceFileWriter, RecordsTheRangeOfPostIdsOfEachWorkspacePerFrame) {
  TempDir dir;
  const TraceIndex index = write_trace(dir.path(), {post(0, "physical", 12, "ping", "s", ""), post(10, "mission", 40, "pong", "s", ""),
                                                    post(20, "physical", 9, "ping", "s", ""), post(2000, "physical", 13, "ping", "s", "")});
  ASSERT_EQ(index.frames.size(), 2u);
  using Range = std::pair<std::uint64_t, std::uint64_t>;
  EXPECT_EQ(index.frames[0].posts.at("physical"), Range(9, 12));
  EXPECT_EQ(index.frames[0].posts.at("mission"), Range(40, 40));
  EXPECT_EQ(index.frames[1].posts.at("physical"), Range(13, 13));
}

TEST(TraceFileWriter, PlainFormatIsTheLinesAsTheyAreWithTheSameFrames) {
  TempDir dir;
  TraceFileOptions o;
  o.compression = Compression::none;
  const std::vector<std::string> lines = lines_every_10_ms(5000);
  const TraceIndex index = write_trace(dir.path(), lines, o);
  EXPECT_EQ(read_file(dir / "trace.jsonl"), joined(lines));
  ASSERT_EQ(index.frames.size(), 3u);
  EXPECT_EQ(index.frames[1].bytes, index.frames[1].raw_bytes);
  EXPECT_EQ(index.compression, Compression::none);
}

TEST(TraceFileWriter, TheSameLinesGiveTheSameBytes) {
  TempDir dir;
  std::filesystem::create_directories(dir / "a");
  std::filesystem::create_directories(dir / "b");
  write_trace(dir / "a", lines_every_10_ms(5000));
  write_trace(dir / "b", lines_every_10_ms(5000));
  EXPECT_EQ(read_file(dir / "a/trace.jsonl.zst"), read_file(dir / "b/trace.jsonl.zst"));
  EXPECT_EQ(read_file(dir / "a/trace.index.json"), read_file(dir / "b/trace.index.json"));
}

TEST(TraceFileWriter, AnEmptyTraceIsAnEmptyFileWithNoFrames) {
  TempDir dir;
  const TraceIndex index = write_trace(dir.path(), {});
  EXPECT_TRUE(index.frames.empty());
  EXPECT_EQ(std::filesystem::file_size(dir / "trace.jsonl.zst"), 0u);
}

TEST(TraceFileWriter, FlushPutsEveryLineSoFarInTheFile) {
  TempDir dir;
  TraceFileWriter w(dir / "t.zst", "t.zst");
  w.write_line(line(5, "physical", "win"));
  w.flush();
  EXPECT_EQ(zstd_decompress_file(dir / "t.zst"), line(5, "physical", "win") + "\n");
  w.write_line(line(6, "physical", "win"));
  EXPECT_EQ(w.close().frames.size(), 2u);  // flush ended the first frame early
}

TEST(TraceFileWriter, LinesAfterSealAreDropped) {
  TempDir dir;
  TraceFileWriter w(dir / "t.zst", "t.zst");
  w.write_line(line(5, "physical", "win"));
  const TraceIndex sealed = w.seal();
  w.write_line(line(6, "physical", "win"));
  EXPECT_EQ(w.close(), sealed);
  EXPECT_EQ(zstd_decompress_file(dir / "t.zst"), line(5, "physical", "win") + "\n");
}

TEST(TraceFileWriter, NamesTheFileWhenItCannotCreateIt) {
  try {
    TraceFileWriter w("/nonexistent-dir-for-tracing/trace.jsonl.zst", "trace.jsonl.zst");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir-for-tracing/trace.jsonl.zst"), std::string::npos) << e.what();
  }
}

TEST(TraceFileWriter, AFullDiskIsReportedNamingTheFile) {
  if (!std::filesystem::exists("/dev/full")) GTEST_SKIP() << "no /dev/full here";
  TraceFileWriter w("/dev/full", "trace.jsonl.zst");
  for (const std::string& l : lines_every_10_ms(3000)) {
    try {
      w.write_line(l);
    } catch (const std::runtime_error&) {
      break;  // later lines may learn of the failure already
    }
  }
  try {
    w.close();
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full: cannot write the trace"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tracing
