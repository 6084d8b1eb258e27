#pragma once
// Seeded floor plans of office-like buildings, in the ROS map_server format that
// read_occupancy_map and <world map=...> load: an outer wall, corridors (with cross corridors
// joining them in deep buildings), rooms along the corridors, doorways, furniture; optionally
// what SLAM maps have (speckle): isolated occupied pixels, ragged wall edges, small gaps.
//
// Every room is reachable from the start pose by a disc of kBuildingRobotRadiusM: doorways are
// wider than it, and furniture and specks leave room for it to pass (checked after generation).
// The same spec gives the same plan, and write_building the same bytes.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "robots/map_world.hpp"
#include "robots/pose.hpp"

namespace robots {

inline constexpr double kBuildingResolution = 0.05;   // metres per pixel
inline constexpr double kBuildingMinSideM = 8.0;      // one corridor with a room on each side
inline constexpr double kBuildingMaxSideM = 200.0;    // within kMaxMapPixels at kBuildingResolution
// The disc the plan leaves room for (the Pioneer 3DX's footprint circle is smaller).
inline constexpr double kBuildingRobotRadiusM = 0.3;

struct BuildingSpec {
  double width_m = 20.0;    // along x, outer wall included
  double height_m = 15.0;   // along y
  std::uint64_t seed = 1;
  // 0: clean walls. P in (0, 1]: a free pixel becomes an isolated speck with probability P
  // (kept only where the robot can still pass it), a wall's surface pixel grows or loses a
  // pixel with probability min(10 P, 0.5), an interior wall pixel opens a 1-2 pixel gap with
  // probability P / 2.
  double speckle = 0.0;
};

// A rectangle of the plan in metres, world frame (the plan's origin is (0, 0)).
struct PlanRect {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
};

struct Doorway {
  PlanRect opening;       // the hole through the wall
  double width_m = 0.0;   // across the passage
};

struct BuildingPlan {
  OccupancyMap map;                 // cells, resolution, origin, start_pose; no file paths
  Pose2D start;                     // in a corridor (also map.start_pose)
  std::vector<PlanRect> corridors;
  std::vector<PlanRect> rooms;
  std::vector<Doorway> doorways;
  std::vector<PlanRect> furniture;
};

// Throws std::invalid_argument "<setting>: expected ..., got ..." (settings: width_m,
// height_m, speckle).
void validate(const BuildingSpec& spec);

// Throws std::invalid_argument for a bad spec, also when the plan would make more than
// kMaxMapWallBoxes wall boxes (too much speckle for its size).
BuildingPlan generate_building(const BuildingSpec& spec);

// Writes the plan as `yaml_path` and its image beside it (the same name with .png), each under
// a temporary name and then renamed, the image first; missing folders are made. The YAML's
// first line is a comment naming the spec. Throws std::runtime_error naming the file.
void write_building(const BuildingPlan& plan, const BuildingSpec& spec, const std::filesystem::path& yaml_path);

}  // namespace robots
