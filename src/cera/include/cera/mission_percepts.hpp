#pragma once
// Mission-specific layer content (paper 3.1): mission percepts built from complex percepts.
// Their J-indexes are in the odometry frame (geometry.hpp), like everything in the mission
// workspace; fields say their frame by their type.
#include <memory>
#include <string_view>
#include <vector>

#include "cera/geometry.hpp"
#include "cera/occupancy_grid.hpp"
#include "cranium/item.hpp"

namespace cera {

// Nearest-Obstacle-Detector output. J: the obstacle point.
struct NearestObstacle : cranium::Payload {
  static constexpr std::string_view kTypeName = "nearest_obstacle";
  RobotPoint point;              // in the robot frame of sensed_from
  double distance_m = 0.0;       // from the robot's body outline
  double bearing = 0.0;
  Pose2 sensed_from;
  void describe(cranium::JsonWriter& out) const override;
};

// Possible-Impact-Detector output: the current motion brings the robot towards an obstacle.
struct PossibleImpact : cranium::Payload {
  static constexpr std::string_view kTypeName = "possible_impact";
  RobotPoint point;              // in the robot frame of sensed_from
  double distance_m = 0.0;
  double time_to_impact_s = 0.0; // +infinity if not approaching
  bool approaching = false;
  Pose2 sensed_from;
  void describe(cranium::JsonWriter& out) const override;
};

// The map mission percept (figure 10). J: the robot's position (odometry frame).
struct MapPercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "map_mission_percept";
  std::shared_ptr<const OccupancyGrid> grid;
  Pose2 robot;                   // odometry frame, when the snapshot was taken
  double known_free_m2 = 0.0;
  void describe(cranium::JsonWriter& out) const override;
};

// A wall seen by the sonars. J: midpoint; left/right j-referents: the endpoints.
struct WallPercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "wall_mission_percept";
  OdometryPoint a;
  OdometryPoint b;
  int support = 0;               // echo points on the line
  void describe(cranium::JsonWriter& out) const override;
};

// Two roughly parallel walls on either side of the robot. J: the axis's far end.
struct CorridorPercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "corridor_mission_percept";
  OdometryPoint axis_a;
  OdometryPoint axis_b;
  double width_m = 0.0;
  void describe(cranium::JsonWriter& out) const override;
};

// An unexplored direction found by scanning the map. J: the j-referent vector towards it
// (primary referent: the frontier point).
struct NoveltyPercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "novelty_mission_percept";
  static constexpr cranium::Signal kSignal = cranium::Signal::novelty;
  OdometryPoint target;
  double bearing = 0.0;          // direction from the robot, odometry frame
  double path_distance_m = 0.0;  // along traversable cells
  int unknown_cells = 0;         // size of the unexplored region behind it
  OdometryPoint robot;           // where the robot was when it was found
  void describe(cranium::JsonWriter& out) const override;
};

}  // namespace cera
