#include "render/map_png.hpp"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "expect_error.hpp"
#include "pixel_checks.hpp"
#include "png_file.hpp"
#include "temp_dir.hpp"

namespace render {
namespace {

using testing::TempDir;

// A 100 x 80 map at 0.1 m: unknown everywhere, a free room with an occupied border inside.
MapOverlay room_map() {
  MapOverlay map;
  map.grid.width = 100;
  map.grid.height = 80;
  map.grid.resolution = 0.1;
  map.grid.origin = {-5.0, -4.0};
  map.grid.cells.assign(100 * 80, -1);
  for (int row = 10; row < 70; ++row) {
    for (int col = 10; col < 90; ++col) {
      const bool border = row == 10 || row == 69 || col == 10 || col == 89;
      map.grid.cells[row * 100 + col] = border ? 100 : 0;
    }
  }
  return map;
}

using testing::bgr;

int max_channel_difference(const cv::Vec3b& a, const cv::Vec3b& b) {
  int worst = 0;
  for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(int(a[k]) - int(b[k])));
  return worst;
}

// The pixel at the centre of map cell (col, row); row 0 is the grid's bottom row.
cv::Vec3b cell_pixel(const cv::Mat& image, int col, int row, int cell_px, int banner_px, int grid_height) {
  return image.at<cv::Vec3b>(banner_px + (grid_height - 1 - row) * cell_px + cell_px / 2, col * cell_px + cell_px / 2);
}

TEST(MapPng, HasTheDocumentedSize) {
  TempDir dir;
  const MapOverlay map = room_map();
  MapPngOptions options;  // max side 800 px: 8 px per cell
  const ImageSize size = write_map_png(dir / "map.png", map, 0.5, options);
  EXPECT_EQ(size, (ImageSize{800, 640 + options.banner_px}));
  EXPECT_EQ(size, map_png_size(map.grid, options));
  const cv::Mat image = test_support::read_png(dir / "map.png");
  ASSERT_FALSE(image.empty());
  EXPECT_EQ(image.cols, 800);
  EXPECT_EQ(image.rows, 640 + options.banner_px);
}

TEST(MapPng, ShadesCellsByOccupancy) {
  TempDir dir;
  MapOverlay map = room_map();
  map.grid.cells[40 * 100 + 50] = 50;  // half-certain, in the room
  const MapPngOptions options;
  write_map_png(dir / "map.png", map, 0.5, options);
  const cv::Mat image = test_support::read_png(dir / "map.png");
  const auto at = [&](int col, int row) { return cell_pixel(image, col, row, 8, options.banner_px, 80); };
  EXPECT_EQ(at(2, 2), bgr(options.style.unknown));
  EXPECT_EQ(at(30, 30), bgr(options.style.free));
  EXPECT_EQ(at(10, 30), bgr(options.style.occupied));
  const cv::Vec3b half = at(50, 40);
  EXPECT_GT(half[0], options.style.occupied.b);
  EXPECT_LT(half[0], options.style.free.b);
}

TEST(MapPng, PathPixelsHaveThePathColour) {
  TempDir dir;
  MapOverlay map = room_map();
  for (double x = -3.0; x <= 3.0; x += 0.1) map.path.push_back({x, 0.05});  // along row 40
  MapPngOptions options;
  options.style.path_thickness_px = 3;
  write_map_png(dir / "map.png", map, 0.25, options);
  const cv::Mat image = test_support::read_png(dir / "map.png");
  // the path runs through the middle of cell row 40, from column 20 to 80
  for (int col = 25; col <= 75; col += 10) {
    const int x = col * 8 + 4;
    const int y = options.banner_px + (80 - 40) * 8 - 4;  // y = 0.05 m is half a cell above row 40's bottom
    EXPECT_LE(max_channel_difference(image.at<cv::Vec3b>(y, x), bgr(options.style.path)), 12)
        << "column " << col;
  }
  // and nowhere near the top of the room
  EXPECT_EQ(cell_pixel(image, 50, 60, 8, options.banner_px, 80), bgr(options.style.free));
}

TEST(MapPng, MarksTheRobotAttentionNoveltyAndTarget) {
  TempDir dir;
  MapOverlay plain = room_map();
  MapOverlay marked = room_map();
  marked.robot = Pose2{0.0, 0.0, 0.0};
  marked.attention = Vec2{2.0, 1.0};
  marked.novelty = {{{-2.0, 2.0}, 0.5}};
  marked.behavior_target = Vec2{-2.0, -2.0};
  const MapPngOptions options;
  write_map_png(dir / "plain.png", plain, 0.5, options);
  write_map_png(dir / "marked.png", marked, 0.5, options);
  const cv::Mat a = test_support::read_png(dir / "plain.png");
  const cv::Mat b = test_support::read_png(dir / "marked.png");
  // each mark's colour appears at its place: cell (col, row) of map point (x, y) is ((x+5)/0.1, (y+4)/0.1)
  EXPECT_EQ(cell_pixel(b, 50, 40, 8, options.banner_px, 80), bgr(options.style.robot));
  EXPECT_EQ(cell_pixel(b, 30, 60, 8, options.banner_px, 80), bgr(options.style.novelty));
  EXPECT_NE(cell_pixel(a, 30, 60, 8, options.banner_px, 80), bgr(options.style.novelty));
  // map point (x, y) is pixel ((x + 5) * 80, banner + (4 - y) * 80): 8 px per 0.1 m cell
  const auto pixel = [&](const cv::Mat& image, double x, double y) {
    return image.at<cv::Vec3b>(options.banner_px + static_cast<int>(std::lround((4.0 - y) * 80.0)),
                               static_cast<int>(std::lround((x + 5.0) * 80.0)));
  };
  EXPECT_LE(max_channel_difference(pixel(b, 1.0, 0.5), bgr(options.style.attention)), 40);  // halfway along the arrow
  EXPECT_LE(max_channel_difference(pixel(b, -2.0, -2.0), bgr(options.style.target)), 12);  // the target's cross
  EXPECT_EQ(pixel(a, -2.0, -2.0), bgr(options.style.free));
}

TEST(MapPng, WritesTheCoverageInTheBanner) {
  TempDir dir;
  const MapOverlay map = room_map();
  const MapPngOptions options;
  write_map_png(dir / "a.png", map, 0.724, options);
  write_map_png(dir / "b.png", map, 0.113, options);
  const cv::Mat a = test_support::read_png(dir / "a.png");
  const cv::Mat b = test_support::read_png(dir / "b.png");
  const cv::Rect banner(0, 0, a.cols, options.banner_px);
  cv::Mat dark;
  cv::inRange(a(banner), cv::Scalar(0, 0, 0), cv::Scalar(120, 120, 120), dark);
  EXPECT_GT(cv::countNonZero(dark), 50);                         // there is text
  EXPECT_GT(cv::norm(a(banner), b(banner), cv::NORM_L1), 1000.0);  // and it says the number
  const cv::Rect below(0, options.banner_px, a.cols, a.rows - options.banner_px);
  EXPECT_EQ(cv::norm(a(below), b(below), cv::NORM_L1), 0.0);
}

TEST(MapPng, DrawsAReadyGreyImageAsGiven) {
  TempDir dir;
  MapOverlay map;
  map.grid.width = 4;
  map.grid.height = 2;
  map.grid.image = {0, 50, 100, 150, 200, 210, 220, 255};  // bottom row first
  MapPngOptions options;
  options.max_side_px = 40;  // 10 px per cell
  write_map_png(dir / "map.png", map, std::nan(""), options);
  const cv::Mat image = test_support::read_png(dir / "map.png");
  EXPECT_EQ(cell_pixel(image, 1, 0, 10, options.banner_px, 2), cv::Vec3b(50, 50, 50));
  EXPECT_EQ(cell_pixel(image, 3, 1, 10, options.banner_px, 2), cv::Vec3b(255, 255, 255));
}

TEST(MapPng, RejectsMalformedMaps) {
  TempDir dir;
  const auto rejects = [&](const MapOverlay& map, double coverage, const char* expected) {
    testing::expect_error([&] { write_map_png(dir / "map.png", map, coverage); }, expected);
  };
  MapOverlay map = room_map();
  map.grid.cells.pop_back();
  rejects(map, 0.5, "expected width * height");
  map = room_map();
  map.grid.image.assign(8000, 255);
  rejects(map, 0.5, "not both");
  map = room_map();
  map.grid.cells[7] = 120;
  rejects(map, 0.5, "cell 7 is 120");
  map = room_map();
  map.grid.resolution = 0.0;
  rejects(map, 0.5, "resolution");
  map = room_map();
  map.path.push_back({std::nan(""), 0.0});
  rejects(map, 0.5, "path point 0");
  rejects(room_map(), 1.5, "coverage");
  rejects(MapOverlay{}, 0.5, "empty");
  EXPECT_FALSE(std::filesystem::exists(dir / "map.png"));
}

TEST(MapPng, AnUnwritablePathNamesTheFile) {
  testing::expect_error<std::runtime_error>([] { write_map_png("/nonexistent-folder/map.png", room_map(), 0.5); },
                                            "/nonexistent-folder/map.png");
}

}  // namespace
}  // namespace render
