#pragma once
// What the video adds to MuJoCo's scene after mjv_updateScene: sonar cones as translucent fans,
// pressed bumper panels lit, and walls that hide the robot from the camera made see-through.
#include <span>
#include <vector>

#include <mujoco/mujoco.h>

#include "render/frame_state.hpp"

namespace render::detail {

// Each cone becomes a fan in the plane of its axis and the horizontal: orange up to the echo,
// with a red bar at the echo, or pale blue up to max_range when there was no echo. Geoms that do
// not fit in the scene are left out.
void add_sonar_fans(mjvScene& scene, std::span<const SonarCone> cones);

// Each pressed panel is drawn over its site, bright yellow, with a beacon above it so that a
// panel the chassis hides from the camera still shows.
void add_bumper_lights(mjvScene& scene, const mjModel& model, const mjData& data,
                       std::span<const int> site_ids, const std::vector<bool>& pressed);

// Marks geoms [first, scene.ngeom) as transparent where they are, with their distance to the eye
// for MuJoCo's back-to-front sorting.
void finish_decorations(mjvScene& scene, int first, const mjtNum eye[3]);

struct AlphaChange {
  int geom = 0;        // index in scene.geoms
  float alpha = 1.0f;  // its alpha before the change
};

// Geoms of `group` whose surface crosses the segment eye -> target become translucent.
std::vector<AlphaChange> see_through_occluders(mjvScene& scene, const mjModel& model, const mjData& data,
                                               int group, const mjtNum eye[3], const mjtNum target[3]);
void restore_alpha(mjvScene& scene, std::span<const AlphaChange> changes);

}  // namespace render::detail
