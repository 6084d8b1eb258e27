// Floor plans too large for the machine are refused with a one-line error naming the YAML file
// and the line at fault, before anything large is allocated (robots' map loader). These belong
// with tests/robots/map_yaml_test.cpp; they live here with the other limits of issue 7.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "robots/map_world.hpp"
#include "robots/world.hpp"

namespace {

class MapLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("overload_maps_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(folder_);
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }

  std::filesystem::path write(const std::string& name, const std::string& bytes) const {
    std::ofstream(folder_ / name, std::ios::binary) << bytes;
    return folder_ / name;
  }
  // image on line 1, resolution on line 2, origin on line 3
  std::filesystem::path yaml(const std::string& image, double resolution = 0.05,
                             const std::string& origin = "[0, 0, 0]") const {
    return write("map.yaml", "image: " + image + "\nresolution: " + std::to_string(resolution) +
                                 "\norigin: " + origin + "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  }
  std::string grey_pgm(int width, int height, char level) const {
    return "P5\n" + std::to_string(width) + " " + std::to_string(height) + "\n255\n" +
           std::string(static_cast<std::size_t>(width) * height, level);
  }

  // The error of loading `yaml_path` as a world; fails the test if it loads.
  static std::string load_error(const std::filesystem::path& yaml_path) {
    try {
      robots::World::from_map_yaml(yaml_path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    ADD_FAILURE() << yaml_path << " loaded";
    return "";
  }
  static void expect_one_line_naming(const std::string& message, const std::string& where,
                                     const std::string& what) {
    EXPECT_EQ(message.rfind(where, 0), 0u) << message;
    EXPECT_NE(message.find(what), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }

  static long peak_rss_kb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
  }

  std::filesystem::path folder_;
};

TEST_F(MapLimits, PgmHeaderClaimingTenBillionPixelsIsRefused) {
  write("huge.pgm", "P5\n100000 100000\n255\n" + std::string(64, '\xff'));
  const auto path = yaml("huge.pgm");
  expect_one_line_naming(load_error(path), path.string() + ":1:", "image too large: 100000 x 100000 pixels");
}

TEST_F(MapLimits, TruncatedRasterIsRefusedBeforeItIsAllocated) {
  // 4000 x 4000 is within the pixel limit, but the file holds 64 of its 16 million samples:
  // reading it must not first allocate (and zero) 128 MB of grey levels
  write("short.pgm", "P5\n4000 4000\n255\n" + std::string(64, '\xff'));
  const auto path = yaml("short.pgm");
  const long before_kb = peak_rss_kb();
  expect_one_line_naming(load_error(path), path.string() + ":1:", "truncated PGM/PPM raster");
  EXPECT_LT(peak_rss_kb() - before_kb, 64 * 1024);
}

TEST_F(MapLimits, AsciiRasterTooShortForItsHeaderIsRefused) {
  write("short.pgm", "P2\n3000 3000\n255\n0 0 0 0\n");
  const auto path = yaml("short.pgm");
  expect_one_line_naming(load_error(path), path.string() + ":1:", "truncated PGM/PPM raster");
}

TEST_F(MapLimits, HeaderNumberTooLongIsRefused) {
  write("long.pgm", "P5\n99999999999999999999 1\n255\n\xff");
  const auto path = yaml("long.pgm");
  expect_one_line_naming(load_error(path), path.string() + ":1:", "PGM/PPM number too large");
}

TEST_F(MapLimits, PngHeaderClaimingTooManyPixelsIsRefused) {
  // the PNG signature and an IHDR chunk claiming 100000 x 100000 (no image data follows)
  std::string png = "\x89PNG\r\n\x1a\n";
  png += std::string("\0\0\0\x0dIHDR", 8);
  png += std::string("\0\x01\x86\xa0\0\x01\x86\xa0\x08\0\0\0\0", 13);
  write("huge.png", png);
  const auto path = yaml("huge.png");
  expect_one_line_naming(load_error(path), path.string() + ":1:", "image too large: 100000 x 100000 pixels");
}

TEST_F(MapLimits, ImageFileLargerThanTheLimitIsRefusedUnread) {
  write("big.pgm", "P5\n10 10\n255\n");
  std::filesystem::resize_file(folder_ / "big.pgm", robots::kMaxMapImageBytes + 1);  // sparse
  const auto path = yaml("big.pgm");
  expect_one_line_naming(load_error(path), path.string() + ":1:", "the image file is 536870913 bytes, more than the");
}

TEST_F(MapLimits, SmallImageAtAKilometrePerPixelIsRefusedAtItsResolution) {
  write("room.pgm", grey_pgm(10, 10, '\xff'));
  const auto path = yaml("room.pgm", 1000.0);
  expect_one_line_naming(load_error(path), path.string() + ":2:", "resolution: the map would span");
}

TEST_F(MapLimits, MapFarFromTheWorldOriginIsRefusedAtItsOrigin) {
  write("room.pgm", grey_pgm(10, 10, '\xff'));
  const auto path = yaml("room.pgm", 0.1, "[1000000, 0, 0]");
  expect_one_line_naming(load_error(path), path.string() + ":3:", "origin: the map and the world's origin");
}

TEST_F(MapLimits, NoiseImageWithTooManyWallBoxesIsRefused) {
  // a checkerboard: every blocked pixel its own box, 45000 of them
  std::string pgm = "P5\n300 300\n255\n";
  for (int r = 0; r < 300; ++r) {
    for (int c = 0; c < 300; ++c) pgm += (r + c) % 2 ? '\xff' : '\0';
  }
  write("noise.pgm", pgm);
  const auto path = yaml("noise.pgm");
  expect_one_line_naming(load_error(path), path.string() + ":", "45000 boxes (at most 20000)");
}

TEST_F(MapLimits, MapsWithinTheLimitsStillLoad) {
  write("room.pgm", "P5\n20 20\n255\n" + std::string(400, '\xff'));
  EXPECT_NO_THROW(robots::World::from_map_yaml(yaml("room.pgm", 0.1, "[-1, -1, 0]")));
}

}  // namespace
