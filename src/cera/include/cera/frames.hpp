#pragma once
// Moving content between the two workspaces' frames (geometry.hpp): the physical workspace
// indexes content in the robot frame at the moment it was sensed or planned; the mission
// workspace, and so the core layer, in the odometry frame. The links between the layers
// re-index what they carry with these.
#include <optional>

#include "cera/geometry.hpp"
#include "cranium/item.hpp"

namespace cera {

// The robot's odometry pose that a physical-layer item's robot-frame J-index refers to: the
// pose it was sensed from, or (behaviors and their status) planned from; nothing for a type
// that carries none.
std::optional<Pose2> robot_pose_of(const cranium::ContentItem& item);

// The item's index in the odometry frame: referents moved through robot_pose_of(item), the
// "heading" dimension turned with it. An index already in the odometry frame, or with no
// referents, is returned as it is; one that does not say its frame is taken to be in the robot
// frame (the physical layer's). Throws std::invalid_argument for a robot-frame index of a
// type that carries no pose (a wiring error).
cranium::ContextIndex odometry_index(const cranium::ContentItem& item);

// The reverse, for content going down (behaviors planned in the mission layer) or read in the
// frame it was sensed in: the index in the robot frame of robot_pose_of(item). An index not in
// the odometry frame is returned as it is.
cranium::ContextIndex robot_index(const cranium::ContentItem& item);

// The "heading" dimension of I- and CI-indexes: a heading relative to the index's frame.
inline constexpr cranium::Dimension kHeadingDimension{"heading"};

}  // namespace cera
