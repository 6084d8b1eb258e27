#include "motor.hpp"

#include <algorithm>
#include <cmath>

namespace robots::detail {

WheelCommand wheel_command(const cera::MotorCommand& command, const cera::MotorLimits& limits,
                           double wheel_radius, double track, double max_wheel_speed) {
  // a NaN command is a bug upstream; stop rather than feed NaN to the physics
  const double v = std::isfinite(command.v) ? std::clamp(command.v, -limits.max_speed, limits.max_speed) : 0.0;
  const double w = std::isfinite(command.w) ? std::clamp(command.w, -limits.max_turn_rate, limits.max_turn_rate) : 0.0;

  double left = (v - w * track / 2.0) / wheel_radius;
  double right = (v + w * track / 2.0) / wheel_radius;
  const double fastest = std::max(std::abs(left), std::abs(right));
  const double scale = fastest > max_wheel_speed ? max_wheel_speed / fastest : 1.0;
  left *= scale;
  right *= scale;
  return WheelCommand{left, right, v * scale, w * scale};
}

}  // namespace robots::detail
