#pragma once
// The cera:: sensory-motor services as views onto the exchange: what CERA calls on its own
// thread. The fixed descriptions (transducers, panels, limits) are copied in at construction.
#include <vector>

#include "cera/sensory_motor_services.hpp"
#include "sensor_exchange.hpp"

namespace robots::detail {

class SonarView final : public cera::SonarService {
 public:
  SonarView(SensorExchange& exchange, std::vector<cera::SonarTransducer> transducers)
      : exchange_(exchange), transducers_(std::move(transducers)) {}
  std::span<const cera::SonarTransducer> transducers() const override { return transducers_; }
  cera::SonarScan latest() const override { return exchange_.sonar(); }

 private:
  SensorExchange& exchange_;
  std::vector<cera::SonarTransducer> transducers_;
};

class BumperView final : public cera::BumperService {
 public:
  BumperView(SensorExchange& exchange, std::vector<cera::BumperPanel> panels)
      : exchange_(exchange), panels_(std::move(panels)) {}
  std::span<const cera::BumperPanel> panels() const override { return panels_; }
  std::vector<bool> pressed() const override { return exchange_.pressed(); }
  std::vector<cera::BumperContact> take_events() override { return exchange_.take_events(); }

 private:
  SensorExchange& exchange_;
  std::vector<cera::BumperPanel> panels_;
};

class OdometryView final : public cera::OdometryService {
 public:
  explicit OdometryView(SensorExchange& exchange) : exchange_(exchange) {}
  cera::Odometry latest() const override { return exchange_.odometry(); }

 private:
  SensorExchange& exchange_;
};

class MotorView final : public cera::MotorService {
 public:
  MotorView(SensorExchange& exchange, cera::MotorLimits limits) : exchange_(exchange), limits_(limits) {}
  cera::MotorLimits limits() const override { return limits_; }
  void command(const cera::MotorCommand& command) override { exchange_.command(command); }

 private:
  SensorExchange& exchange_;
  cera::MotorLimits limits_;
};

}  // namespace robots::detail
