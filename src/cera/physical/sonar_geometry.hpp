#pragma once
// Where a sonar reading is in the robot frame: the point at `range` along a direction from
// the transducer. One definition for the preprocessor, the aggregators and the predictors.
#include "cera/geometry.hpp"
#include "cera/percepts.hpp"

namespace cera::physical {

inline Vec2 sonar_point(const Vec2& sensor_position, double direction, double range) {
  return sensor_position + range * unit(direction);
}

// The echo point of a reading (the axis at max range when there is no echo).
inline Vec2 reading_point(const Vec2& sensor_position, double heading, bool echo, double range,
                          double max_range) {
  return sonar_point(sensor_position, heading, echo ? range : max_range);
}

inline RobotPoint reading_point(const SonarSinglePercept& p) {
  return RobotPoint(reading_point(p.sensor_position, p.sensor_heading, p.echo, p.range_m, p.max_range));
}

inline RobotPoint reading_point(const SonarScanPercept::Reading& r) {
  return RobotPoint(reading_point(r.sensor_position, r.sensor_heading, r.echo, r.range_m, r.max_range));
}

}  // namespace cera::physical
