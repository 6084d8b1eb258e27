#include "sensor_exchange.hpp"

namespace robots::detail {

void SensorExchange::publish(const cera::SonarScan* new_scan, const std::vector<bool>& pressed,
                             std::vector<cera::BumperContact> events, const cera::Odometry& odometry) {
  std::lock_guard lock(mutex_);
  if (new_scan) scan_ = *new_scan;
  pressed_ = pressed;
  events_.insert(events_.end(), events.begin(), events.end());
  while (events_.size() > max_queued_events) events_.pop_front();
  odometry_ = odometry;
}

bool SensorExchange::take_command(std::uint64_t& seen, cera::MotorCommand& command) const {
  std::lock_guard lock(mutex_);
  if (command_sequence_ == seen) return false;
  seen = command_sequence_;
  command = command_;
  return true;
}

cera::SonarScan SensorExchange::sonar() const {
  std::lock_guard lock(mutex_);
  return scan_;
}

std::vector<bool> SensorExchange::pressed() const {
  std::lock_guard lock(mutex_);
  return pressed_;
}

std::vector<cera::BumperContact> SensorExchange::take_events() {
  std::lock_guard lock(mutex_);
  std::vector<cera::BumperContact> taken(events_.begin(), events_.end());
  events_.clear();
  return taken;
}

cera::Odometry SensorExchange::odometry() const {
  std::lock_guard lock(mutex_);
  return odometry_;
}

void SensorExchange::command(const cera::MotorCommand& command) {
  std::lock_guard lock(mutex_);
  command_ = command;
  ++command_sequence_;
}

}  // namespace robots::detail
