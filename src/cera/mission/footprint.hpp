#pragma once
// The robot's body outline in its own frame: distances to it and points inside it.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cera/mission_layer.hpp"

namespace cera::mission {

// Distance from a robot-frame point to the footprint rectangle; 0 on or inside it.
inline double footprint_distance(const RobotFootprint& f, const Vec2& p) {
  const double dx = std::max({-f.rear_m - p.x(), 0.0, p.x() - f.front_m});
  const double dy = std::max({-f.half_width_m - p.y(), 0.0, p.y() - f.half_width_m});
  return std::hypot(dx, dy);
}

inline bool inside_footprint(const RobotFootprint& f, const Vec2& p) {
  return p.x() >= -f.rear_m && p.x() <= f.front_m && std::abs(p.y()) <= f.half_width_m;
}

// Throws std::invalid_argument naming `who` unless every dimension is positive and finite.
inline void check_footprint(const RobotFootprint& f, const char* who) {
  const auto ok = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!ok(f.front_m) || !ok(f.rear_m) || !ok(f.half_width_m)) {
    throw std::invalid_argument(std::string(who) + ": the robot footprint needs positive front, rear and half width, got " +
                                std::to_string(f.front_m) + ", " + std::to_string(f.rear_m) + ", " +
                                std::to_string(f.half_width_m));
  }
}

}  // namespace cera::mission
