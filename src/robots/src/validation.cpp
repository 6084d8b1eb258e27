// Config checks: bad values are user input, so they get a message naming the field.
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "robots/noise.hpp"
#include "robots/robot_config.hpp"

namespace robots {
namespace {

void require(bool ok, const std::string& field, const std::string& expected, double got) {
  if (!ok) {
    char number[32];
    std::snprintf(number, sizeof number, "%g", got);
    throw std::invalid_argument(field + " must be " + expected + ", got " + number);
  }
}

void require_probability(double p, const std::string& field) {
  require(p >= 0.0 && p <= 1.0, field, "in [0, 1]", p);
}

void require_non_negative(double x, const std::string& field) {
  require(std::isfinite(x) && x >= 0.0, field, "finite and >= 0", x);
}

void require_indices(const std::vector<int>& indices, int count, const std::string& field) {
  for (int i : indices) {
    require(i >= 0 && i < count, field, "indices in [0, " + std::to_string(count) + ")", i);
  }
}

}  // namespace

void validate(const RobotConfig& config) {
  const SonarConfig& s = config.sonar;
  require(s.rays_per_cone >= 1, "SonarConfig.rays_per_cone", ">= 1", s.rays_per_cone);
  require(s.cone_aperture_deg >= 0.0 && s.cone_aperture_deg < 180.0, "SonarConfig.cone_aperture_deg",
          "in [0, 180)", s.cone_aperture_deg);
  require(s.min_range >= 0.0, "SonarConfig.min_range", ">= 0", s.min_range);
  require(s.max_range > s.min_range && std::isfinite(s.max_range), "SonarConfig.max_range",
          "finite and > min_range", s.max_range);
  require(s.period_ms >= 1, "SonarConfig.period_ms", ">= 1", static_cast<double>(s.period_ms));
  require(s.max_incidence_deg > 0.0 && s.max_incidence_deg <= 90.0, "SonarConfig.max_incidence_deg",
          "in (0, 90]", s.max_incidence_deg);
  require_non_negative(config.bumper.press_threshold_n, "BumperConfig.press_threshold_n");
  require(config.motor.max_speed > 0.0, "MotorLimits.max_speed", "> 0", config.motor.max_speed);
  require(config.motor.max_turn_rate > 0.0, "MotorLimits.max_turn_rate", "> 0",
          config.motor.max_turn_rate);
}

void validate(const NoiseConfig& noise) {
  const SonarNoise& s = noise.sonar;
  require_non_negative(s.range_sd_m, "SonarNoise.range_sd_m");
  require(std::isfinite(s.bias_m), "SonarNoise.bias_m", "finite", s.bias_m);
  require_probability(s.dropout_probability, "SonarNoise.dropout_probability");
  require_probability(s.spurious_max_range_probability, "SonarNoise.spurious_max_range_probability");
  require_indices(s.dead, sonar_count, "SonarNoise.dead");
  require_indices(s.stuck, sonar_count, "SonarNoise.stuck");
  require_indices(noise.bumper.dead_panels, bumper_panel_count, "BumperNoise.dead_panels");
  const OdometryNoise& o = noise.odometry;
  require(std::isfinite(o.left_scale_error) && o.left_scale_error > -1.0, "OdometryNoise.left_scale_error",
          "finite and > -1", o.left_scale_error);
  require(std::isfinite(o.right_scale_error) && o.right_scale_error > -1.0,
          "OdometryNoise.right_scale_error", "finite and > -1", o.right_scale_error);
  require_non_negative(o.slip_sd_per_sqrt_rad, "OdometryNoise.slip_sd_per_sqrt_rad");
}

}  // namespace robots
