#pragma once
// What one video frame shows: a value the physics and CERA threads fill and hand to the render
// thread (a copy, never a view onto live state). Two frames of reference appear here:
// - the world frame (MuJoCo's): qpos, mocap poses and the sonar cones;
// - the robot's own map frame (its odometry frame): everything in MapOverlay.
// Units are metres, radians and simulated seconds.
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace render {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;
};

struct Vec3 {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
};

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // counter-clockwise from the frame's x axis
};

// One sonar reading drawn as a translucent fan in the world.
struct SonarCone {
  Vec3 origin;                                            // world frame
  Vec3 direction{1.0, 0.0, 0.0};                          // world frame; need not be unit length
  double half_angle = 0.2618;                             // half the aperture (15 degrees)
  double range = std::numeric_limits<double>::infinity(); // echo distance; +inf: no echo
  double max_range = 5.0;                                 // drawn length when there is no echo
};

// An occupancy grid in the map frame. Row-major, row 0 is the bottom row (lowest y), as in
// ROS's OccupancyGrid. Give either `cells` or `image` (width * height entries), not both.
struct MapGrid {
  int width = 0;              // cells; 0 means "no map yet"
  int height = 0;
  double resolution = 0.1;    // metres per cell
  Vec2 origin;                // map-frame position of the lower-left corner of cell (0, 0)
  std::vector<std::int8_t> cells;    // -1 unknown, 0 free ... 100 certainly occupied
  std::vector<std::uint8_t> image;   // or a ready grey image: 0 occupied (black) ... 255 free
};

// A novelty percept: a point, with a direction arrow when it has one.
struct NoveltyMark {
  Vec2 position;
  std::optional<double> heading;
};

// The robot's own view of the world, all in its map frame: the map inset and map.png.
struct MapOverlay {
  MapGrid grid;
  std::vector<Vec2> path;                // where the robot believes it has been
  std::optional<Pose2> robot;            // its current pose estimate
  std::optional<Vec2> attention;         // the point the contextual J-index refers to (an arrow
                                         // from the robot, or from the path's end)
  std::vector<NoveltyMark> novelty;
  std::optional<Vec2> behavior_target;   // the target of the current behavior
};

// The text overlay, given as strings by the episode runner.
struct OverlayText {
  std::string cognitive_model;
  std::string behavior;                       // the winning behavior
  std::vector<std::string> winning_percepts;
  std::string emotion;                        // empty where the model has none
  std::vector<std::string> extra_lines;
};

struct FrameState {
  double sim_time = 0.0;                  // simulated seconds
  std::vector<double> qpos;               // the model's nq values
  std::vector<double> mocap_pos;          // 3 * nmocap values, or empty to keep the model's
  std::vector<double> mocap_quat;         // 4 * nmocap values, or empty to keep the model's
  std::vector<SonarCone> sonars;
  std::vector<bool> bumpers_pressed;      // index i is RecorderOptions::bumper_sites[i]
  MapOverlay map;                         // grid.width == 0: no map inset
  OverlayText text;
  double coverage = std::numeric_limits<double>::quiet_NaN();  // fraction in [0, 1]; NaN: not shown
};

}  // namespace render
