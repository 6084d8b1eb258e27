#include "cera/frames.hpp"

#include <stdexcept>
#include <string>

#include "cera/behaviors.hpp"
#include "cera/percepts.hpp"

namespace cera {

namespace {

// Re-expresses the index's referents and heading through `move` (a pose applied to points and
// the angle it adds), and marks the result as in frame `to`.
template <class To>
cranium::ContextIndex moved(const cranium::ContextIndex& from, const Pose2& pose, bool inverse) {
  cranium::ContextIndex out;
  for (const cranium::Referent& r : from.referents()) {
    const Vec2 p = inverse ? pose.from_parent(to_vec2(r)) : pose.to_parent(to_vec2(r));
    out.add_referent({p.x(), p.y(), r.z});
  }
  if (const std::optional<cranium::TimeMs> t = from.time()) out.set_time(*t);
  for (std::size_t i = 0; i < from.dimension_count(); ++i) {
    const auto [dim, value] = from.dimension(i);
    if (dim == kFrameDimension) continue;
    out.set(dim, dim == kHeadingDimension ? wrap_angle(value + (inverse ? -pose.theta : pose.theta)) : value);
  }
  return in_frame<To>(out);
}

[[noreturn]] void no_pose(const cranium::ContentItem& item, const char* to) {
  throw std::invalid_argument(std::string("cannot re-index a ") + std::string(item.type->name) + " in the " + to +
                              " frame: the type records no robot pose");
}

}  // namespace

std::optional<Pose2> robot_pose_of(const cranium::ContentItem& item) {
  if (item.is<SonarScanPercept>()) return item.as<SonarScanPercept>().sensed_from;
  if (item.is<SonarSinglePercept>()) return item.as<SonarSinglePercept>().sensed_from;
  if (item.is<ObstacleComplexPercept>()) return item.as<ObstacleComplexPercept>().sensed_from;
  if (item.is<BumperSinglePercept>()) return item.as<BumperSinglePercept>().sensed_from;
  if (item.is<BumperComplexPercept>()) return item.as<BumperComplexPercept>().sensed_from;
  if (item.is<MismatchPercept>()) return item.as<MismatchPercept>().sensed_from;
  if (item.is<BodyState>()) return item.as<BodyState>().pose;
  if (item.is<SimpleBehavior>()) return item.as<SimpleBehavior>().planned_from;
  if (item.is<BehaviorStatus>()) return item.as<BehaviorStatus>().planned_from;
  return std::nullopt;
}

cranium::ContextIndex odometry_index(const cranium::ContentItem& item) {
  const cranium::ContextIndex& index = item.index;
  if (index.referents().empty() || index.get(kFrameDimension) == OdometryFrame::code) return index;
  const std::optional<Pose2> pose = robot_pose_of(item);
  if (!pose) no_pose(item, "odometry");
  return moved<OdometryFrame>(index, *pose, false);
}

cranium::ContextIndex robot_index(const cranium::ContentItem& item) {
  const cranium::ContextIndex& index = item.index;
  if (index.referents().empty() || index.get(kFrameDimension) != OdometryFrame::code) return index;
  const std::optional<Pose2> pose = robot_pose_of(item);
  if (!pose) no_pose(item, "robot");
  return moved<RobotFrame>(index, *pose, true);
}

}  // namespace cera
