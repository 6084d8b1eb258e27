#include "render/coverage_png.hpp"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "expect_error.hpp"
#include "png_file.hpp"
#include "temp_dir.hpp"

namespace render {
namespace {

using testing::TempDir;

std::vector<CoverageSample> rising(int n, double duration) {
  std::vector<CoverageSample> samples;
  for (int i = 0; i < n; ++i) {
    const double t = duration * i / (n - 1);
    samples.push_back({t, std::sqrt(t / duration) * 0.9});
  }
  return samples;
}

// Pixels within `tolerance` of the curve colour.
cv::Mat curve_mask(const cv::Mat& image, const Rgb& line, int tolerance = 30) {
  cv::Mat mask;
  cv::inRange(image, cv::Scalar(line.b - tolerance, line.g - tolerance, line.r - tolerance),
              cv::Scalar(line.b + tolerance, line.g + tolerance, line.r + tolerance), mask);
  return mask;
}

// Mean row of the curve's pixels in columns [x0, x1).
double mean_curve_row(const cv::Mat& mask, int x0, int x1) {
  const cv::Moments m = cv::moments(mask(cv::Rect(x0, 0, x1 - x0, mask.rows)), true);
  return m.m00 > 0 ? m.m01 / m.m00 : -1.0;
}

TEST(CoveragePng, HasTheRequestedSize) {
  TempDir dir;
  CoveragePngOptions options;
  options.width = 640;
  options.height = 400;
  write_coverage_png(dir / "coverage.png", rising(50, 60.0), options);
  const cv::Mat image = test_support::read_png(dir / "coverage.png");
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 640);
  EXPECT_EQ(image.rows, 400);
}

TEST(CoveragePng, CurveRisesWithCoverage) {
  TempDir dir;
  const CoveragePngOptions options;
  write_coverage_png(dir / "coverage.png", rising(100, 300.0), options);
  const cv::Mat mask = curve_mask(test_support::read_png(dir / "coverage.png"), options.line);
  ASSERT_GT(cv::countNonZero(mask), 300);
  const double left = mean_curve_row(mask, 80, 200);
  const double right = mean_curve_row(mask, 600, 760);
  ASSERT_GT(left, 0.0);
  ASSERT_GT(right, 0.0);
  EXPECT_GT(left, right + 100.0);  // image rows grow downwards: higher coverage is a smaller row
}

TEST(CoveragePng, ConstantCoverageIsAFlatLine) {
  TempDir dir;
  const CoveragePngOptions options;
  write_coverage_png(dir / "coverage.png", std::vector<CoverageSample>{{0.0, 0.5}, {10.0, 0.5}, {20.0, 0.5}}, options);
  const cv::Mat mask = curve_mask(test_support::read_png(dir / "coverage.png"), options.line);
  EXPECT_NEAR(mean_curve_row(mask, 100, 200), mean_curve_row(mask, 600, 700), 1.0);
}

TEST(CoveragePng, DrawsAxesTicksAndLabels) {
  TempDir dir;
  write_coverage_png(dir / "coverage.png", rising(20, 120.0));
  const cv::Mat image = test_support::read_png(dir / "coverage.png");
  cv::Mat ink;
  cv::inRange(image, cv::Scalar(0, 0, 0), cv::Scalar(100, 100, 100), ink);
  const auto inked = [&](cv::Rect area) { return cv::countNonZero(ink(area)); };
  EXPECT_GT(inked({0, 40, 68, 400}), 100);    // y tick labels and the y title, left margin
  EXPECT_GT(inked({70, 447, 700, 50}), 100);  // x tick labels and the x title, bottom margin
  EXPECT_GT(inked({100, 0, 600, 35}), 100);   // the title
  EXPECT_GT(inked({70, 40, 2, 400}), 300);    // the y axis
}

TEST(CoveragePng, RejectsBadSamples) {
  TempDir dir;
  const auto rejects = [&](std::vector<CoverageSample> samples, CoveragePngOptions options, const char* expected) {
    testing::expect_error([&] { write_coverage_png(dir / "coverage.png", samples, options); }, expected);
  };
  rejects({}, {}, "no coverage samples");
  rejects({{0.0, 0.1}, {2.0, 0.2}, {1.0, 0.3}}, {}, "sample 2 goes back in time");
  rejects({{0.0, 0.1}, {1.0, 1.2}}, {}, "sample 1 has coverage 1.200");
  rejects({{0.0, 0.1}, {std::nan(""), 0.2}}, {}, "sample 1 has a non-finite time");
  rejects({{0.0, -0.1}}, {}, "sample 0 has coverage");
  CoveragePngOptions tiny;
  tiny.width = 100;
  tiny.height = 100;
  rejects({{0.0, 0.1}}, tiny, "at least 200 x 150");
  EXPECT_FALSE(std::filesystem::exists(dir / "coverage.png"));
}

TEST(CoveragePng, AnUnwritablePathNamesTheFile) {
  testing::expect_error<std::runtime_error>(
      [] { write_coverage_png("/nonexistent-folder/coverage.png", rising(5, 10.0)); }, "/nonexistent-folder/coverage.png");
}

}  // namespace
}  // namespace render
