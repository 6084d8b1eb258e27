// Reading map_server YAML files and their images; every bad input is a one-line error naming
// the file and, where there is one, the line.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <cmath>

#include "map_files.hpp"
#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::MapFiles;

// The message of the runtime_error `f` throws.
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no exception)";
}

TEST(MapYaml, ReadsTheSharedMaps) {
  const OccupancyMap rooms = read_occupancy_map(testing::shared_map("simple_rooms"));
  EXPECT_EQ(rooms.width, 400);
  EXPECT_EQ(rooms.height, 300);
  EXPECT_DOUBLE_EQ(rooms.resolution, 0.05);
  EXPECT_DOUBLE_EQ(rooms.origin.x, -10.0);
  EXPECT_DOUBLE_EQ(rooms.origin.y, -7.5);
  EXPECT_FALSE(rooms.negate);
  EXPECT_FALSE(rooms.start_pose);
  const OccupancyMap cave = read_occupancy_map(testing::shared_map("cave"));
  EXPECT_EQ(cave.width, 500);
  EXPECT_DOUBLE_EQ(cave.resolution, 0.032);
  for (const OccupancyMap* map : {&rooms, &cave}) {
    const auto walls = std::count(map->cells.begin(), map->cells.end(), MapCell::occupied);
    EXPECT_GT(walls, 1000);
    EXPECT_LT(walls, static_cast<long>(map->cells.size()) / 2);
  }
}

TEST(MapYaml, DecodesThePngPixelByPixel) {
  // simple_rooms: a black outer wall around white rooms
  const OccupancyMap rooms = read_occupancy_map(testing::shared_map("simple_rooms"));
  EXPECT_EQ(rooms.at(0, 0), MapCell::occupied);
  EXPECT_EQ(rooms.at(299, 399), MapCell::occupied);
  EXPECT_EQ(rooms.at(60, 60), MapCell::free);     // the top-left room
  EXPECT_EQ(rooms.at(150, 200), MapCell::free);   // the corridor
  const auto unknown = std::count(rooms.cells.begin(), rooms.cells.end(), MapCell::unknown);
  EXPECT_LT(unknown, 2000);  // a clean black-and-white plan: grey only at antialiased edges, if any
}

class MapYamlFiles : public MapFiles {};

TEST_F(MapYamlFiles, ClassifiesPixelsAsMapServerDoes) {
  write_pgm("tiny.pgm", {"#.?", "..#"});
  const OccupancyMap map = read_occupancy_map(write_yaml("tiny.yaml", "tiny.pgm"));
  ASSERT_EQ(map.width, 3);
  ASSERT_EQ(map.height, 2);
  EXPECT_EQ(map.at(0, 0), MapCell::occupied);
  EXPECT_EQ(map.at(0, 1), MapCell::free);
  EXPECT_EQ(map.at(0, 2), MapCell::unknown);  // grey: between the thresholds
  EXPECT_TRUE(map.blocked(0, 2));              // unknown counts as a wall
  EXPECT_EQ(map.at(1, 2), MapCell::occupied);
}

TEST_F(MapYamlFiles, NegateSwapsBlackAndWhite) {
  write_pgm("tiny.pgm", {"#."});
  std::string text = "image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const OccupancyMap map = read_occupancy_map(write("tiny.yaml", text));
  EXPECT_EQ(map.at(0, 0), MapCell::free);
  EXPECT_EQ(map.at(0, 1), MapCell::occupied);
}

TEST_F(MapYamlFiles, ColourPixelsUseTheMeanOfTheirChannels) {
  // (255, 120, 255): mean 210 is free; a luma conversion (176) would call it unknown
  std::string ppm = "P6\n1 1\n255\n";
  ppm += static_cast<char>(255);
  ppm += static_cast<char>(120);
  ppm += static_cast<char>(255);
  write("colour.ppm", ppm);
  EXPECT_EQ(read_occupancy_map(write_yaml("colour.yaml", "colour.ppm")).at(0, 0), MapCell::free);
}

TEST_F(MapYamlFiles, ReadsAsciiAndSixteenBitNetpbm) {
  write("ascii.pgm", "P2\n# a comment\n3 1\n15\n0 15 8\n");
  const OccupancyMap ascii = read_occupancy_map(write_yaml("ascii.yaml", "ascii.pgm"));
  EXPECT_EQ(ascii.at(0, 0), MapCell::occupied);
  EXPECT_EQ(ascii.at(0, 1), MapCell::free);
  EXPECT_EQ(ascii.at(0, 2), MapCell::unknown);
  std::string wide = "P5\n2 1\n65535\n";
  for (int byte : {0x00, 0x00, 0xff, 0xff}) wide += static_cast<char>(byte);
  write("wide.pgm", wide);
  const OccupancyMap sixteen = read_occupancy_map(write_yaml("wide.yaml", "wide.pgm"));
  EXPECT_EQ(sixteen.at(0, 0), MapCell::occupied);
  EXPECT_EQ(sixteen.at(0, 1), MapCell::free);
}

TEST_F(MapYamlFiles, UnsupportedOrTruncatedImagesNameTheFileAndLine) {
  write("plan.jpg", "whatever");
  const auto jpg = write_yaml("jpg.yaml", "plan.jpg");
  EXPECT_EQ(error_of([&] { read_occupancy_map(jpg); }),
            jpg.string() + ":1: cannot read image '" + file("plan.jpg").string() +
                "': unsupported image type '.jpg' (expected .pgm, .ppm or .png)");
  write("short.pgm", "P5\n4 4\n255\nab");
  const auto truncated = write_yaml("short.yaml", "short.pgm");
  EXPECT_NE(error_of([&] { read_occupancy_map(truncated); }).find(":1: cannot read image"), std::string::npos);
}

TEST_F(MapYamlFiles, PixelCentresAreInTheWorldFrame) {
  write_pgm("tiny.pgm", {"...", "..."});
  const OccupancyMap map = read_occupancy_map(write_yaml("tiny.yaml", "tiny.pgm", "", 0.5, "[1.0, 2.0, 0.0]"));
  const Pose2D lower_left = map.pixel_center(1, 0);
  EXPECT_DOUBLE_EQ(lower_left.x, 1.25);
  EXPECT_DOUBLE_EQ(lower_left.y, 2.25);
  const Pose2D upper_right = map.pixel_center(0, 2);
  EXPECT_DOUBLE_EQ(upper_right.x, 2.25);
  EXPECT_DOUBLE_EQ(upper_right.y, 2.75);
  // a quarter turn about the origin
  const OccupancyMap turned =
      read_occupancy_map(write_yaml("turned.yaml", "tiny.pgm", "", 0.5, "[1.0, 2.0, 1.5707963267948966]"));
  EXPECT_NEAR(turned.pixel_center(1, 0).x, 1.0 - 0.25, 1e-12);
  EXPECT_NEAR(turned.pixel_center(1, 0).y, 2.0 + 0.25, 1e-12);
}

TEST_F(MapYamlFiles, StartPoseIsOptional) {
  write_pgm("tiny.pgm", {"..."});
  const OccupancyMap map = read_occupancy_map(write_yaml("tiny.yaml", "tiny.pgm", "start_pose: [0.1, 0.05, -1.5]\n"));
  ASSERT_TRUE(map.start_pose);
  EXPECT_DOUBLE_EQ(map.start_pose->theta, -1.5);
  EXPECT_EQ(map.start_pose_line, 7);
}

TEST_F(MapYamlFiles, MissingResolutionIsANamedError) {
  write_pgm("tiny.pgm", {"..."});
  const auto yaml = write("bad.yaml", "image: tiny.pgm\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n");
  EXPECT_EQ(error_of([&] { read_occupancy_map(yaml); }), yaml.string() + ": missing required field 'resolution'");
}

TEST_F(MapYamlFiles, MissingImageNamesTheFileAndLine) {
  const auto yaml = write_yaml("bad.yaml", "nothere.png");
  EXPECT_EQ(error_of([&] { read_occupancy_map(yaml); }),
            yaml.string() + ":1: image '" + file("nothere.png").string() + "' not found");
}

TEST_F(MapYamlFiles, UnreadableImageNamesTheFileAndLine) {
  write("garbage.png", "this is not a png");
  const auto yaml = write_yaml("bad.yaml", "garbage.png");
  EXPECT_EQ(error_of([&] { read_occupancy_map(yaml); }).rfind(yaml.string() + ":1: cannot read image", 0), 0u);
}

TEST_F(MapYamlFiles, MissingYamlIsANamedError) {
  EXPECT_EQ(error_of([&] { read_occupancy_map(file("absent.yaml")); }),
            file("absent.yaml").string() + ": no such file (expected a map_server YAML file)");
}

// Neither a YAML nor the image it names may be a device, a FIFO (a reader would wait for ever) or
// a YAML past 1 MiB (read whole before any check).
TEST_F(MapYamlFiles, DevicesFifosAndHugeYamlsAreRefusedUnread) {
  const std::filesystem::path fifo = file("fifo.yaml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(error_of([&] { read_occupancy_map(fifo); }), fifo.string() + ": is a FIFO, not a file (expected a map_server YAML file)");
  const auto huge = write("huge.yaml", "image: a.pgm\n");
  std::filesystem::resize_file(huge, std::uintmax_t{200} << 20);
  EXPECT_EQ(error_of([&] { read_occupancy_map(huge); }),
            huge.string() + ": is 209715200 bytes, more than the 1048576 bytes allowed (expected a map_server YAML file)");
  const std::filesystem::path image_fifo = file("fifo.pgm");
  ASSERT_EQ(mkfifo(image_fifo.c_str(), 0600), 0);
  const auto yaml = write_yaml("fifo_image.yaml", "fifo.pgm");
  EXPECT_EQ(error_of([&] { read_occupancy_map(yaml); }),
            yaml.string() + ":1: cannot read image '" + image_fifo.string() + "': the image file is a FIFO, not a file");
  const auto zero = write_yaml("zero_image.yaml", "/dev/zero");
  EXPECT_EQ(error_of([&] { read_occupancy_map(zero); }),
            zero.string() + ":1: cannot read image '/dev/zero': the image file is a device, not a file");
}

TEST_F(MapYamlFiles, MalformedValuesNameTheLine) {
  write_pgm("tiny.pgm", {"..."});
  struct Case {
    std::string yaml, expected;
  };
  const std::string rest = "origin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  const Case cases[] = {
      {"image: tiny.pgm\nresolution 0.1\n" + rest, ":2: expected 'key: value', got 'resolution 0.1'"},
      {"image: tiny.pgm\nresolution: fine\n" + rest, ":2: resolution: expected a number, got 'fine'"},
      {"image: tiny.pgm\nresolution: -0.1\n" + rest, ":2: resolution: expected metres per pixel > 0"},
      {"image: tiny.pgm\nresolution: 0.1\nresolution: 0.2\n" + rest, ":3: duplicate key 'resolution' (first on line 2)"},
      {"image: tiny.pgm\nresolution: 0.1\ncolour: red\n" + rest, ":3: unknown key 'colour'"},
      {"image: tiny.pgm\nresolution: 0.1\norigin: [0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
       ":3: origin: expected 3 numbers, got 2"},
      {"image: tiny.pgm\nresolution: 0.1\norigin: 0\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
       ":3: origin: expected a list [3 numbers], got '0'"},
      {"image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 2\noccupied_thresh: 0.65\nfree_thresh: 0.196\n",
       ":4: negate: expected 0 or 1"},
      {"image: tiny.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.9\n",
       ":6: free_thresh: expected a probability in [0, occupied_thresh]"},
      {"image: tiny.pgm\nresolution: 0.1\nmode: raw\n" + rest, ":3: mode: expected trinary or scale"},
      {"image: tiny.pgm\nresolution: 0.1\nstart_pose: [1, 2, x]\n" + rest, ":3: start_pose: expected a number, got 'x'"},
  };
  for (const Case& c : cases) {
    const auto yaml = write("bad.yaml", c.yaml);
    const std::string message = error_of([&] { read_occupancy_map(yaml); });
    EXPECT_EQ(message.rfind(yaml.string() + c.expected, 0), 0u) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

TEST_F(MapYamlFiles, CommentsAndQuotesAreAccepted) {
  write_pgm("my map.pgm", {"#."});
  const auto yaml = write("ok.yaml",
                          "# a map\nimage: \"my map.pgm\"  # quoted, with a space\nresolution: 0.1\n\n"
                          "origin: [ -1.0 , 2 , 0 ]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n");
  const OccupancyMap map = read_occupancy_map(yaml);
  EXPECT_DOUBLE_EQ(map.origin.x, -1.0);
  EXPECT_EQ(map.at(0, 0), MapCell::occupied);
}

}  // namespace
}  // namespace robots
