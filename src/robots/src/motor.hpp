#pragma once
// The motor service's arithmetic: (v, w) clipped to the limits, turned into wheel speeds, and
// scaled down together if a wheel would exceed its top speed (keeping the path's curvature).
#include "cera/sensory_motor_services.hpp"
#include "robots/simulation.hpp"

namespace robots::detail {

WheelCommand wheel_command(const cera::MotorCommand& command, const cera::MotorLimits& limits,
                           double wheel_radius, double track, double max_wheel_speed);

}  // namespace robots::detail
