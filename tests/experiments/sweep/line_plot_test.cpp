// The sweeps' line plots (render/line_plot.hpp, drawn by render/src/coverage_png.cpp with
// coverage.png): curves where the data says, bands, categorical axes, bad input; and that a
// program writing them (this one links the experiments library) loads no video library.
#include <opencv2/core.hpp>

#include <gtest/gtest.h>

#include "../experiments_test_support.hpp"
#include "png_file.hpp"
#include "process_maps.hpp"
#include "render/line_plot.hpp"

namespace render {
namespace {

// Pixels of exactly `colour` in the image's column `x`, top to bottom.
std::vector<int> rows_of(const cv::Mat& image, int x, const Rgb& colour) {
  std::vector<int> rows;
  for (int y = 0; y < image.rows; ++y) {
    const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
    if (p[2] == colour.r && p[1] == colour.g && p[0] == colour.b) rows.push_back(y);
  }
  return rows;
}

PlotSeries flat(double level, std::size_t colour, double band = 0.0) {
  PlotSeries s;
  s.label = "level " + std::to_string(level);
  s.colour = series_colour(colour);
  for (double t : {0.0, 50.0, 100.0}) {
    s.x.push_back(t);
    s.y.push_back(level);
    if (band > 0) {
      s.low.push_back(level - band);
      s.high.push_back(level + band);
    }
  }
  return s;
}

TEST(LinePlot, EachCurveIsDrawnAtItsLevelInItsColour) {
  experiments::testing::TempDir dir;
  LinePlot plot;
  plot.x_from_zero = true;
  plot.series = {flat(0.25, 0), flat(0.75, 1, 0.1)};
  write_line_plot_png(dir / "plot.png", plot);
  const cv::Mat image = test_support::read_png(dir / "plot.png");
  ASSERT_EQ(image.cols, 800);
  ASSERT_EQ(image.rows, 500);
  // the frame spans rows 40..445 for y in [1, 0]: 0.25 near row 344, 0.75 near row 141
  const std::vector<int> low = rows_of(image, 600, series_colour(0));
  const std::vector<int> high = rows_of(image, 600, series_colour(1));
  ASSERT_FALSE(low.empty());
  ASSERT_FALSE(high.empty());
  EXPECT_NEAR(low.front(), 344, 3);
  EXPECT_NEAR(high.front(), 141, 3);
  // the band: pale pixels, neither white nor the curve's colour, just above the upper curve
  const cv::Vec3b band = image.at<cv::Vec3b>(141 - 20, 600);
  EXPECT_NE(band, cv::Vec3b(255, 255, 255));
  EXPECT_GT(static_cast<int>(band[0]) + band[1] + band[2], 400);
}

TEST(LinePlot, ACategoricalAxisPutsOnePointPerCategory) {
  experiments::testing::TempDir dir;
  LinePlot plot;
  plot.x_categories = {"null", "curiosity", "frontier"};
  PlotSeries s;
  s.colour = series_colour(2);
  s.markers = true;
  s.x = {0, 1, 2};
  s.y = {0.1, 0.5, 0.9};
  s.low = {0.05, 0.4, 0.8};
  s.high = {0.15, 0.6, 1.0};
  plot.series = {s};
  write_line_plot_png(dir / "plot.png", plot);
  const cv::Mat image = test_support::read_png(dir / "plot.png");
  // three slots over the frame's 705 px from x = 70: centres at 188, 423, 658
  for (int x : {188, 423, 658}) EXPECT_FALSE(rows_of(image, x, series_colour(2)).empty()) << x;
}

TEST(LinePlot, RejectsBadSeries) {
  experiments::testing::TempDir dir;
  const auto message = [&](const LinePlot& plot) -> std::string {
    try {
      write_line_plot_png(dir / "plot.png", plot);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  LinePlot plot;
  EXPECT_EQ(message(plot), "line plot: no points");
  plot.series = {flat(0.5, 0)};
  plot.series[0].y.pop_back();
  EXPECT_EQ(message(plot), "line plot: series 0 (level 0.500000): x and y differ in size");
  plot.series = {flat(0.5, 0), flat(0.5, 1)};
  plot.series[1].y[2] = 1.5;
  EXPECT_EQ(message(plot), "line plot: series 1 (level 0.500000), point 2: 1.500, expected a fraction in [0, 1]");
  plot.series = {flat(0.5, 0)};
  plot.series[0].x[1] = -1;
  EXPECT_EQ(message(plot), "line plot: series 0 (level 0.500000), point 1: x goes backwards");
  plot.series = {flat(0.5, 0, 0.1)};
  plot.series[0].low.pop_back();
  EXPECT_EQ(message(plot), "line plot: series 0 (level 0.500000): low and high need one value per point");
  plot.series = {flat(0.5, 0)};
  plot.series[0].y[0] = std::nan("");
  EXPECT_EQ(message(plot), "line plot: series 0 (level 0.500000), point 0: a value is not finite");
  plot.series = {flat(0.5, 0)};
  plot.width = 100;
  EXPECT_EQ(message(plot), "line plot: the image must be at least 200 x 150 pixels");
  EXPECT_FALSE(std::filesystem::exists(dir / "plot.png"));
}

TEST(LinePlot, WritingAPlotLoadsNoVideoLibrary) {
  experiments::testing::TempDir dir;
  LinePlot plot;
  plot.series = {flat(0.5, 0)};
  write_line_plot_png(dir / "plot.png", plot);
  ASSERT_EQ(test_support::read_png(dir / "plot.png").cols, 800);
  EXPECT_EQ(test_support::mapped_libraries(test_support::video_library_prefixes()), std::vector<std::string>{});
}

TEST(LinePlot, AnUnwritablePathNamesTheFile) {
  LinePlot plot;
  plot.series = {flat(0.5, 0)};
  try {
    write_line_plot_png("/nonexistent-folder/plot.png", plot);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/plot.png"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace render
