#include "scene_decorations.hpp"

#include <algorithm>
#include <cmath>

namespace render::detail {
namespace {

constexpr int kFanSlices = 5;      // across the aperture
constexpr int kFanRings = 4;       // along the axis
constexpr mjtNum kFanHalfThickness = 0.002;
constexpr float kEchoFan[4] = {1.0f, 0.55f, 0.1f, 0.22f};
constexpr float kEchoBar[4] = {1.0f, 0.12f, 0.08f, 0.95f};
constexpr float kSilentFan[4] = {0.3f, 0.7f, 1.0f, 0.10f};
constexpr float kPressedPanel[4] = {1.0f, 0.85f, 0.1f, 1.0f};
constexpr mjtNum kBeaconHeight = 0.28;  // above the panel's site
constexpr mjtNum kBeaconRadius = 0.035;
constexpr float kOccluderAlpha = 0.15f;

struct V3 {
  mjtNum x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(mjtNum s, V3 a) { return {s * a.x, s * a.y, s * a.z}; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
mjtNum norm(V3 a) { return std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z); }
V3 unit(V3 a) { return (1.0 / norm(a)) * a; }

// MuJoCo's row-major rotation whose columns are the given axes.
void rotation_from_axes(V3 x, V3 y, V3 z, mjtNum mat[9]) {
  const mjtNum m[9] = {x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z};
  std::copy(m, m + 9, mat);
}

mjvGeom* add_geom(mjvScene& scene, int type, const mjtNum size[3], const mjtNum pos[3],
                  const mjtNum mat[9], const float rgba[4], float emission) {
  if (scene.ngeom >= scene.maxgeom) return nullptr;
  mjvGeom* geom = scene.geoms + scene.ngeom++;
  mjv_initGeom(geom, type, size, pos, mat, rgba);
  geom->emission = emission;
  geom->specular = 0.0f;
  return geom;
}

void add_box(mjvScene& scene, V3 centre, V3 x, V3 y, V3 z, const mjtNum half[3], const float rgba[4]) {
  mjtNum mat[9];
  rotation_from_axes(x, y, z, mat);
  const mjtNum pos[3] = {centre.x, centre.y, centre.z};
  add_geom(scene, mjGEOM_BOX, half, pos, mat, rgba, 0.6f);
}

void add_fan(mjvScene& scene, const SonarCone& cone) {
  const V3 origin{cone.origin.x, cone.origin.y, cone.origin.z};
  const V3 axis = unit({cone.direction.x, cone.direction.y, cone.direction.z});
  // the fan lies in the plane of the axis and the horizontal direction across it
  V3 across = cross({0.0, 0.0, 1.0}, axis);
  if (norm(across) < 1e-6) across = cross({1.0, 0.0, 0.0}, axis);  // a vertical cone
  across = unit(across);
  const V3 normal = cross(axis, across);

  const bool echo = std::isfinite(cone.range) && cone.range <= cone.max_range;
  const mjtNum length = echo ? cone.range : cone.max_range;
  const mjtNum slice = 2.0 * cone.half_angle / kFanSlices;
  for (int j = 0; j < kFanSlices; ++j) {
    const mjtNum angle = -cone.half_angle + (j + 0.5) * slice;
    const V3 radial = std::cos(angle) * axis + std::sin(angle) * across;
    const V3 lateral = (-std::sin(angle)) * axis + std::cos(angle) * across;
    for (int i = 0; i < kFanRings; ++i) {
      const mjtNum r = (i + 0.5) * length / kFanRings;
      const mjtNum half[3] = {0.5 * length / kFanRings, std::max(r * std::tan(0.5 * slice), 0.004),
                              kFanHalfThickness};
      add_box(scene, origin + r * radial, radial, lateral, normal, half, echo ? kEchoFan : kSilentFan);
    }
  }
  if (echo) {
    const mjtNum half[3] = {0.012, std::max(cone.range * std::tan(cone.half_angle), 0.01), 0.004};
    add_box(scene, origin + cone.range * axis, axis, across, normal, half, kEchoBar);
  }
}

}  // namespace

void add_sonar_fans(mjvScene& scene, std::span<const SonarCone> cones) {
  for (const SonarCone& cone : cones) add_fan(scene, cone);
}

void add_bumper_lights(mjvScene& scene, const mjModel& model, const mjData& data,
                       std::span<const int> site_ids, const std::vector<bool>& pressed) {
  const std::size_t n = std::min(pressed.size(), site_ids.size());
  for (std::size_t i = 0; i < n; ++i) {
    if (!pressed[i]) continue;
    const int site = site_ids[i];
    const mjtNum* pos = data.site_xpos + 3 * site;
    // slightly larger than the site, so the lit panel covers the panel geom it encloses
    mjtNum size[3];
    for (int k = 0; k < 3; ++k) size[k] = model.site_size[3 * site + k] * 1.15 + 0.004;
    add_geom(scene, model.site_type[site], size, pos, data.site_xmat + 9 * site, kPressedPanel, 1.0f);

    const mjtNum beacon_pos[3] = {pos[0], pos[1], pos[2] + kBeaconHeight};
    const mjtNum beacon_size[3] = {kBeaconRadius, kBeaconRadius, kBeaconRadius};
    const mjtNum identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    add_geom(scene, mjGEOM_SPHERE, beacon_size, beacon_pos, identity, kPressedPanel, 1.0f);
  }
}

void finish_decorations(mjvScene& scene, int first, const mjtNum eye[3]) {
  for (int i = first; i < scene.ngeom; ++i) {
    mjvGeom& geom = scene.geoms[i];
    geom.transparent = geom.rgba[3] < 1.0f;
    const float dx = geom.pos[0] - static_cast<float>(eye[0]);
    const float dy = geom.pos[1] - static_cast<float>(eye[1]);
    const float dz = geom.pos[2] - static_cast<float>(eye[2]);
    geom.camdist = std::sqrt(dx * dx + dy * dy + dz * dz);
  }
}

std::vector<AlphaChange> see_through_occluders(mjvScene& scene, const mjModel& model, const mjData& data,
                                               int group, const mjtNum eye[3], const mjtNum target[3]) {
  std::vector<AlphaChange> changes;
  mjtNum ray[3] = {target[0] - eye[0], target[1] - eye[1], target[2] - eye[2]};
  const mjtNum length = mju_normalize3(ray);
  if (length <= 0.0) return changes;
  for (int i = 0; i < scene.ngeom; ++i) {
    mjvGeom& geom = scene.geoms[i];
    if (geom.objtype != mjOBJ_GEOM || geom.objid < 0) continue;
    const int id = geom.objid;
    const int type = model.geom_type[id];
    if (model.geom_group[id] != group || type == mjGEOM_PLANE || type == mjGEOM_HFIELD || type == mjGEOM_MESH) {
      continue;
    }
    const mjtNum hit = mju_rayGeom(data.geom_xpos + 3 * id, data.geom_xmat + 9 * id, model.geom_size + 3 * id,
                                   eye, ray, type);
    if (hit >= 0.0 && hit < length) {
      changes.push_back({i, geom.rgba[3]});
      geom.rgba[3] = std::min(geom.rgba[3], kOccluderAlpha);
      geom.transparent = 1;
    }
  }
  return changes;
}

void restore_alpha(mjvScene& scene, std::span<const AlphaChange> changes) {
  for (const AlphaChange& change : changes) {
    scene.geoms[change.geom].rgba[3] = change.alpha;
    scene.geoms[change.geom].transparent = change.alpha < 1.0f;
  }
}

}  // namespace render::detail
