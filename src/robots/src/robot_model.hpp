#pragma once
// The Pioneer 3DX's parts, looked up by their contract names (models/mjcf/pioneer3dx.xml)
// once per World, and the geometry the services derive from them.
#include <array>
#include <string>
#include <vector>

#include <mujoco/mjmodel.h>

#include "cera/sensory_motor_services.hpp"
#include "robots/robot_config.hpp"

namespace robots::detail {

struct SonarMount {
  int site = -1;
  double x = 0.0;        // robot frame
  double y = 0.0;
  double heading = 0.0;  // radians
};

struct RobotModel {
  int root_body = -1;
  int root_qpos = -1;          // qpos address of the free joint pioneer_root
  int root_qvel = -1;
  int left_wheel_joint = -1;
  int right_wheel_joint = -1;
  int left_motor = -1;         // actuator ids
  int right_motor = -1;
  int left_encoder = -1;       // sensordata addresses of the jointpos sensors
  int right_encoder = -1;
  double wheel_radius = 0.0;
  double track = 0.0;          // distance between the wheels
  double max_wheel_speed = 0.0;  // rad/s, from the motors' ctrlrange
  double footprint_radius = 0.0;  // circle around every geom that can touch a wall
  std::array<SonarMount, sonar_count> sonars;
  std::array<int, bumper_panel_count> bumper_sites{};
  std::array<int, bumper_panel_count> bumper_touch{};  // sensordata addresses
  std::array<cera::BumperPanel, bumper_panel_count> panels;
  std::vector<int> obstacle_mocap;  // mocap ids of obstacle0, obstacle1, ... (as many as exist)
  std::vector<int> obstacle_body;
};

// Throws std::runtime_error "<world_name>: <what is missing>".
RobotModel find_robot(const mjModel* model, const std::string& world_name);

// The geom groups and collision bits the worlds use (scene.xml).
inline constexpr int wall_group = 1;
inline constexpr int wall_collision_bits = 2;

}  // namespace robots::detail
