#pragma once
// The sonar ring's geometry: each transducer a cone of rays cast with mj_ray from its site,
// against group-1 geoms only (walls and obstacles), skipping the robot's own body, and for a
// floor plan against its StaticWalls too (they are not in the stepped model). The nearest echo
// within range wins; with specular loss, rays meeting the surface farther than max_incidence
// from its normal return nothing.
#include <array>
#include <span>
#include <vector>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>
#include <mujoco/mjvisualize.h>

#include "cera/sensory_motor_services.hpp"
#include "robot_model.hpp"
#include "static_walls.hpp"
#include "robots/robot_config.hpp"
#include "robots/simulation.hpp"

namespace robots::detail {

class SonarArray {
 public:
  // `walls`: a floor plan's walls outside `model`, or null.
  SonarArray(const mjModel* model, const RobotModel& robot, const SonarConfig& config,
             const StaticWalls* walls = nullptr);

  std::span<const cera::SonarTransducer> transducers() const { return transducers_; }

  // The true nearest echo of each cone (+infinity: none within max_range; echoes nearer than
  // min_range read min_range), and where each cone pointed. Uses data's kinematics.
  void cast(const mjData* data, std::span<double> ranges, std::span<SonarCone> cones) const;

 private:
  // nearest accepted hit of one ray, or a negative number
  double cast_ray(const mjData* data, const mjtNum origin[3], const mjtNum direction[3]) const;

  const mjModel* model_;
  const StaticWalls* walls_;
  SonarConfig config_;
  int robot_body_;
  double min_cos_incidence_;
  std::array<mjtByte, mjNGROUP> wall_groups_{};
  std::vector<cera::SonarTransducer> transducers_;
  std::vector<int> sites_;
  // per transducer, the ray directions in its site's frame
  std::vector<std::vector<std::array<mjtNum, 3>>> rays_;
};

}  // namespace robots::detail
