#pragma once
// A camera that follows the robot from behind and above. Position and heading are smoothed
// exponentially in simulated time (so the view is the same however many frames are dropped),
// and the look-at point is never allowed to trail the robot by more than `max_lag_m`, so a
// sudden jump (a push, a teleport) cannot carry the robot out of view.
namespace render {

struct ChaseCameraOptions {
  double distance_m = 2.6;              // from the look-at point to the camera
  double elevation_deg = -32.0;         // negative: looking down
  double look_height_m = 0.15;          // the look-at point above the robot's body origin
  double position_time_constant_s = 0.3;
  double heading_time_constant_s = 0.6;
  double max_lag_m = 0.35;              // horizontal distance look-at point to robot, at most
};

// A MuJoCo free-camera pose (mjvCamera's lookat, distance, azimuth, elevation).
struct CameraPose {
  double lookat[3] = {0.0, 0.0, 0.0};
  double distance = 0.0;
  double azimuth_deg = 0.0;
  double elevation_deg = 0.0;
};

class ChaseCamera {
 public:
  // Throws std::invalid_argument for a non-positive distance or time constant, a negative
  // lag or an elevation outside (-90, 90).
  explicit ChaseCamera(ChaseCameraOptions options = {});

  // Follows a robot at (x, y, z) heading `heading` (radians) at simulated time `t`. The first
  // call, and any call whose time goes backwards, snaps to the robot.
  CameraPose update(double t, double x, double y, double z, double heading);

  const ChaseCameraOptions& options() const { return options_; }

 private:
  ChaseCameraOptions options_;
  bool started_ = false;
  double last_t_ = 0.0;
  double x_ = 0.0;
  double y_ = 0.0;
  double heading_ = 0.0;
};

}  // namespace render
