#pragma once
// Planar geometry shared by the CERA layers, and the frames points are given in.
//
// Frames (Drake's convention of naming them, math/rigid_transform.h):
// - the robot frame R: x forward, y left, origin at the robot's centre, at a given moment;
// - the odometry frame O: where dead reckoning started (the start pose), fixed; the robot's
//   pose in it (X_OR) is what proprioception believes (Pose2, BodyState::pose);
// - the world frame W: the simulator's. Only ground truth and metrics know it (X_WO is the
//   start pose); the cognitive layers never see it.
// Points are typed by frame (RobotPoint, OdometryPoint, WorldPoint): a point of one frame does
// not convert to another, not even explicitly; a pose does it (Pose2::to_odometry/to_robot).
// A difference of two points of one frame is a plain displacement (Vec2).
//
// J-indexes say their frame too (the "frame" dimension, kFrameDimension): the physical
// workspace's are in the robot frame at the percept's timestamp; the mission workspace's, and
// so everything that reaches the core layer, in the odometry frame (items coming up from the
// physical layer are re-indexed on the way).
#include <cmath>
#include <concepts>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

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

struct RobotFrame {
  static constexpr std::string_view name = "robot";
  static constexpr double code = 1.0;     // its value in the "frame" dimension of a J-index
};
struct OdometryFrame {
  static constexpr std::string_view name = "odometry";
  static constexpr double code = 2.0;
};
struct WorldFrame {
  static constexpr std::string_view name = "world";
  static constexpr double code = 3.0;
};

// A point given in `Frame`. It is a Vec2 for reading and arithmetic; making one from a plain
// vector is explicit, and from a point of another frame (or mixing frames in + and -) does
// not compile.
template <class Frame>
class Point : public Vec2 {
 public:
  using frame = Frame;
  Point() : Vec2(0.0, 0.0) {}
  Point(double x, double y) : Vec2(x, y) {}
  template <class Derived>
  explicit Point(const Eigen::MatrixBase<Derived>& v) : Vec2(v) {}
  template <class Other>
    requires(!std::same_as<Other, Frame>)
  Point(const Point<Other>&) = delete;
};
using RobotPoint = Point<RobotFrame>;
using OdometryPoint = Point<OdometryFrame>;
using WorldPoint = Point<WorldFrame>;

template <class A, class B>
  requires(!std::same_as<A, B>)
void operator-(const Point<A>&, const Point<B>&) = delete;
template <class A, class B>
  requires(!std::same_as<A, B>)
void operator+(const Point<A>&, const Point<B>&) = delete;

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;

  Vec2 position() const { return {x, y}; }
  // A point given in this pose's frame, expressed in the parent frame.
  Vec2 to_parent(const Vec2& p) const { return to_parent(p, std::cos(theta), std::sin(theta)); }
  // A point given in the parent frame, expressed in this pose's frame.
  Vec2 from_parent(const Vec2& p) const { return from_parent(p, std::cos(theta), std::sin(theta)); }
  // The same with c = cos(theta) and s = sin(theta) given, for many points in one pose.
  Vec2 to_parent(const Vec2& p, double c, double s) const {
    return {x + c * p.x() - s * p.y(), y + s * p.x() + c * p.y()};
  }
  Vec2 from_parent(const Vec2& p, double c, double s) const {
    const double dx = p.x() - x, dy = p.y() - y;
    return {c * dx + s * dy, -s * dx + c * dy};
  }
  // The robot's pose in the odometry frame (X_OR) moves points between the two frames.
  OdometryPoint to_odometry(const RobotPoint& p) const { return OdometryPoint(to_parent(p)); }
  RobotPoint to_robot(const OdometryPoint& p) const { return RobotPoint(from_parent(p)); }
  // this * other: `other` given in this pose's frame, expressed in the parent frame.
  Pose2 compose(const Pose2& other) const {
    const Vec2 p = to_parent(other.position());
    return {p.x(), p.y(), wrap_angle(theta + other.theta)};
  }
};

inline cranium::Referent to_referent(const Vec2& v) { return {v.x(), v.y(), 0.0}; }
inline Vec2 to_vec2(const cranium::Referent& r) { return {r.x, r.y}; }

// The dimension of a J-index that names the frame of its referents (RobotFrame::code, ...).
inline constexpr cranium::Dimension kFrameDimension{"frame"};

// A J-index whose referents are in `Frame`, starting with `j`.
template <class Frame>
cranium::ContextIndex index_at(const Point<Frame>& j) {
  cranium::ContextIndex index;
  index.add_referent(to_referent(j)).set(kFrameDimension, Frame::code);
  return index;
}
// Marks an index built referent by referent as given in `Frame`.
template <class Frame>
cranium::ContextIndex& in_frame(cranium::ContextIndex& index) {
  index.set(kFrameDimension, Frame::code);
  return index;
}
// The frame an index says its referents are in; nothing when it does not say.
inline std::optional<std::string_view> frame_of(const cranium::ContextIndex& index) {
  const std::optional<double> code = index.get(kFrameDimension);
  if (!code) return std::nullopt;
  for (auto [c, name] : {std::pair{RobotFrame::code, RobotFrame::name}, std::pair{OdometryFrame::code, OdometryFrame::name},
                         std::pair{WorldFrame::code, WorldFrame::name}}) {
    if (*code == c) return name;
  }
  return std::nullopt;
}
// The index's i-th referent as a point of `Frame`; throws std::invalid_argument when the index
// is in another frame (or says none) or has no such referent.
template <class Frame>
Point<Frame> referent_in(const cranium::ContextIndex& index, std::size_t i = 0);

template <class Frame>
Point<Frame> referent_in(const cranium::ContextIndex& index, std::size_t i) {
  if (index.get(kFrameDimension) != Frame::code) {
    throw std::invalid_argument(std::string("referent_in<") + std::string(Frame::name) + ">: the J-index is in the " +
                                std::string(frame_of(index).value_or("unnamed")) + " frame");
  }
  if (i >= index.referents().size()) {
    throw std::invalid_argument("referent_in: the J-index has " + std::to_string(index.referents().size()) +
                                " referents, asked for #" + std::to_string(i));
  }
  return Point<Frame>(to_vec2(index.referents()[i]));
}

}  // namespace cera
