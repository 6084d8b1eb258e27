#pragma once
// The bumper panels: a panel is pressed while the touch sensor on its site reads more than the
// press threshold (and the panel is not dead); every change becomes a press/release event.
#include <array>
#include <vector>

#include <mujoco/mjdata.h>

#include "cera/sensory_motor_services.hpp"
#include "robot_model.hpp"
#include "robots/noise.hpp"
#include "robots/robot_config.hpp"

namespace robots::detail {

class BumperArray {
 public:
  BumperArray(const RobotModel& robot, const BumperConfig& config);

  // Reads the touch sensors; appends an event per panel that changed, stamped `now`.
  void update(const mjData* data, const BumperNoise& noise, cera::TimeMs now,
              std::vector<cera::BumperContact>& events);

  const std::vector<bool>& pressed() const { return pressed_; }

 private:
  std::array<int, bumper_panel_count> touch_;
  double threshold_;
  std::vector<bool> pressed_;
};

}  // namespace robots::detail
