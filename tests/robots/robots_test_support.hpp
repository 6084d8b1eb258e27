#pragma once
// Helpers shared by the robots tests: the repository's worlds and maps, inline worlds, and
// open-loop driving.
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <string>

#include "robots/robots.hpp"

namespace robots::testing {

// A sonar reading with no echo.
inline constexpr double no_echo = std::numeric_limits<double>::infinity();

inline std::filesystem::path source_dir() { return CERA_SOURCE_DIR; }
inline std::filesystem::path world_file(const std::string& name) {
  return source_dir() / "models/mjcf/worlds" / (name + ".xml");
}
// The project's floor plans (copies of /work/shared/maps, kept in the repository for CI).
inline std::filesystem::path shared_map(const std::string& name) {
  return source_dir() / "models/mjcf/maps" / (name + ".yaml");
}

// A world of the shared scene and the robot, plus `worldbody` (geoms in the wall class etc.).
inline World inline_world(const std::string& worldbody, const std::string& name = "inline_world") {
  const auto models = World::models_dir();
  const std::string xml = "<mujoco model=\"" + name + "\">\n  <include file=\"" +
                          (models / "pioneer3dx.xml").string() + "\"/>\n  <include file=\"" +
                          (models / "scene.xml").string() + "\"/>\n  <worldbody>\n" + worldbody +
                          "\n  </worldbody>\n</mujoco>\n";
  return World::from_mjcf_string(xml, name);
}

// Open loop: hold (v, w) for `seconds` of simulated time.
inline void drive(Simulation& sim, double v, double w, double seconds) {
  cera::MotorCommand command;
  command.v = v;
  command.w = w;
  command.issued_ms = sim.time_ms();
  sim.set_motor_command(command);
  const auto steps = static_cast<long>(std::llround(seconds / sim.timestep()));
  for (long i = 0; i < steps; ++i) sim.step();
}

inline double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }
inline double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }
inline double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

}  // namespace robots::testing
