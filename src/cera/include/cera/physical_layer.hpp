#pragma once
// The CERA physical layer's specialized processors (paper 2.2, 2.4, 3.1). Each is a
// cranium::SpecializedProcessor; physical_layer.cpp wires them into the physical workspace.
//
// Bottom-up: raw data -> sensor preprocessors -> single percepts -> percept aggregators and
// sensory predictors -> complex percepts (also sent up to the mission layer).
// Reflex loop (a): bumper complex percept -> BumpReflex -> evasive simple behavior.
// Top-down: simple behaviors -> ActionPlanner -> atomic actions -> ActionPreprocessor ->
// single actions -> ActionDispatcher -> motor service.
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "cera/actions.hpp"
#include "cera/behaviors.hpp"
#include "cera/body.hpp"
#include "cera/mission_percepts.hpp"
#include "cera/percepts.hpp"
#include "cera/sensory_motor_services.hpp"
#include "cranium/processor.hpp"

namespace cera {

// --- proprioception module -------------------------------------------------------------
class ProprioceptionModule final : public cranium::SpecializedProcessor {
 public:
  ProprioceptionModule();
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;
};

// --- sensor preprocessors --------------------------------------------------------------
class SonarPreprocessor final : public cranium::SpecializedProcessor {
 public:
  explicit SonarPreprocessor(std::vector<SonarTransducer> transducers);
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  std::vector<SonarTransducer> transducers_;
};

class BumperPreprocessor final : public cranium::SpecializedProcessor {
 public:
  explicit BumperPreprocessor(std::vector<BumperPanel> panels);
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  std::vector<BumperPanel> panels_;
};

// --- percept aggregators ---------------------------------------------------------------
struct BumperAggregatorConfig {
  cranium::TimeMs window_ms = 60;  // presses this close in time belong together
};

class BumperAggregator final : public cranium::SpecializedProcessor {
 public:
  BumperAggregator(std::vector<BumperPanel> panels, BumperAggregatorConfig config = {});
  ~BumperAggregator() override;
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  struct State;
  std::vector<BumperPanel> panels_;
  BumperAggregatorConfig config_;
  std::unique_ptr<State> state_;
};

// Groups one scan's single percepts by time: a SonarScanPercept per complete scan.
class SonarScanAggregator final : public cranium::SpecializedProcessor {
 public:
  explicit SonarScanAggregator(int transducer_count);
  ~SonarScanAggregator() override;
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  struct State;
  int transducer_count_;
  std::unique_ptr<State> state_;
};

struct ObstacleAggregatorConfig {
  double join_distance_m = 0.4;  // echo points closer than this belong to one obstacle
};

// Groups a scan's echo points by place: one ObstacleComplexPercept per cluster.
class ObstacleAggregator final : public cranium::SpecializedProcessor {
 public:
  explicit ObstacleAggregator(ObstacleAggregatorConfig config = {});
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  ObstacleAggregatorConfig config_;
};

// --- sensory predictors ----------------------------------------------------------------
struct SonarPredictorConfig {
  cranium::TimeMs memory_ms = 1500;  // recent echo points used for the prediction
  double min_deviation_m = 0.35;     // mismatch when |measured - predicted| exceeds
  double relative_deviation = 0.25;  //   max(min_deviation_m, relative_deviation * predicted)
};

// One per transducer: predicts that sonar's next reading from the recent echo points of all
// sonars moved by the robot's own motion (odometry); a large deviation is a mismatch.
class SonarPredictor final : public cranium::SpecializedProcessor {
 public:
  SonarPredictor(SonarTransducer transducer, int index, SonarPredictorConfig config = {});
  ~SonarPredictor() override;
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  struct State;
  SonarTransducer transducer_;
  int index_;
  SonarPredictorConfig config_;
  std::unique_ptr<State> state_;
};

// --- reactive processors ---------------------------------------------------------------
struct BumpReflexConfig {
  double back_off_m = 0.25;
  double turn_deg = 60.0;
  double speed = 0.3;
};

class BumpReflex final : public cranium::SpecializedProcessor {
 public:
  explicit BumpReflex(BumpReflexConfig config = {});
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  BumpReflexConfig config_;
};

struct AvoidanceReflexConfig {
  RobotFootprint footprint;
  double trigger_distance_m = 0.3;   // from the body outline
  double max_time_to_impact_s = 1.0;
  double horizon_s = 1.5;            // how far ahead the body's motion is rolled
  double turn_deg = 50.0;
  cranium::TimeMs refractory_ms = 800;  // one avoidance at a time
  // A turn in place that would sweep a body corner into an obstacle: back straight off it until
  // the corners clear it by this much (turning back would only undo the turn the robot's
  // behavior needs and will start again), at this speed, and at most this far.
  double turn_clearance_m = 0.05;
  double back_off_speed = 0.2;   // m/s
  double max_back_off_m = 0.3;
};

// Monitors the sonar obstacle complex percepts and the body's motion and makes an avoidance
// simple behavior only when an obstacle is close and being approached (a reflex: it needs no
// upper layer): turn away from it, or, when a turn in place is what approaches it, back off it
// so that the turn is free.
class AvoidanceReflex final : public cranium::SpecializedProcessor {
 public:
  explicit AvoidanceReflex(AvoidanceReflexConfig config = {});
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  AvoidanceReflexConfig config_;
  cranium::TimeMs last_ms_ = -1000000;
};

// --- action generation -----------------------------------------------------------------
struct ActionPlannerConfig {
  double rotate_threshold_deg = 20.0;  // go_to: rotate in place first when the bearing exceeds
  double cruise_speed = 0.45;          // m/s
  double approach_gain = 0.8;          // speed = min(cruise, gain * distance)
  double min_speed = 0.12;
  double turn_rate = 1.5;              // rad/s for rotate in place
};

class ActionPlanner final : public cranium::SpecializedProcessor {
 public:
  explicit ActionPlanner(ActionPlannerConfig config = {});
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  ActionPlannerConfig config_;
};

class ActionPreprocessor final : public cranium::SpecializedProcessor {
 public:
  ActionPreprocessor();
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;
};

struct ActionDispatcherConfig {
  RobotFootprint footprint;             // obstacle distances are from its outline
  cranium::TimeMs max_queue_ms = 1000;  // an action planned longer ago than this is aborted
  double max_speed = 0.6;               // safety limits (also never above the motor's limits)
  double max_turn_rate = 2.5;
  double slow_zone_m = 0.6;             // forward speed scales down as the nearest obstacle
  double stop_zone_m = 0.12;            //   ahead gets closer than slow_zone_m (0 at stop_zone_m)
  double angle_tolerance_deg = 2.0;
  double heading_gain = 2.0;
  double rotate_gain = 3.0;
};

using MotorSink = std::function<void(const MotorCommand&)>;

// The action dispatcher: a priority queue of single actions (priority, then arrival, then step);
// a higher-priority action preempts the running one; an action queued longer than
// max_queue_ms is aborted; every command is clipped to the safety limits; odometry (body
// state) closes the loop on each action's angle or distance.
class ActionDispatcher final : public cranium::SpecializedProcessor {
 public:
  ActionDispatcher(ActionDispatcherConfig config, MotorLimits limits, MotorSink motor);
  ~ActionDispatcher() override;
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  struct State;
  ActionDispatcherConfig config_;
  MotorLimits limits_;
  MotorSink motor_;
  std::unique_ptr<State> state_;
};

}  // namespace cera
