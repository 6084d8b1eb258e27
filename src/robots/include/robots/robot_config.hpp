#pragma once
// How the simulated Pioneer 3DX senses and moves. The defaults are the documented values.
#include "cera/sensory_motor_services.hpp"

namespace robots {

using cranium::TimeMs;

// The robot's contract (models/mjcf/pioneer3dx.xml): sonar0..7, bumper_front_0..4 then
// bumper_rear_0..4.
inline constexpr int sonar_count = 8;
inline constexpr int bumper_panel_count = 10;

// The sonar ring: each transducer is a cone of rays cast with mj_ray from its site; the
// nearest echo wins.
struct SonarConfig {
  bool enabled = true;              // false: no rays are cast, every reading is +infinity
  int rays_per_cone = 5;            // spread evenly across the aperture, in the robot's plane
  double cone_aperture_deg = 30.0;  // full angle of the cone
  double min_range = 0.1;           // echoes nearer than this read min_range
  double max_range = 5.0;           // echoes farther than this are not seen (+infinity)
  TimeMs period_ms = 40;            // a scan every period_ms of simulated time, from t = 0
  bool specular_loss = false;       // a ray meeting a surface at grazing incidence is lost
  double max_incidence_deg = 22.5;  // ... at more than this from the surface normal
};

struct BumperConfig {
  double press_threshold_n = 1.0;   // a panel is pressed while its contact force exceeds this
};

struct RobotConfig {
  SonarConfig sonar;
  BumperConfig bumper;
  cera::MotorLimits motor;          // the motor service clips (v, w) to these
};

// Throws std::invalid_argument naming the field and what was expected.
void validate(const RobotConfig& config);

}  // namespace robots
