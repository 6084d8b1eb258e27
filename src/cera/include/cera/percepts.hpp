#pragma once
// Physical-layer content (paper 2.4, 3.1): raw sensory data as it enters the physical
// workspace from the sensor services, single percepts N(dS_j) made by sensor preprocessors,
// and complex percepts M(S_CJ) made by percept aggregators and sensory predictors.
// J-indexes of these items are in the robot frame at the sensing time; each percept also
// records the odometry pose it was sensed from, so that the link up to the mission layer can
// re-index it in the odometry frame (geometry.hpp).
#include <cstdint>
#include <string_view>
#include <vector>

#include "cera/geometry.hpp"
#include "cranium/item.hpp"

namespace cera {

// --- raw sensory data (posted by the sensor services into the physical workspace) -------
struct RawSonarEcho : cranium::Payload {
  static constexpr std::string_view kTypeName = "raw_sonar_echo";
  int transducer = 0;
  double range_m = 0.0;          // +infinity: no echo
  cranium::TimeMs time_ms = 0;
  std::uint64_t scan = 0;        // the scan's sequence number
  void describe(cranium::JsonWriter& out) const override;
};

struct RawBumperContact : cranium::Payload {
  static constexpr std::string_view kTypeName = "raw_bumper_contact";
  int panel = 0;
  bool pressed = true;
  cranium::TimeMs time_ms = 0;
  void describe(cranium::JsonWriter& out) const override;
};

struct RawOdometry : cranium::Payload {
  static constexpr std::string_view kTypeName = "raw_odometry";
  Pose2 pose;                    // odometry frame
  double v = 0.0;
  double w = 0.0;
  cranium::TimeMs time_ms = 0;
  void describe(cranium::JsonWriter& out) const override;
};

// --- proprioception module output ------------------------------------------------------
// The body's own state: where the agent believes it is and how it moves.
struct BodyState : cranium::Payload {
  static constexpr std::string_view kTypeName = "body_state";
  Pose2 pose;                    // odometry frame
  double v = 0.0;
  double w = 0.0;
  cranium::TimeMs time_ms = 0;
  void describe(cranium::JsonWriter& out) const override;
};

// --- single percepts -------------------------------------------------------------------
// J: j = the echo point (or the cone's axis at max range when there is no echo), the left and
// right j-referents = the cone's edges at that range; timestamp = sensing time; dimension
// "range".
struct SonarSinglePercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "sonar_single_percept";
  int transducer = 0;
  double range_m = 0.0;          // +infinity: nothing seen
  bool echo = false;
  RobotPoint sensor_position;    // proprioception
  double sensor_heading = 0.0;
  double cone_half_angle = 0.0;
  double max_range = 5.0;
  Pose2 sensed_from;             // odometry pose at sensing
  std::uint64_t scan = 0;
  void describe(cranium::JsonWriter& out) const override;
};

// Equation 3: j = (BR cos BA, BR sin BA); left/right j-referents at BA +/- half width.
struct BumperSinglePercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "bumper_single_percept";
  int panel = 0;
  bool front = true;
  bool pressed = true;
  double angle = 0.0;            // BA
  double radius = 0.0;           // BR
  Pose2 sensed_from;
  void describe(cranium::JsonWriter& out) const override;
};

// --- complex percepts ------------------------------------------------------------------
// Panels of one array pressed together and side by side. CJ-index: left j-referent of the
// leftmost panel, right j-referent of the rightmost (figure 13), j at the middle panel's
// direction, timestamp = the earliest contact.
struct BumperComplexPercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "bumper_complex_percept";
  std::vector<int> panels;       // panel indexes, right to left
  bool front = true;
  double left_angle = 0.0;       // angular extent of the contact
  double right_angle = 0.0;
  Pose2 sensed_from;
  void describe(cranium::JsonWriter& out) const override;
};

// One sonar scan's readings grouped by time. CJ: j = the nearest echo (or ahead at max range),
// left/right = the leftmost and rightmost echoes; timestamp = scan time.
struct SonarScanPercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "sonar_scan_percept";
  struct Reading {
    int transducer = 0;
    double range_m = 0.0;        // +infinity: nothing seen
    bool echo = false;
    RobotPoint sensor_position;
    double sensor_heading = 0.0;
    double cone_half_angle = 0.0;
    double max_range = 5.0;
  };
  std::vector<Reading> readings;
  Pose2 sensed_from;
  std::uint64_t scan = 0;
  void describe(cranium::JsonWriter& out) const override;
};

// Echo points close to each other (adjacent cones, recent scans) grouped by place: one
// obstacle as the sonars see it. CJ: j = the nearest point, left/right = the extreme points.
struct ObstacleComplexPercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "obstacle_complex_percept";
  std::vector<RobotPoint> points;  // in the robot frame of sensed_from (the newest scan)
  std::vector<int> transducers;
  double nearest_m = 0.0;
  Pose2 sensed_from;
  void describe(cranium::JsonWriter& out) const override;
};

// A sensory predictor's signal: the reading differs from its short-term prediction.
struct MismatchPercept : cranium::Payload {
  static constexpr std::string_view kTypeName = "mismatch_complex_percept";
  static constexpr cranium::Signal kSignal = cranium::Signal::mismatch;
  int transducer = 0;
  double predicted_m = 0.0;
  double measured_m = 0.0;       // +infinity: no echo where one was expected
  Pose2 sensed_from;
  void describe(cranium::JsonWriter& out) const override;
};

}  // namespace cera
