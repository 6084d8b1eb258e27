#pragma once
// The outward surface normal of a geom at a point on its surface (a ray's hit point), for the
// sonar's specular-loss model. mj_ray gives the distance and the geom, not the normal.
#include <array>
#include <optional>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>

namespace robots::detail {

using Vec3 = std::array<double, 3>;

// World-frame unit normal for planes, boxes (the face the point lies on), cylinders (side or
// cap), spheres, capsules and ellipsoids; nothing for other types (meshes, height fields).
std::optional<Vec3> surface_normal(const mjModel* model, const mjData* data, int geom,
                                   const Vec3& point);

// The same for a box given by its frame (world position, rotation matrix) and half sizes.
std::optional<Vec3> box_surface_normal(const mjtNum pos[3], const mjtNum mat[9], const mjtNum size[3],
                                       const Vec3& point);

}  // namespace robots::detail
