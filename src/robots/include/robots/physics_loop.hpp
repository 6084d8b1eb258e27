#pragma once
// The physics loop: MuJoCo steps a Simulation while CERA runs its cycles. The two share only a
// sensor frame (latest sonar scan, bumper state and queued press/release events, odometry) and
// a motor command; the cera:: services handed to CERA are views onto that exchange. "The
// physics thread" below is a thread of its own in fast and realtime modes; in lockstep, where
// the physics would only wait while CERA runs, it is the caller's thread, which runs each
// cycle in line between the steps.
//
// Modes:
//   realtime  physics paced to the wall clock (times realtime_factor); CERA runs a cycle on
//             the newest frame each time one is ready, skipping frames it was too slow for;
//   fast      the same, unpaced;
//   lockstep  every steps_per_cycle steps the physics waits while CERA runs one cycle on the
//             frame of that instant, then applies the motor command it left: the episode is a
//             pure function of the scenario and the seed.
// Frames are ready every steps_per_cycle steps in every mode, starting at t = 0.
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cera/sensory_motor_services.hpp"
#include "robots/simulation.hpp"

namespace robots {

enum class LoopMode { realtime, fast, lockstep };

struct LoopConfig {
  LoopMode mode = LoopMode::lockstep;
  int steps_per_cycle = 5;         // physics steps per CERA cycle (5 x 2 ms = 10 ms)
  double duration_s = 60.0;        // simulated time to run
  double realtime_factor = 1.0;    // realtime mode: simulated seconds per wall second
};

enum class LoopStatus {
  completed,  // ran for duration_s
  diverged,   // MuJoCo's state went bad (message says how)
  stopped,    // request_stop()
  error,      // MuJoCo raised an error, or a scheduled event or the observer threw
};

const char* to_string(LoopStatus status);

// A motor command that answers a stimulus (MotorCommand::stimulus_ms >= 0), at the step it was
// first applied: its reflex latency is applied_ms - stimulus_ms.
struct ReflexLatency {
  TimeMs stimulus_ms = 0;
  TimeMs issued_ms = 0;
  TimeMs applied_ms = 0;
};

// What the step observer sees after each step (physics thread; spans valid during the call).
struct StepView {
  TimeMs time_ms = 0;                        // simulated time after the step
  std::uint64_t step = 0;                    // steps taken so far
  Pose2D pose;                               // ground truth
  const cera::Odometry& odometry;            // dead reckoning (odometry frame), as published
  const std::vector<bool>& bumper_pressed;   // one per panel
  WheelCommand wheels;                       // applied during the step
  cera::MotorCommand command;                // the command behind it
  std::optional<ReflexLatency> reflex;       // set on the step a reflex command was first applied
  std::span<const double> qpos;              // for a renderer's copy of the state
  const cera::SonarScan& sonar;              // the latest scan
  std::span<const SonarCone> sonar_cones;    // world-frame cones of that scan
  bool new_scan = false;                     // the scan was taken in this step
};

struct LoopResult {
  LoopStatus status = LoopStatus::completed;
  std::string message;                       // why it ended, one line
  TimeMs end_ms = 0;                         // simulated time at the end
  std::uint64_t steps = 0;
  std::uint64_t cycles = 0;                  // CERA cycles run
  double wall_seconds = 0.0;
  std::vector<ReflexLatency> reflexes;       // in the order they were applied
  std::vector<std::string> warnings;         // MuJoCo warnings
};

class PhysicsLoop {
 public:
  // The Simulation must outlive the loop; between construction and the end of run() only the
  // physics thread may touch it (through events and the observer).
  PhysicsLoop(Simulation& simulation, LoopConfig config);
  ~PhysicsLoop();
  PhysicsLoop(const PhysicsLoop&) = delete;
  PhysicsLoop& operator=(const PhysicsLoop&) = delete;

  // The services CERA is given: views onto the exchange, safe to use from the caller's thread
  // during run(). They stay valid for the loop's lifetime.
  cera::SensoryMotorServices services();

  // Runs `event` on the physics thread at the first step whose time is >= at_ms, before that
  // step senses (so a fault injected at t is already in the readings of t). Events at the same
  // time run in the order they were scheduled. Thread-safe.
  void schedule(TimeMs at_ms, std::function<void(Simulation&)> event);

  // Called on the physics thread after each step. Set it before run().
  void set_step_observer(std::function<void(const StepView&)> observer);

  // Runs the episode; blocks until it ends. `cera_cycle(now)` runs on the caller's thread, one
  // call per cycle. An exception from cera_cycle stops the physics and is rethrown here.
  // Call once.
  LoopResult run(const std::function<void(TimeMs now)>& cera_cycle);

  // Ends the episode at the next step (status stopped). Thread-safe and async-signal-safe
  // (it only sets a lock-free atomic flag).
  void request_stop() noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace robots
