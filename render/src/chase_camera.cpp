#include "render/chase_camera.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace render {
namespace {

// The signed angle from `from` to `to`, in (-pi, pi].
double angle_difference(double from, double to) {
  return std::remainder(to - from, 2.0 * std::numbers::pi);
}

// How far an exponential filter with time constant `tau` moves towards its target in `dt`.
double smoothing_gain(double dt, double tau) { return 1.0 - std::exp(-dt / tau); }

}  // namespace

ChaseCamera::ChaseCamera(ChaseCameraOptions options) : options_(options) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!positive(options_.distance_m)) {
    throw std::invalid_argument("chase camera: distance_m must be > 0");
  }
  if (!positive(options_.position_time_constant_s) || !positive(options_.heading_time_constant_s)) {
    throw std::invalid_argument("chase camera: time constants must be > 0");
  }
  if (!(options_.max_lag_m >= 0.0)) {
    throw std::invalid_argument("chase camera: max_lag_m must be >= 0");
  }
  if (!(options_.elevation_deg > -90.0 && options_.elevation_deg < 90.0)) {
    throw std::invalid_argument("chase camera: elevation_deg must be in (-90, 90)");
  }
}

CameraPose ChaseCamera::update(double t, double x, double y, double z, double heading) {
  if (!started_ || t < last_t_) {
    x_ = x;
    y_ = y;
    heading_ = heading;
    started_ = true;
  } else {
    const double dt = t - last_t_;
    const double kp = smoothing_gain(dt, options_.position_time_constant_s);
    x_ += kp * (x - x_);
    y_ += kp * (y - y_);
    heading_ += smoothing_gain(dt, options_.heading_time_constant_s) * angle_difference(heading_, heading);
    heading_ = std::remainder(heading_, 2.0 * std::numbers::pi);

    // never trail the robot by more than max_lag_m, whatever it did since the last frame
    const double lag = std::hypot(x - x_, y - y_);
    if (lag > options_.max_lag_m) {
      const double keep = options_.max_lag_m / lag;
      x_ = x - (x - x_) * keep;
      y_ = y - (y - y_) * keep;
    }
  }
  last_t_ = t;

  CameraPose pose;
  pose.lookat[0] = x_;
  pose.lookat[1] = y_;
  pose.lookat[2] = z + options_.look_height_m;
  pose.distance = options_.distance_m;
  pose.azimuth_deg = heading_ * 180.0 / std::numbers::pi;
  pose.elevation_deg = options_.elevation_deg;
  return pose;
}

}  // namespace render
