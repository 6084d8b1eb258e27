#include "odometry.hpp"

#include <cmath>
#include <numbers>

namespace robots::detail {

void OdometryIntegrator::start(cera::TimeMs now) {
  odometry_ = cera::Odometry{};
  odometry_.time_ms = now;
}

void OdometryIntegrator::integrate(double left, double right, double dt, cera::TimeMs now) {
  const double distance = radius_ * (left + right) / 2.0;
  const double turn = radius_ * (right - left) / track_;
  // move along the chord of the arc: heading halfway through the turn
  const double heading = odometry_.theta + turn / 2.0;
  odometry_.x += distance * std::cos(heading);
  odometry_.y += distance * std::sin(heading);
  odometry_.theta = std::remainder(odometry_.theta + turn, 2.0 * std::numbers::pi);
  odometry_.v = dt > 0.0 ? distance / dt : 0.0;
  odometry_.w = dt > 0.0 ? turn / dt : 0.0;
  odometry_.left_wheel_rad += left;
  odometry_.right_wheel_rad += right;
  odometry_.time_ms = now;
}

}  // namespace robots::detail
