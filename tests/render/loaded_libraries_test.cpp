// The reason the video module exists: a process that writes map.png and coverage.png (every
// episode does) but never records maps none of OSMesa, imgcodecs, videoio or FFmpeg's codecs.
// (render_gl_tests' VideoModuleLoaded tests show the same check finding them once it records.)
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "process_maps.hpp"
#include "render/coverage_png.hpp"
#include "render/map_png.hpp"
#include "temp_dir.hpp"

namespace render {
namespace {

TEST(LoadedLibraries, WritingMapAndCoveragePngsLoadsNoVideoLibrary) {
  testing::TempDir dir;
  MapOverlay map;
  map.grid.width = 20;
  map.grid.height = 10;
  map.grid.resolution = 0.1;
  map.grid.cells.assign(200, 0);
  map.path = {{0.1, 0.1}, {1.5, 0.5}};
  map.robot = Pose2{1.5, 0.5, 0.0};
  write_map_png(dir / "map.png", map, 0.4);
  write_coverage_png(dir / "coverage.png", std::vector<CoverageSample>{{0.0, 0.0}, {5.0, 0.2}, {10.0, 0.4}});
  ASSERT_TRUE(std::filesystem::exists(dir / "map.png"));
  ASSERT_TRUE(std::filesystem::exists(dir / "coverage.png"));
  EXPECT_EQ(test_support::mapped_libraries(test_support::video_library_prefixes()), std::vector<std::string>{});
  // the check sees libraries that are there
  EXPECT_EQ(test_support::mapped_libraries({"libpng16.so"}).size(), 1u);
}

}  // namespace
}  // namespace render
