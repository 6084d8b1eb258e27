#pragma once
// What the physics thread and CERA share: the latest sensor frame (physics -> CERA) and the
// motor command (CERA -> physics), behind one mutex; readers copy out.
#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include "cera/sensory_motor_services.hpp"

namespace robots::detail {

class SensorExchange {
 public:
  // Events nobody takes are dropped oldest first beyond this many.
  static constexpr std::size_t max_queued_events = 4096;

  // physics side: the frame after a step's sensing
  void publish(const cera::SonarScan* new_scan, const std::vector<bool>& pressed,
               std::vector<cera::BumperContact> events, const cera::Odometry& odometry);
  // The command CERA left, if it is newer than `seen` (then `seen` is updated).
  bool take_command(std::uint64_t& seen, cera::MotorCommand& command) const;

  // CERA side
  cera::SonarScan sonar() const;
  std::vector<bool> pressed() const;
  std::vector<cera::BumperContact> take_events();
  cera::Odometry odometry() const;
  void command(const cera::MotorCommand& command);

 private:
  mutable std::mutex mutex_;
  cera::SonarScan scan_;
  std::vector<bool> pressed_;
  std::deque<cera::BumperContact> events_;
  cera::Odometry odometry_;
  cera::MotorCommand command_;
  std::uint64_t command_sequence_ = 0;
};

}  // namespace robots::detail
