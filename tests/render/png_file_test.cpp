// PNG files through libpng both ways: render's writer (detail::write_png, behind map.png,
// coverage.png and the line plots) and the tests' reader (tests/support/png_file.hpp).
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "expect_error.hpp"
#include "image_files.hpp"
#include "png_file.hpp"
#include "temp_dir.hpp"

namespace render {
namespace {

using test_support::png_channels;
using test_support::read_png;
using testing::TempDir;

// Every channel different from the others and from pixel to pixel.
cv::Mat pattern(int rows, int cols, int channels) {
  cv::Mat image(rows, cols, CV_8UC(channels));
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) {
      for (int c = 0; c < channels; ++c) image.ptr<std::uint8_t>(y)[x * channels + c] = static_cast<std::uint8_t>(7 * x + 13 * y + 61 * c);
    }
  }
  return image;
}

bool identical(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0.0;
}

TEST(PngFile, BgrRoundTripsExactly) {
  TempDir dir;
  const cv::Mat image = pattern(37, 53, 3);
  detail::write_png(dir / "bgr.png", image);
  EXPECT_EQ(png_channels(dir / "bgr.png"), 3);
  EXPECT_TRUE(identical(read_png(dir / "bgr.png"), image));
  // blue stays blue: the file is RGB, the Mats are BGR on both sides
  detail::write_png(dir / "blue.png", cv::Mat(2, 2, CV_8UC3, cv::Scalar(255, 0, 0)));
  EXPECT_EQ(read_png(dir / "blue.png").at<cv::Vec3b>(1, 1), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(read_png(dir / "blue.png", 4).at<cv::Vec4b>(1, 1), cv::Vec4b(255, 0, 0, 255));
}

TEST(PngFile, GreyIsStoredAsGreyAndReadsBackAsGreyOrBgr) {
  TempDir dir;
  const cv::Mat image = pattern(20, 31, 1);
  detail::write_png(dir / "grey.png", image);
  EXPECT_EQ(png_channels(dir / "grey.png"), 1);
  EXPECT_TRUE(identical(read_png(dir / "grey.png", 1), image));
  cv::Mat expanded;
  cv::merge(std::vector<cv::Mat>{image, image, image}, expanded);
  EXPECT_TRUE(identical(read_png(dir / "grey.png"), expanded));  // as cv::imread would give it
}

TEST(PngFile, BgraKeepsItsAlpha) {
  TempDir dir;
  const cv::Mat image = pattern(9, 10, 4);
  detail::write_png(dir / "bgra.png", image);
  EXPECT_EQ(png_channels(dir / "bgra.png"), 4);
  EXPECT_TRUE(identical(read_png(dir / "bgra.png", 4), image));
}

TEST(PngFile, APartOfALargerImageWritesOnlyThatPart) {
  TempDir dir;
  const cv::Mat whole = pattern(40, 60, 3);
  const cv::Mat part = whole(cv::Rect(5, 7, 21, 11));  // rows longer than the part's width
  ASSERT_FALSE(part.isContinuous());
  detail::write_png(dir / "part.png", part);
  EXPECT_TRUE(identical(read_png(dir / "part.png"), part));
}

TEST(PngFile, AMissingFolderIsAOneLineErrorNamingTheFile) {
  const std::filesystem::path path = "/nonexistent-folder/image.png";
  testing::expect_error<std::runtime_error>([&] { detail::write_png(path, pattern(4, 4, 3)); },
                                            "cannot write '/nonexistent-folder/image.png': No such file or directory");
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(PngFile, AnUnwritableImageIsAnErrorNamingTheFile) {
  TempDir dir;
  testing::expect_error<std::runtime_error>([&] { detail::write_png(dir / "f.png", cv::Mat(4, 4, CV_32FC3)); },
                                            "f.png': pixels of type CV_32FC3");
  testing::expect_error<std::runtime_error>([&] { detail::write_png(dir / "e.png", cv::Mat()); }, "e.png': the image is empty");
  testing::expect_error<std::runtime_error>([&] { detail::write_png(dir.path(), pattern(4, 4, 3)); },
                                            dir.path().string() + "': Is a directory");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));
}

TEST(PngFile, TheReaderNamesAFileItCannotRead) {
  TempDir dir;
  testing::expect_error<std::runtime_error>([&] { read_png(dir / "missing.png"); }, "cannot read '");
  std::ofstream(dir / "text.png") << "not a PNG\n";
  testing::expect_error<std::runtime_error>([&] { read_png(dir / "text.png"); }, "text.png': ");
  detail::write_png(dir / "ok.png", pattern(2, 2, 3));
  testing::expect_error<std::invalid_argument>([&] { read_png(dir / "ok.png", 2); }, "channels must be 1, 3 or 4");
}

}  // namespace
}  // namespace render
