#pragma once
// Where a sonar reading is in the robot frame: the point at `range` along a direction from
// the transducer. One definition for the preprocessor, the aggregators and the predictors.
#include <cmath>

#include "cera/cone_side.hpp"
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

// Whether a point `rel` from a transducer (range = rel.norm()) lies outside its cone of half
// angle `half_angle` around `heading`: |wrap_angle(atan2(rel) - heading)| > half_angle, the
// same answer for every point, but by cone_side() unless the point is within a hair (1e-9 rad)
// of the cone's edge, where the angle itself decides. The predictors test every remembered
// point so; an atan2 each was their largest cost.
class ConeTest {
 public:
  ConeTest(double heading, double half_angle)
      : heading_(heading),
        half_angle_(half_angle),
        hx_(std::cos(heading)),
        hy_(std::sin(heading)),
        sin_half_(std::sin(half_angle)),
        cos_half_(std::cos(half_angle)),
        products_(half_angle > 0.0 && half_angle < 0.5 * kPi) {}

  bool outside(const Vec2& rel, double range) const {
    if (products_) {
      const ConeSide side = cone_side(rel.x() * hx_ + rel.y() * hy_, rel.y() * hx_ - rel.x() * hy_, range, sin_half_, cos_half_);
      if (side != ConeSide::edge) return side == ConeSide::outside;
    }
    return outside_by_angle(rel);
  }
  // The definition.
  bool outside_by_angle(const Vec2& rel) const {
    return std::abs(wrap_angle(std::atan2(rel.y(), rel.x()) - heading_)) > half_angle_;
  }

 private:
  double heading_, half_angle_, hx_, hy_, sin_half_, cos_half_;
  bool products_;
};

}  // namespace cera::physical
