// The check that a video file was written to its end (src/mp4_boxes.hpp): OpenCV's writer
// reports no error on a full disk, so a file cut short or without its moov box must be caught
// before it is renamed to video.mp4. Real files from the writer pass it in video_file_test.
#include <cstdint>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "mp4_boxes.hpp"
#include "temp_dir.hpp"

namespace render {
namespace {

std::string box(const std::string& type, std::size_t payload) {
  const std::uint32_t size = static_cast<std::uint32_t>(8 + payload);
  std::string b;
  for (int shift = 24; shift >= 0; shift -= 8) b += static_cast<char>((size >> shift) & 0xff);
  return b + type + std::string(payload, '\x01');
}

std::optional<std::string> problem_of(const testing::TempDir& dir, const std::string& bytes) {
  const std::filesystem::path file = dir.path() / "v.mp4";
  std::ofstream(file, std::ios::binary) << bytes;
  return detail::mp4_problem(file);
}

TEST(Mp4Boxes, AFileOfWholeBoxesWithItsIndexIsComplete) {
  testing::TempDir dir;
  EXPECT_EQ(problem_of(dir, box("ftyp", 16) + box("free", 0) + box("mdat", 1000) + box("moov", 200)), std::nullopt);
  // a 64-bit size, and a last box whose size 0 means "to the end of the file"
  std::string large = std::string("\0\0\0\1mdat", 8) + std::string("\0\0\0\0\0\0\0\x18", 8) + std::string(8, 'x');
  EXPECT_EQ(problem_of(dir, box("ftyp", 16) + large + std::string("\0\0\0\0moov", 8) + "index"), std::nullopt);
}

TEST(Mp4Boxes, WhatAFullDiskLeavesIsIncomplete) {
  testing::TempDir dir;
  const std::string ftyp = box("ftyp", 16);
  EXPECT_EQ(problem_of(dir, ftyp + box("mdat", 1000)), "no moov box (its index, written last, is missing: was the disk full?)");
  EXPECT_EQ(problem_of(dir, ftyp + box("mdat", 1000).substr(0, 500)), "its 'mdat' box runs past the end of the file (cut short)");
  EXPECT_EQ(problem_of(dir, ftyp + box("mdat", 10) + "moo"), "it ends inside a box header (cut short)");
  EXPECT_EQ(problem_of(dir, ftyp + box("moov", 10)), "no mdat box (no frames)");
  EXPECT_EQ(problem_of(dir, box("mdat", 10) + box("moov", 10)), "no ftyp box");
  EXPECT_EQ(problem_of(dir, std::string(4096, '\0')), "no ftyp box");  // zeros: one box to the end
}

}  // namespace
}  // namespace render
