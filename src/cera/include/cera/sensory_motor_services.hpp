#pragma once
// The CERA sensory-motor services layer (paper 2.1): one service per sensor and one per
// actuator, giving the physical layer uniform access to the agent's machinery. Nothing here
// mentions the simulator; src/robots implements these services over MuJoCo.
//
// Frames: the robot frame has x forward, y to the left, z up; metres and radians; angles
// counter-clockwise from the robot's forward direction. The odometry frame is anchored at the
// start pose (x, y, theta all 0 there). Time is the agent's age in milliseconds.
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "cranium/clock.hpp"

namespace cera {

using cranium::TimeMs;

// --- sonar -----------------------------------------------------------------------------
struct SonarTransducer {
  double x = 0.0;                // position in the robot frame
  double y = 0.0;
  double heading = 0.0;          // direction of the cone's axis
  double cone_half_angle = 0.0;  // half the cone's aperture
  double min_range = 0.1;
  double max_range = 5.0;
};

// One reading per transducer. A range of +infinity means no echo within max_range.
struct SonarScan {
  TimeMs time_ms = -1;            // when the scan was taken; -1 before the first scan
  std::uint64_t sequence = 0;     // increases by one per new scan
  std::vector<double> range_m;
};

class SonarService {
 public:
  virtual ~SonarService() = default;
  virtual std::span<const SonarTransducer> transducers() const = 0;
  virtual SonarScan latest() const = 0;
};

// --- bumpers ---------------------------------------------------------------------------
struct BumperPanel {
  int index = 0;            // 0..4 front (at -52, -19, 0, 19, 52 degrees), 5..9 rear (mirrored)
  bool front = true;
  double angle = 0.0;       // BA: the panel's direction from the robot's origin
  double radius = 0.0;      // BR: distance from the origin to the contact surface
  double half_width = 0.0;  // half the angle the panel spans (its left and right j-referents)
};

struct BumperContact {
  int panel = 0;
  bool pressed = true;      // false: the panel was released
  TimeMs time_ms = 0;       // when the physics saw the change
};

class BumperService {
 public:
  virtual ~BumperService() = default;
  virtual std::span<const BumperPanel> panels() const = 0;
  virtual std::vector<bool> pressed() const = 0;              // now, one per panel
  virtual std::vector<BumperContact> take_events() = 0;       // since the last call, in time order
};

// --- odometry --------------------------------------------------------------------------
struct Odometry {
  TimeMs time_ms = -1;
  double x = 0.0;                // integrated from the wheel encoders, in the odometry frame
  double y = 0.0;
  double theta = 0.0;
  double v = 0.0;                // forward speed, m/s
  double w = 0.0;                // turn rate, rad/s
  double left_wheel_rad = 0.0;   // encoder angles
  double right_wheel_rad = 0.0;
};

class OdometryService {
 public:
  virtual ~OdometryService() = default;
  virtual Odometry latest() const = 0;
};

// --- motors ----------------------------------------------------------------------------
struct MotorLimits {
  double max_speed = 1.2;       // m/s forward or backward
  double max_turn_rate = 5.2;   // rad/s (about 300 degrees/s)
};

struct MotorCommand {
  double v = 0.0;               // forward speed, m/s
  double w = 0.0;               // turn rate, rad/s
  TimeMs issued_ms = 0;         // when CERA issued it
  TimeMs stimulus_ms = -1;      // the stimulus a reflex answers (-1: none); for latency metrics
};

class MotorService {
 public:
  virtual ~MotorService() = default;
  virtual MotorLimits limits() const = 0;
  virtual void command(const MotorCommand& command) = 0;
};

// What a CERA controller is given: the agent's services, and nothing else of the world.
struct SensoryMotorServices {
  SonarService& sonar;
  BumperService& bumper;
  OdometryService& odometry;
  MotorService& motor;
};

}  // namespace cera
