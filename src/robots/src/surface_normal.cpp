#include "surface_normal.hpp"

#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

namespace robots::detail {
namespace {

// A local-frame normal rotated into the world frame and normalised.
std::optional<Vec3> to_world(const mjtNum mat[9], const mjtNum local[3]) {
  mjtNum world[3];
  mju_mulMatVec(world, mat, local, 3, 3);
  if (mju_normalize3(world) < mjMINVAL) return std::nullopt;
  return Vec3{world[0], world[1], world[2]};
}

// Which face of a box the point lies on: the axis where it is proportionally farthest out.
void box_normal(const mjtNum p[3], const mjtNum* size, mjtNum n[3]) {
  int axis = 0;
  double best = -1.0;
  for (int i = 0; i < 3; ++i) {
    const double reach = std::abs(p[i]) / size[i];
    if (reach > best) {
      best = reach;
      axis = i;
    }
  }
  n[0] = n[1] = n[2] = 0.0;
  n[axis] = p[axis] < 0 ? -1.0 : 1.0;
}

// Side or cap of a cylinder along z: the one the point is nearer to, relative to its size.
void cylinder_normal(const mjtNum p[3], const mjtNum* size, mjtNum n[3]) {
  const double radial = std::hypot(p[0], p[1]);
  const double side_reach = radial / size[0];
  const double cap_reach = std::abs(p[2]) / size[1];
  if (cap_reach > side_reach) {
    n[0] = n[1] = 0.0;
    n[2] = p[2] < 0 ? -1.0 : 1.0;
  } else {
    n[0] = p[0];
    n[1] = p[1];
    n[2] = 0.0;
  }
}

// The point in a frame's coordinates.
void to_local(const mjtNum pos[3], const mjtNum mat[9], const Vec3& point, mjtNum p[3]) {
  const mjtNum dif[3] = {point[0] - pos[0], point[1] - pos[1], point[2] - pos[2]};
  mju_mulMatTVec(p, mat, dif, 3, 3);
}

}  // namespace

std::optional<Vec3> box_surface_normal(const mjtNum pos[3], const mjtNum mat[9], const mjtNum size[3],
                                       const Vec3& point) {
  mjtNum p[3], n[3];
  to_local(pos, mat, point, p);
  box_normal(p, size, n);
  return to_world(mat, n);
}

std::optional<Vec3> surface_normal(const mjModel* m, const mjData* d, int geom, const Vec3& point) {
  const mjtNum* mat = d->geom_xmat + 9 * geom;
  mjtNum p[3];
  to_local(d->geom_xpos + 3 * geom, mat, point, p);
  const mjtNum* size = m->geom_size + 3 * geom;

  mjtNum n[3] = {0.0, 0.0, 0.0};
  switch (m->geom_type[geom]) {
    case mjGEOM_PLANE:
      n[2] = 1.0;
      break;
    case mjGEOM_BOX:
      box_normal(p, size, n);
      break;
    case mjGEOM_CYLINDER:
      cylinder_normal(p, size, n);
      break;
    case mjGEOM_SPHERE:
      mju_copy3(n, p);
      break;
    case mjGEOM_CAPSULE: {
      // nearest point on the axis segment, then radial from it
      const double z = std::clamp(static_cast<double>(p[2]), -static_cast<double>(size[1]),
                                  static_cast<double>(size[1]));
      n[0] = p[0];
      n[1] = p[1];
      n[2] = p[2] - z;
      break;
    }
    case mjGEOM_ELLIPSOID:
      // gradient of sum (p_i / s_i)^2
      for (int i = 0; i < 3; ++i) n[i] = p[i] / (size[i] * size[i]);
      break;
    default:
      return std::nullopt;
  }
  return to_world(mat, n);
}

}  // namespace robots::detail
