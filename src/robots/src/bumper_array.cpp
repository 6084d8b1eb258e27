#include "bumper_array.hpp"

#include "noise_model.hpp"

namespace robots::detail {

BumperArray::BumperArray(const RobotModel& robot, const BumperConfig& config)
    : touch_(robot.bumper_touch), threshold_(config.press_threshold_n), pressed_(bumper_panel_count, false) {}

void BumperArray::update(const mjData* d, const BumperNoise& noise, cera::TimeMs now,
                         std::vector<cera::BumperContact>& events) {
  for (int i = 0; i < bumper_panel_count; ++i) {
    const bool pressed = d->sensordata[touch_[i]] > threshold_ && !contains(noise.dead_panels, i);
    if (pressed != pressed_[i]) {
      pressed_[i] = pressed;
      events.push_back(cera::BumperContact{i, pressed, now});
    }
  }
}

}  // namespace robots::detail
