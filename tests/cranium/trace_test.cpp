// Trace sinks (src/cranium/src/trace.cpp).
#include <cranium/trace.hpp>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace cranium {
namespace {

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(MemoryTraceSink, KeepsLinesInOrderAndJoinsThem) {
  MemoryTraceSink sink;
  sink.write_line(R"({"a":1})");
  sink.write_line(R"({"b":2})");
  EXPECT_EQ(sink.lines(), (std::vector<std::string>{R"({"a":1})", R"({"b":2})"}));
  EXPECT_EQ(sink.joined(), "{\"a\":1}\n{\"b\":2}\n");
  sink.clear();
  EXPECT_TRUE(sink.lines().empty());
  EXPECT_EQ(sink.joined(), "");
}

TEST(JsonLinesFileSink, AppendsOneLinePerObject) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("cranium_trace_test_" + std::to_string(::getpid()) + ".jsonl");
  std::filesystem::remove(path);
  {
    JsonLinesFileSink sink(path.string());
    sink.write_line(R"({"a":1})");
    sink.flush();
    EXPECT_EQ(read_file(path), "{\"a\":1}\n");
  }
  {
    JsonLinesFileSink again(path.string());  // appends, never truncates
    again.write_line(R"({"b":2})");
  }
  EXPECT_EQ(read_file(path), "{\"a\":1}\n{\"b\":2}\n");
  std::filesystem::remove(path);
}

TEST(JsonLinesFileSink, KeepsEveryLineInOrderAcrossItsWriteBlocks) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("cranium_trace_blocks_" + std::to_string(::getpid()) + ".jsonl");
  std::filesystem::remove(path);
  std::string expected;
  {
    JsonLinesFileSink sink(path.string());
    for (int i = 0; i < 40000; ++i) {  // about 1.2 MB: several blocks, the last one partial
      const std::string line = R"({"i":)" + std::to_string(i) + R"(,"pad":"abcdefghij"})";
      sink.write_line(line);
      expected += line + '\n';
    }
    EXPECT_LT(std::filesystem::file_size(path), expected.size());  // the rest is still collected
  }  // the destructor writes it
  EXPECT_EQ(read_file(path), expected);
  std::filesystem::remove(path);
}

TEST(JsonLinesFileSink, NamesThePathWhenItCannotWrite) {
  ASSERT_TRUE(std::filesystem::exists("/dev/full")) << "the test needs /dev/full (Linux)";
  JsonLinesFileSink sink("/dev/full");  // opens, but every write fails: no space left
  sink.write_line(R"({"a":1})");
  try {
    sink.flush();
    FAIL() << "flushing to /dev/full did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/full"), std::string::npos) << e.what();
  }
}

TEST(JsonLinesFileSink, NamesThePathWhenItCannotOpen) {
  const std::string path = "/nonexistent-dir-for-cranium/trace.jsonl";
  try {
    JsonLinesFileSink sink(path);
    FAIL() << "opening " << path << " did not throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cranium
