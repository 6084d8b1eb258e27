#pragma once
// What the reactive processors and the action dispatcher share about nearby obstacles: the
// front sector, which NearestObstacle percepts still count, and which way "away" is.
#include <cmath>
#include <optional>

#include "cera/geometry.hpp"
#include "cera/mission_percepts.hpp"
#include "cranium/processor.hpp"

namespace cera::physical {

// An obstacle is "ahead" when its bearing is within this of the robot's heading. Wider than
// the body so that a wall met at a shallow angle already counts.
inline constexpr double kFrontSectorRad = deg_to_rad(60.0);
// Obstacle percepts older than this describe a place the robot has left.
inline constexpr cranium::TimeMs kRecentObstacleMs = 500;

inline bool in_front_sector(double bearing) {
  return std::abs(wrap_angle(bearing)) <= kFrontSectorRad;
}

// The newest item of type T committed within kRecentObstacleMs of now, if any.
template <class T>
std::optional<cranium::ItemView> recent(const cranium::ProcessorContext& ctx) {
  for (const cranium::ItemView& v : ctx.items<T>()) {  // newest first
    if (ctx.now() - v->created_ms <= kRecentObstacleMs) return v;
    break;
  }
  return std::nullopt;
}

// The signed rotation that turns the robot away from something at `bearing` (robot frame):
// something on the left (bearing > 0) makes it turn right (clockwise, negative), something on
// the right makes it turn left. Dead ahead or dead behind it turns left, by convention.
inline double turn_away_from(double bearing, double magnitude_rad) {
  constexpr double kCentred = 1e-6;
  return std::sin(bearing) > kCentred ? -magnitude_rad : magnitude_rad;
}

}  // namespace cera::physical
