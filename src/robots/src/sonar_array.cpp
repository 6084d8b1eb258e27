#include "sonar_array.hpp"

#include <cmath>
#include <limits>
#include <numbers>

#include <mujoco/mujoco.h>

#include "surface_normal.hpp"

namespace robots::detail {
namespace {

double radians(double degrees) { return degrees * std::numbers::pi / 180.0; }

}  // namespace

SonarArray::SonarArray(const mjModel* model, const RobotModel& robot, const SonarConfig& config,
                       const StaticWalls* walls)
    : model_(model),
      walls_(walls),
      config_(config),
      robot_body_(robot.root_body),
      min_cos_incidence_(std::cos(radians(config.max_incidence_deg))) {
  wall_groups_[wall_group] = 1;
  const double half_aperture = radians(config.cone_aperture_deg) / 2.0;
  for (const SonarMount& mount : robot.sonars) {
    cera::SonarTransducer t;
    t.x = mount.x;
    t.y = mount.y;
    t.heading = mount.heading;
    t.cone_half_angle = half_aperture;
    t.min_range = config.min_range;
    t.max_range = config.max_range;
    transducers_.push_back(t);
    sites_.push_back(mount.site);

    // a fan in the robot's plane, evenly across the aperture; expressed in the site's frame
    mjtNum site_in_body[9];
    mju_quat2Mat(site_in_body, model->site_quat + 4 * mount.site);
    std::vector<std::array<mjtNum, 3>> rays;
    for (int k = 0; k < config.rays_per_cone; ++k) {
      const double offset = config.rays_per_cone == 1
                                ? 0.0
                                : -half_aperture + 2.0 * half_aperture * k / (config.rays_per_cone - 1);
      const mjtNum in_body[3] = {std::cos(mount.heading + offset), std::sin(mount.heading + offset), 0.0};
      std::array<mjtNum, 3> in_site{};
      mju_mulMatTVec(in_site.data(), site_in_body, in_body, 3, 3);
      rays.push_back(in_site);
    }
    rays_.push_back(std::move(rays));
  }
}

double SonarArray::cast_ray(const mjData* d, const mjtNum origin[3], const mjtNum direction[3]) const {
  int geom = -1;
  const mjtNum distance =
      mj_ray(model_, d, origin, direction, wall_groups_.data(), 1, robot_body_, &geom);
  const bool geom_hit = distance >= 0 && geom >= 0;
  // a floor plan's walls: only nearer than what mj_ray found can win (and only in range counts)
  const auto wall = walls_ ? walls_->cast(origin, direction, geom_hit ? distance : config_.max_range) : std::nullopt;
  if (!geom_hit && !wall) return -1.0;
  const double nearest = wall ? wall->distance : distance;
  if (config_.specular_loss) {
    const Vec3 hit = {origin[0] + nearest * direction[0], origin[1] + nearest * direction[1],
                      origin[2] + nearest * direction[2]};
    // surfaces whose normal is unknown (meshes) always echo
    const auto normal = wall ? std::optional<Vec3>(wall->normal) : surface_normal(model_, d, geom, hit);
    if (normal) {
      const double cos_incidence = -((*normal)[0] * direction[0] + (*normal)[1] * direction[1] +
                                     (*normal)[2] * direction[2]);
      if (cos_incidence < min_cos_incidence_) return -1.0;
    }
  }
  return nearest;
}

void SonarArray::cast(const mjData* d, std::span<double> ranges, std::span<SonarCone> cones) const {
  for (std::size_t i = 0; i < sites_.size(); ++i) {
    const mjtNum* origin = d->site_xpos + 3 * sites_[i];
    const mjtNum* frame = d->site_xmat + 9 * sites_[i];

    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& ray : rays_[i]) {
      mjtNum direction[3];
      mju_mulMatVec(direction, frame, ray.data(), 3, 3);
      const double distance = cast_ray(d, origin, direction);
      if (distance >= 0.0 && distance < nearest) nearest = distance;
    }
    if (nearest > config_.max_range) nearest = std::numeric_limits<double>::infinity();
    if (nearest < config_.min_range) nearest = config_.min_range;
    ranges[i] = nearest;

    SonarCone& cone = cones[i];
    for (int k = 0; k < 3; ++k) {
      cone.origin[k] = origin[k];
      cone.direction[k] = frame[3 * k + 2];  // the site's z axis
    }
    cone.half_angle = transducers_[i].cone_half_angle;
  }
}

}  // namespace robots::detail
