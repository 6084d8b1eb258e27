#pragma once
// Dead reckoning from the wheel encoders: differential-drive kinematics over each pair of
// encoder increments, in the odometry frame anchored at the start pose (0, 0, 0 there).
#include "cera/sensory_motor_services.hpp"

namespace robots::detail {

class OdometryIntegrator {
 public:
  OdometryIntegrator(double wheel_radius, double track) : radius_(wheel_radius), track_(track) {}

  // Measured increments (radians) over dt seconds, ending at `now`.
  void integrate(double left, double right, double dt, cera::TimeMs now);
  // The first reading: the encoders' zero, no motion.
  void start(cera::TimeMs now);

  const cera::Odometry& odometry() const { return odometry_; }

 private:
  double radius_;
  double track_;
  cera::Odometry odometry_;
};

}  // namespace robots::detail
