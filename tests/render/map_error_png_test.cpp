#include "render/map_error_png.hpp"

#include <stdexcept>

#include <gtest/gtest.h>

#include "expect_error.hpp"
#include "pixel_checks.hpp"
#include "png_file.hpp"
#include "temp_dir.hpp"

namespace render {
namespace {

using testing::TempDir;

// 50 x 40 cells: unknown but for one cell of each verdict along the bottom row.
MapErrorGrid verdicts() {
  MapErrorGrid g;
  g.width = 50;
  g.height = 40;
  g.cells.assign(50 * 40, MapErrorCell::unknown);
  g.cells[1] = MapErrorCell::right_free;
  g.cells[2] = MapErrorCell::right_occupied;
  g.cells[3] = MapErrorCell::false_free;
  g.cells[4] = MapErrorCell::false_occupied;
  return g;
}

using testing::bgr;

TEST(MapErrorPng, PaintsEachVerdictInItsColourBelowTheBanner) {
  TempDir dir;
  const MapPngOptions options;  // max side 800 px: 16 px per cell
  const ImageSize size = write_map_error_png(dir / "map_error.png", verdicts(), "accuracy 97 %", options);
  EXPECT_EQ(size, (ImageSize{800, 640 + options.banner_px}));
  const cv::Mat image = test_support::read_png(dir / "map_error.png");
  ASSERT_EQ(image.cols, 800);
  const MapErrorStyle style;
  // the grid's row 0 is the image's bottom row
  const auto at = [&](int col) { return image.at<cv::Vec3b>(image.rows - 8, col * 16 + 8); };
  EXPECT_EQ(at(0), bgr(style.unknown));
  EXPECT_EQ(at(1), bgr(style.right_free));
  EXPECT_EQ(at(2), bgr(style.right_occupied));
  EXPECT_EQ(at(3), bgr(style.false_free));
  EXPECT_EQ(at(4), bgr(style.false_occupied));
  EXPECT_EQ(image.at<cv::Vec3b>(options.banner_px + 8, 8), bgr(style.unknown));  // the top row
  // the three verdict colours differ from each other and from the unknown grey
  EXPECT_NE(style.right_free, style.false_free);
  EXPECT_NE(style.right_occupied, style.false_occupied);
  EXPECT_NE(style.false_free, style.false_occupied);
}

TEST(MapErrorPng, RejectsAGridWhoseCellsDoNotMatchItsSizeAndNamesAFileItCannotWrite) {
  TempDir dir;
  MapErrorGrid g = verdicts();
  g.cells.pop_back();
  testing::expect_error([&] { write_map_error_png(dir / "map_error.png", g, ""); }, "map_error.png: 1999 cells, expected width * height = 2000");
  EXPECT_THROW(write_map_error_png(dir / "map_error.png", MapErrorGrid{}, ""), std::invalid_argument);
  g = verdicts();
  g.cells[7] = static_cast<MapErrorCell>(9);
  EXPECT_THROW(write_map_error_png(dir / "map_error.png", g, ""), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir / "map_error.png"));
  EXPECT_THROW(write_map_error_png(dir / "no/such/folder/map_error.png", verdicts(), ""), std::runtime_error);
}

}  // namespace
}  // namespace render
