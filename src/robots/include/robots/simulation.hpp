#pragma once
// One episode's physics and the robot's sensors, on one thread: MuJoCo's state (mjData), the
// sonar cones, bumper panels and odometry with their noise, and the motor command. The
// PhysicsLoop drives it on its own thread; tests and tools can also step it directly.
//
// A step at simulated time t: sense() runs MuJoCo's position and velocity stages (mj_step1)
// and reads the sensors at t; the motor command is applied; advance() finishes the step
// (mj_step2) to t + dt. step() does both. The sonar scans every SonarConfig::period_ms.
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>

#include "cera/sensory_motor_services.hpp"
#include "robots/ground_truth.hpp"
#include "robots/noise.hpp"
#include "robots/pose.hpp"
#include "robots/robot_config.hpp"
#include "robots/world.hpp"

namespace robots {

// A sonar cone's axis in the world frame at its last scan (for overlays and video).
struct SonarCone {
  double origin[3] = {0.0, 0.0, 0.0};
  double direction[3] = {1.0, 0.0, 0.0};  // unit vector
  double half_angle = 0.0;                 // radians
};

// The wheel speeds a motor command became, after clipping.
struct WheelCommand {
  double left_rad_s = 0.0;
  double right_rad_s = 0.0;
  double v = 0.0;   // the (v, w) they realise
  double w = 0.0;
};

enum class SimulationHealth {
  running,
  diverged,  // the state went bad (NaN, inf, or a MuJoCo instability warning)
  failed,    // MuJoCo raised an error (a MujocoError was thrown from a step)
};

class Simulation {
 public:
  // The robot starts at rest at `start` (checked against the walls: throws if it overlaps
  // one). Throws std::invalid_argument for bad configs.
  Simulation(const World& world, Pose2D start, RobotConfig robot = {}, NoiseConfig noise = {},
             std::uint64_t seed = 0);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const World& world() const noexcept;
  const mjModel* model() const noexcept;
  const mjData* data() const noexcept;
  // For scripted events and fault-injection tests; do not touch it while a PhysicsLoop runs
  // except from an event or the step observer (both run on the physics thread).
  mjData* mutable_data() noexcept;
  const RobotConfig& robot_config() const noexcept;
  std::uint64_t seed() const noexcept;

  TimeMs time_ms() const noexcept;          // simulated time of the current state
  std::uint64_t step_count() const noexcept;
  double timestep() const noexcept;         // seconds
  Pose2D start_pose() const noexcept;

  // Ground truth, for metrics only: never give these to the agent.
  Pose2D ground_truth_pose() const noexcept;
  GroundTruthGrid ground_truth_grid(double cell_size = 0.1) const;  // with obstacles as placed

  // The spare obstacles (obstacle0..3): place one standing on the floor at `pose`, or park
  // it back under the floor. Throws std::out_of_range for a bad index.
  int obstacle_count() const noexcept;
  void place_obstacle(int index, Pose2D pose);
  void park_obstacle(int index);
  // A horizontal world-frame force (N) on the chassis for the next `duration_ms`.
  void push(double fx, double fy, TimeMs duration_ms);

  // Noise and faults: a change applies from the next reading on.
  const NoiseConfig& noise() const noexcept;
  void set_noise(const NoiseConfig& noise);

  // The motor service's command; it applies from the next step on (clipped to the limits).
  void set_motor_command(const cera::MotorCommand& command);
  const cera::MotorCommand& motor_command() const noexcept;
  const WheelCommand& wheel_command() const noexcept;   // as applied in the last step

  // One physics step, in two halves (see above) or whole.
  void sense();
  void advance();
  void step();

  // The sensors, as read by the last sense().
  std::span<const cera::SonarTransducer> sonar_transducers() const noexcept;
  const cera::SonarScan& sonar_scan() const noexcept;     // the latest scan
  bool sonar_scanned() const noexcept;                    // the last sense() took a new scan
  std::span<const SonarCone> sonar_cones() const noexcept;
  std::span<const cera::BumperPanel> bumper_panels() const noexcept;
  const std::vector<bool>& bumper_pressed() const noexcept;
  std::vector<cera::BumperContact> take_bumper_events();  // since the last call, in time order
  const cera::Odometry& odometry() const noexcept;

  // A MuJoCo warning that the state went bad (mjWARN_BADQPOS/QVEL/QACC/CTRL, or NaN/inf in
  // qpos/qvel) ends the simulation, and so does a MuJoCo error: further steps throw
  // std::logic_error.
  SimulationHealth health() const noexcept;
  const std::string& health_message() const noexcept;
  // MuJoCo warnings seen so far (including the one that made it diverge), oldest first.
  const std::vector<std::string>& warnings() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace robots
