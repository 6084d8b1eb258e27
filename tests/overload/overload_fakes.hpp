#pragma once
// Sensory-motor services for driving a CeraAgent without a simulator: a Pioneer-shaped sonar
// ring and bumper array whose readings the test sets, still odometry, and a motor that records
// every command.
#include <cmath>
#include <numbers>
#include <span>
#include <utility>
#include <vector>

#include "cera/sensory_motor_services.hpp"

namespace overload_test {

constexpr double deg(double d) { return d * std::numbers::pi / 180.0; }

class FakeSonar : public cera::SonarService {
 public:
  FakeSonar() {
    // the front ring of platform-notes.md: x, y, heading
    const double ring[8][3] = {{0.069, 0.136, 90},   {0.114, 0.119, 50},   {0.148, 0.078, 30},
                               {0.166, 0.027, 10},   {0.166, -0.027, -10}, {0.148, -0.078, -30},
                               {0.114, -0.119, -50}, {0.069, -0.136, -90}};
    for (const auto& t : ring) transducers_.push_back({t[0], t[1], deg(t[2]), deg(15.0), 0.1, 5.0});
  }
  std::span<const cera::SonarTransducer> transducers() const override { return transducers_; }
  cera::SonarScan latest() const override { return scan_; }

  // A new scan at `now_ms` with every transducer reading `range_m`.
  void scan(cera::TimeMs now_ms, double range_m) {
    scan_.time_ms = now_ms;
    ++scan_.sequence;
    scan_.range_m.assign(transducers_.size(), range_m);
  }

 private:
  std::vector<cera::SonarTransducer> transducers_;
  cera::SonarScan scan_;
};

class FakeBumper : public cera::BumperService {
 public:
  FakeBumper() {
    const double front[] = {-52, -19, 0, 19, 52};
    for (int i = 0; i < 5; ++i) panels_.push_back({i, true, deg(front[i]), 0.26, deg(12.0)});
    for (int i = 0; i < 5; ++i) {
      panels_.push_back({5 + i, false, std::remainder(deg(180.0 - front[i]), 2 * std::numbers::pi), 0.26, deg(12.0)});
    }
    pressed_.assign(panels_.size(), false);
  }
  std::span<const cera::BumperPanel> panels() const override { return panels_; }
  std::vector<bool> pressed() const override { return pressed_; }
  std::vector<cera::BumperContact> take_events() override { return std::exchange(events_, {}); }

  void set(int panel, bool pressed, cera::TimeMs now_ms) {
    pressed_[static_cast<std::size_t>(panel)] = pressed;
    events_.push_back({panel, pressed, now_ms});
  }

 private:
  std::vector<cera::BumperPanel> panels_;
  std::vector<bool> pressed_;
  std::vector<cera::BumperContact> events_;
};

// The robot stands still at the odometry origin, one reading per cycle.
class FakeOdometry : public cera::OdometryService {
 public:
  cera::Odometry latest() const override { return odometry_; }
  void at(cera::TimeMs now_ms) { odometry_.time_ms = now_ms; }

 private:
  cera::Odometry odometry_;
};

class RecordingMotor : public cera::MotorService {
 public:
  cera::MotorLimits limits() const override { return {}; }
  void command(const cera::MotorCommand& command) override { commands.push_back(command); }
  std::vector<cera::MotorCommand> commands;
};

}  // namespace overload_test
