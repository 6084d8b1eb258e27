#pragma once
// What the reactive processors and the action dispatcher share about nearby obstacles: the
// lane ahead, which obstacle complex percepts still count, and which way "away" is. Both judge
// the physical layer's own percepts: a reflex closes inside the layer (paper loop (a)).
#include <cmath>
#include <optional>

#include "cera/geometry.hpp"
#include <span>
#include <vector>

#include "cera/body.hpp"
#include "cera/percepts.hpp"
#include "cranium/processor.hpp"

namespace cera::physical {

// Obstacle percepts older than this describe a place the robot has left.
inline constexpr cranium::TimeMs kRecentObstacleMs = 500;

// The lane the body sweeps driving straight on: the Pioneer's half width (0.2 m) and a margin.
// An obstacle point (robot frame) in it is in the way; a wall alongside, however close, is not
// (slowing for it would make the robot crawl down every corridor).
inline constexpr double kLaneHalfWidthM = 0.3;
inline bool in_the_way(const Vec2& point) {
  return point.x() > 0.0 && std::abs(point.y()) <= kLaneHalfWidthM;
}

// The newest item of type T committed within kRecentObstacleMs of now, if any.
template <class T>
std::optional<cranium::ItemView> recent(const cranium::ProcessorContext& ctx) {
  const std::optional<cranium::ItemView> v = ctx.newest<T>();
  if (v && ctx.now() - (*v)->created_ms <= kRecentObstacleMs) return v;
  return std::nullopt;
}

// The echo points of the recent obstacle complex percepts (ObstacleAggregator; one per group
// of neighbouring echoes, each in the robot frame of its scan), moved into the robot frame at
// `here` (the robot's odometry pose now): a few scans together, so that one scan's dropped
// echo does not hide an obstacle. `sources[i]` is the percept point i came from.
struct RecentObstacles {
  std::vector<RobotPoint> points;
  std::vector<cranium::ItemView> sources;
};
RecentObstacles recent_obstacles(const cranium::ProcessorContext& ctx, const Pose2& here);

// The footprint distances of the nearest obstacle points ahead, if any: in the lane (the body
// and a margin on each side, kLaneHalfWidthM) and in the body's own path (what driving straight
// on would touch).
struct ObstaclesAhead {
  std::optional<double> lane_m;
  std::optional<double> path_m;
};
ObstaclesAhead obstacle_ahead(const RobotFootprint& footprint, std::span<const RobotPoint> points);

// The signed rotation that turns the robot away from something at `bearing` (robot frame):
// something on the left (bearing > 0) makes it turn right (clockwise, negative), something on
// the right makes it turn left. Dead ahead or dead behind it turns left, by convention.
inline double turn_away_from(double bearing, double magnitude_rad) {
  constexpr double kCentred = 1e-6;
  return std::sin(bearing) > kCentred ? -magnitude_rad : magnitude_rad;
}

}  // namespace cera::physical
