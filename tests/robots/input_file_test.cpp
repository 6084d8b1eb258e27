// The checks on every file a user hands in (robots/input_file.hpp): a regular file of bounded
// size, read whole; folders, devices, FIFOs and files past the limit refused before any read.
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "robots/input_file.hpp"

namespace robots {
namespace {

class InputFile : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("robots_input_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(folder_);
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  std::filesystem::path folder_;
};

std::string refusal(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  try {
    read_input_file(path, max_bytes);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(read)";
}

TEST_F(InputFile, ReadsARegularFileWholeUpToTheLimit) {
  const std::filesystem::path file = folder_ / "a.xml";
  std::ofstream(file, std::ios::binary) << std::string(1000, 'x') << '\0' << "end";
  EXPECT_EQ(read_input_file(file, 1004), std::string(1000, 'x') + std::string(1, '\0') + "end");
  EXPECT_NO_THROW(check_input_file(file, 1004));
  EXPECT_EQ(refusal(file, 1003), "is 1004 bytes, more than the 1003 bytes allowed");
}

TEST_F(InputFile, AHugeFileIsRefusedUnread) {
  const std::filesystem::path file = folder_ / "huge.xml";
  std::ofstream(file, std::ios::binary) << "<scenario>";
  std::filesystem::resize_file(file, std::uintmax_t{200} << 20);  // sparse: 200 MB that take no disk
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(refusal(file, kMaxTextInputBytes), "is 209715200 bytes, more than the 1048576 bytes allowed");
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(1));
}

TEST_F(InputFile, FoldersDevicesAndFifosAreNoFiles) {
  EXPECT_EQ(refusal(folder_, kMaxTextInputBytes), "is a folder, not a file");
  EXPECT_EQ(refusal("/dev/zero", kMaxTextInputBytes), "is a device, not a file");
  EXPECT_EQ(refusal("/dev/null", kMaxTextInputBytes), "is a device, not a file");
  const std::filesystem::path fifo = folder_ / "fifo.xml";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  // nobody writes to it: a reader that opened it for reading would wait for ever
  EXPECT_EQ(refusal(fifo, kMaxTextInputBytes), "is a FIFO, not a file");
  EXPECT_THROW(check_input_file(fifo, kMaxTextInputBytes), std::invalid_argument);
  const std::filesystem::path link = folder_ / "zero.xml";
  std::filesystem::create_symlink("/dev/zero", link);
  EXPECT_EQ(refusal(link, kMaxTextInputBytes), "is a device, not a file");  // links are followed
  EXPECT_EQ(refusal(folder_ / "absent.xml", kMaxTextInputBytes), "no such file");
}

TEST_F(InputFile, AFileWhoseSizeTheSystemDoesNotKnowStillStopsAtTheLimit) {
  // /proc files are regular, of size 0, and hold text
  EXPECT_FALSE(read_input_file("/proc/self/status", kMaxTextInputBytes).empty());
  EXPECT_EQ(refusal("/proc/self/status", 10), "is more than the 10 bytes allowed");
}

}  // namespace
}  // namespace robots
