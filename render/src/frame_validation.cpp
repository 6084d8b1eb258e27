#include "frame_validation.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "image_files.hpp"
#include "map_drawing.hpp"

namespace render::detail {
namespace {

bool finite(const Vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

void check_size(const std::string& what, const std::vector<double>& values, std::size_t expected,
                bool may_be_empty) {
  if (values.size() != expected && !(may_be_empty && values.empty())) {
    throw std::invalid_argument(what + " has " + std::to_string(values.size()) + " values, expected " +
                                std::to_string(expected) + (may_be_empty ? " (or none)" : ""));
  }
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) throw std::invalid_argument(what + "[" + std::to_string(i) + "] is not finite");
  }
}

void check_sonar(const std::string& where, const SonarCone& cone) {
  if (!finite(cone.origin) || !finite(cone.direction)) throw std::invalid_argument(where + " is not finite");
  if (std::hypot(cone.direction.x, cone.direction.y, cone.direction.z) < 1e-9) {
    throw std::invalid_argument(where + " has a zero direction");
  }
  if (!(cone.half_angle > 0.0 && cone.half_angle < 0.5 * std::numbers::pi)) {
    throw std::invalid_argument(where + " has half_angle " + fixed(cone.half_angle, 3) +
                                ", expected (0, pi/2) radians");
  }
  if (!(cone.max_range > 0.0) || !std::isfinite(cone.max_range)) {
    throw std::invalid_argument(where + " has max_range " + fixed(cone.max_range, 3) + ", expected > 0");
  }
  if (std::isnan(cone.range) || cone.range < 0.0) {
    throw std::invalid_argument(where + " has range " + fixed(cone.range, 3) + ", expected >= 0 or +inf");
  }
}

}  // namespace

void validate_frame(const FrameState& frame, const ModelShape& shape) {
  if (!std::isfinite(frame.sim_time)) throw std::invalid_argument("render frame: sim_time is not finite");
  const std::string where = "render frame at t = " + fixed(frame.sim_time, 3) + " s: ";
  check_size(where + "qpos", frame.qpos, static_cast<std::size_t>(shape.nq), false);
  check_size(where + "mocap_pos", frame.mocap_pos, 3 * static_cast<std::size_t>(shape.nmocap), true);
  check_size(where + "mocap_quat", frame.mocap_quat, 4 * static_cast<std::size_t>(shape.nmocap), true);
  if (frame.bumpers_pressed.size() > shape.bumper_sites) {
    throw std::invalid_argument(where + std::to_string(frame.bumpers_pressed.size()) +
                                " bumper flags for " + std::to_string(shape.bumper_sites) + " bumper sites");
  }
  for (std::size_t i = 0; i < frame.sonars.size(); ++i) {
    check_sonar(where + "sonar " + std::to_string(i), frame.sonars[i]);
  }
  if (!std::isnan(frame.coverage) && !(frame.coverage >= 0.0 && frame.coverage <= 1.0)) {
    throw std::invalid_argument(where + "coverage " + fixed(frame.coverage, 3) +
                                " is not a fraction in [0, 1] (or NaN)");
  }
  validate_map(frame.map, where.substr(0, where.size() - 2).c_str());
}

}  // namespace render::detail
