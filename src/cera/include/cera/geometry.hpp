#pragma once
// Planar geometry shared by the CERA layers.
//
// Frames: the robot frame (x forward, y left, origin at the robot's centre) and the odometry
// frame (anchored at the start pose). Physical-layer J-indexes are in the robot frame at the
// percept's timestamp; mission-layer J-indexes are in the odometry frame.
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "cranium/context_index.hpp"

namespace cera {

using Vec2 = Eigen::Vector2d;

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();  // no echo, unreachable
constexpr double deg_to_rad(double d) { return d * kPi / 180.0; }
constexpr double rad_to_deg(double r) { return r * 180.0 / kPi; }

// Wraps an angle to (-pi, pi]. Most angles are in range already, and remainder() gives those
// back unchanged (its quotient rounds to 0): they skip it.
inline double wrap_angle(double a) {
  if (a > -kPi && a <= kPi) return a;
  a = std::remainder(a, 2.0 * kPi);
  return a <= -kPi ? a + 2.0 * kPi : a;
}

inline Vec2 unit(double angle) { return {std::cos(angle), std::sin(angle)}; }

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Vec2 position() const { return {x, y}; }
  // A point given in this pose's frame, expressed in the parent frame.
  Vec2 to_parent(const Vec2& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
  // A point given in the parent frame, expressed in this pose's frame.
  Vec2 from_parent(const Vec2& p) const {
    const double c = std::cos(theta), s = std::sin(theta);
    const double dx = p.x() - x, dy = p.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  // this * other: `other` given in this pose's frame, expressed in the parent frame.
  Pose2 compose(const Pose2& other) const {
    const Vec2 p = to_parent(other.position());
    return {p.x(), p.y(), wrap_angle(theta + other.theta)};
  }
};

inline cranium::Referent to_referent(const Vec2& v) { return {v.x(), v.y(), 0.0}; }
inline Vec2 to_vec2(const cranium::Referent& r) { return {r.x, r.y}; }

}  // namespace cera
