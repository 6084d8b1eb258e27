#pragma once
// Floor plans in the ROS map_server format (a YAML file naming a PGM/PNG image) and their
// conversion into MuJoCo walls. World::from_map_yaml puts these together; they are public so
// that tests and tools can check a conversion pixel by pixel.
//
// YAML fields (ROS map_server): image, resolution (m per pixel), origin [x, y, yaw] (the pose
// of the image's lower-left pixel corner), negate (0/1), occupied_thresh, free_thresh, and
// optionally mode (trinary or scale; both give the same walls). One extension:
// start_pose [x, y, theta] (metres, radians), the world's default start pose. The parser is
// strict: unknown keys, duplicate keys, malformed values and missing required fields are
// errors "<file>:<line>: <what was expected>".
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "robots/pose.hpp"

namespace robots {

// Floor plans larger than these are refused with an error naming the file, before anything
// large is allocated (a PGM header may claim 100000 x 100000 pixels; a tiny image at 1 km per
// pixel spans more ground than the ground-truth grid can hold):
// - pixels: 4096 x 4096 (a 200 m building at 5 cm per pixel; the image costs 9 bytes a pixel);
inline constexpr std::int64_t kMaxMapPixels = std::int64_t{4096} * 4096;
// - the image file: 512 MiB (an ASCII PPM of kMaxMapPixels is about 300 MiB);
inline constexpr std::uintmax_t kMaxMapImageBytes = std::uintmax_t{512} << 20;
// - ground covered: 200000 m2 (the ground-truth grid's 0.1 m cells are capped at 25 million);
inline constexpr double kMaxMapAreaM2 = 200000.0;
// - wall boxes after merging: MuJoCo compiles each one into the world's full model.
inline constexpr std::size_t kMaxMapWallBoxes = 20000;

enum class MapCell : std::uint8_t { free, occupied, unknown };

struct OccupancyMap {
  std::filesystem::path yaml_path;
  std::filesystem::path image_path;
  double resolution = 0.0;          // metres per pixel
  Pose2D origin;                    // pose of the lower-left corner of the lower-left pixel
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::optional<Pose2D> start_pose;
  int start_pose_line = 0;          // the YAML line of start_pose, for error messages
  int width = 0;                    // pixels
  int height = 0;
  std::vector<MapCell> cells;       // row-major, row 0 = the image's top row

  MapCell at(int row, int col) const { return cells[static_cast<std::size_t>(row) * width + col]; }
  // Occupied and unknown pixels are walls.
  bool blocked(int row, int col) const { return at(row, col) != MapCell::free; }
  // The world position of a pixel's centre.
  Pose2D pixel_center(int row, int col) const;
};

// Reads the YAML and its image and classifies every pixel as ROS map_server does
// (p = (255 - value) / 255, or value / 255 with negate; occupied if p > occupied_thresh, free
// if p < free_thresh, unknown otherwise). Throws std::runtime_error "<file>[:<line>]: ...", also
// for an image or an extent past the limits above.
OccupancyMap read_occupancy_map(const std::filesystem::path& yaml_path);

// A rectangle of wall pixels: rows [row, row + rows), columns [col, col + cols).
struct PixelRect {
  int row = 0;
  int col = 0;
  int rows = 0;
  int cols = 0;
};

// Covers the blocked pixels with disjoint rectangles (each row run of blocked pixels grown
// downwards while the rows below match), so a wall becomes a few boxes, not one per pixel.
std::vector<PixelRect> merge_wall_pixels(const OccupancyMap& map);

struct MapWorldOptions {
  double wall_height = 0.5;           // metres
  double outer_wall_thickness = 0.1;  // the wall added outside the image where its edge is free
  // models/mjcf of this repository: where pioneer3dx.xml and scene.xml are
  std::filesystem::path models_dir;   // empty: World::models_dir()
};

// The MJCF of a world holding the map's walls (geoms map_wall_<i>, group 1), an outer wall
// (map_outer_wall_<i>) just outside the image along every stretch of free edge pixels, the
// shared scene and the robot; start_pose, if the YAML gives one, as <numeric name="start_pose">.
// The walls are in one static body, map_walls, at the world's origin, so geom positions are
// world positions. Throws std::runtime_error "<yaml file>: ..." for more than
// kMaxMapWallBoxes wall boxes.
std::string map_world_mjcf(const OccupancyMap& map, const MapWorldOptions& options = {});

// The same world for the physics: the robot, the scene and the start pose, and instead of the
// walls a static body map_wall_slots of `slots` box geoms map_wall_slot_<i> (class wall, group
// 3, colliding with nothing until a Simulation puts a wall near the robot into one).
std::string map_physics_mjcf(const OccupancyMap& map, int slots, const MapWorldOptions& options = {});

}  // namespace robots
