// Temporary names and atomic writes.
#include <gtest/gtest.h>

#include "experiments/output_files.hpp"
#include "experiments_test_support.hpp"

namespace experiments {
namespace {

TEST(OutputFiles, TemporaryNamesKeepTheExtensionLast) {
  EXPECT_EQ(temporary_path("/a/metrics.json"), "/a/metrics.tmp.json");
  EXPECT_EQ(temporary_path("/a/map.png"), "/a/map.tmp.png");
  EXPECT_EQ(temporary_path("/a/trace.jsonl"), "/a/trace.tmp.jsonl");
  EXPECT_EQ(temporary_path("b/noext"), "b/noext.tmp");
}

TEST(OutputFiles, WriteAtomicallyLeavesOnlyTheFinalFile) {
  testing::TempDir dir;
  write_file_atomically(dir / "m.json", "{\"a\":1}\n");
  write_file_atomically(dir / "m.json", "{\"a\":2}\n");  // replaces
  EXPECT_EQ(testing::read_file(dir / "m.json"), "{\"a\":2}\n");
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir.path())) names.push_back(e.path().filename().string());
  EXPECT_EQ(names, (std::vector<std::string>{"m.json"}));
}

TEST(OutputFiles, FailuresNameTheFile) {
  testing::TempDir dir;
  try {
    write_file_atomically(dir / "missing/m.json", "x");
    FAIL() << "expected an error";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "missing/m.json").string() + ": cannot write the file: No such file or directory");
  }
  EXPECT_THROW(commit_file(dir / "never_written.csv"), OutputError);
}

// /dev/full fails every write with ENOSPC, as a full disk does: nothing reaches the final name and
// the temporary file goes. (A symlink as the temporary name makes the write land there.)
TEST(OutputFiles, AWriteThatFailsLeavesNeitherTheFileNorItsTemporary) {
  testing::TempDir dir;
  std::filesystem::create_symlink("/dev/full", dir / "m.tmp.json");
  try {
    write_file_atomically(dir / "m.json", "{\"a\":1}\n");
    FAIL() << "expected an error";
  } catch (const OutputError& e) {
    EXPECT_EQ(std::string(e.what()), (dir / "m.json").string() + ": cannot write the file: No space left on device");
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "m.json"));
  EXPECT_FALSE(std::filesystem::exists(std::filesystem::symlink_status(dir / "m.tmp.json")));
}

TEST(OutputFiles, AFullDiskLeavesNeitherTheFileNorItsTornTemporary) {
  testing::TempDir dir;
  testing::write_file(dir / "m.json", "old\n");
  std::filesystem::create_symlink("/dev/full", dir / "m.tmp.json");  // takes no byte: ENOSPC
  EXPECT_THROW(write_file_atomically(dir / "m.json", std::string(100000, 'x')), std::runtime_error);
  EXPECT_FALSE(std::filesystem::is_symlink(dir / "m.tmp.json"));
  EXPECT_EQ(testing::read_file(dir / "m.json"), "old\n");  // the complete file it was to replace stays
}

}  // namespace
}  // namespace experiments
