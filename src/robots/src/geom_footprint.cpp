#include "geom_footprint.hpp"

#include <algorithm>
#include <cmath>

#include <mujoco/mujoco.h>

#include "robot_model.hpp"

namespace robots::detail {
namespace {

using Point = std::array<double, 2>;

double cross(const Point& o, const Point& a, const Point& b) {
  return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
}

// Andrew's monotone chain; counter-clockwise, no repeated points.
std::vector<Point> convex_hull(std::vector<Point> points) {
  std::sort(points.begin(), points.end());
  points.erase(std::unique(points.begin(), points.end()), points.end());
  if (points.size() < 3) return points;
  std::vector<Point> hull(2 * points.size());
  std::size_t k = 0;
  for (const Point& p : points) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 0) --k;
    hull[k++] = p;
  }
  for (std::size_t i = points.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && cross(hull[k - 2], hull[k - 1], points[i]) <= 0) --k;
    hull[k++] = points[i];
  }
  hull.resize(k - 1);
  return hull;
}

// The geom's local half-extents as a box.
std::array<double, 3> box_half_extents(const mjModel* m, int g) {
  const mjtNum* s = m->geom_size + 3 * g;
  switch (m->geom_type[g]) {
    case mjGEOM_BOX:
    case mjGEOM_ELLIPSOID: return {s[0], s[1], s[2]};
    case mjGEOM_CYLINDER: return {s[0], s[0], s[1]};
    case mjGEOM_CAPSULE: return {s[0], s[0], s[1] + s[0]};
    case mjGEOM_SPHERE: return {s[0], s[0], s[0]};
    default: return {m->geom_rbound[g], m->geom_rbound[g], m->geom_rbound[g]};
  }
}

bool round_and_upright(const mjModel* m, const mjData* d, int g) {
  const int type = m->geom_type[g];
  if (type == mjGEOM_SPHERE) return true;
  if (type != mjGEOM_CYLINDER && type != mjGEOM_CAPSULE) return false;
  return std::abs(d->geom_xmat[9 * g + 8]) > 1.0 - 1e-9;  // local z along world z
}

Footprint footprint_of(const mjModel* m, const mjData* d, int g) {
  Footprint f;
  f.geom = g;
  const mjtNum* pos = d->geom_xpos + 3 * g;
  const mjtNum* mat = d->geom_xmat + 9 * g;
  const int type = m->geom_type[g];

  if (type == mjGEOM_MESH || type == mjGEOM_HFIELD) {
    // by the bounding sphere
    f.circle = true;
    f.radius = m->geom_rbound[g];
    f.cx = pos[0];
    f.cy = pos[1];
    f.zmin = pos[2] - f.radius;
    f.zmax = pos[2] + f.radius;
  } else if (round_and_upright(m, d, g)) {
    const auto half = box_half_extents(m, g);
    f.circle = true;
    f.radius = m->geom_size[3 * g];
    f.cx = pos[0];
    f.cy = pos[1];
    f.zmin = pos[2] - half[2];
    f.zmax = pos[2] + half[2];
  } else {
    const auto half = box_half_extents(m, g);
    std::vector<Point> corners;
    f.zmin = INFINITY;
    f.zmax = -INFINITY;
    for (int c = 0; c < 8; ++c) {
      const mjtNum local[3] = {(c & 1 ? 1 : -1) * half[0], (c & 2 ? 1 : -1) * half[1],
                               (c & 4 ? 1 : -1) * half[2]};
      mjtNum world[3];
      mju_mulMatVec(world, mat, local, 3, 3);
      mju_addTo3(world, pos);
      corners.push_back({world[0], world[1]});
      f.zmin = std::min(f.zmin, static_cast<double>(world[2]));
      f.zmax = std::max(f.zmax, static_cast<double>(world[2]));
    }
    f.polygon = convex_hull(std::move(corners));
  }

  if (f.circle) {
    f.xmin = f.cx - f.radius;
    f.xmax = f.cx + f.radius;
    f.ymin = f.cy - f.radius;
    f.ymax = f.cy + f.radius;
  } else {
    f.xmin = f.ymin = INFINITY;
    f.xmax = f.ymax = -INFINITY;
    for (const Point& p : f.polygon) {
      f.xmin = std::min(f.xmin, p[0]);
      f.xmax = std::max(f.xmax, p[0]);
      f.ymin = std::min(f.ymin, p[1]);
      f.ymax = std::max(f.ymax, p[1]);
    }
  }
  return f;
}

// Projections of the polygon and the rectangle on an axis overlap by a positive length.
bool overlap_on_axis(const std::vector<Point>& polygon, const std::array<Point, 4>& rect,
                     double ax, double ay) {
  constexpr double eps = 1e-9;
  double pmin = INFINITY, pmax = -INFINITY, rmin = INFINITY, rmax = -INFINITY;
  for (const Point& p : polygon) {
    const double t = p[0] * ax + p[1] * ay;
    pmin = std::min(pmin, t);
    pmax = std::max(pmax, t);
  }
  for (const Point& p : rect) {
    const double t = p[0] * ax + p[1] * ay;
    rmin = std::min(rmin, t);
    rmax = std::max(rmax, t);
  }
  return std::min(pmax, rmax) - std::max(pmin, rmin) > eps;
}

}  // namespace

std::vector<Footprint> wall_footprints(const mjModel* m, const mjData* d, double zlow, double zhigh) {
  std::vector<Footprint> footprints;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_group[g] != wall_group || m->geom_type[g] == mjGEOM_PLANE) continue;
    Footprint f = footprint_of(m, d, g);
    if (f.zmax < zlow || f.zmin > zhigh) continue;
    if (!f.circle && f.polygon.size() < 3) continue;  // seen edge-on: no area
    footprints.push_back(std::move(f));
  }
  return footprints;
}

bool overlaps_rectangle(const Footprint& f, double x0, double y0, double x1, double y1) {
  constexpr double eps = 1e-9;
  if (f.xmax <= x0 + eps || f.xmin >= x1 - eps || f.ymax <= y0 + eps || f.ymin >= y1 - eps) {
    return false;
  }
  if (f.circle) {
    const double nx = std::clamp(f.cx, x0, x1);
    const double ny = std::clamp(f.cy, y0, y1);
    return std::hypot(f.cx - nx, f.cy - ny) < f.radius - eps;
  }
  // separating axes: the rectangle's (x, y, already tested above) and the polygon's edge normals
  const std::array<Point, 4> rect = {Point{x0, y0}, Point{x1, y0}, Point{x1, y1}, Point{x0, y1}};
  for (std::size_t i = 0; i < f.polygon.size(); ++i) {
    const Point& a = f.polygon[i];
    const Point& b = f.polygon[(i + 1) % f.polygon.size()];
    if (!overlap_on_axis(f.polygon, rect, b[1] - a[1], a[0] - b[0])) return false;
  }
  return true;
}

double distance_to(const Footprint& f, double x, double y) {
  if (f.circle) return std::max(0.0, std::hypot(x - f.cx, y - f.cy) - f.radius);
  bool inside = true;
  double nearest = INFINITY;
  for (std::size_t i = 0; i < f.polygon.size(); ++i) {
    const Point& a = f.polygon[i];
    const Point& b = f.polygon[(i + 1) % f.polygon.size()];
    if (cross(a, b, {x, y}) < 0) inside = false;
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double t = std::clamp(((x - a[0]) * ex + (y - a[1]) * ey) / (ex * ex + ey * ey), 0.0, 1.0);
    nearest = std::min(nearest, std::hypot(x - (a[0] + t * ex), y - (a[1] + t * ey)));
  }
  return inside ? 0.0 : nearest;
}

}  // namespace robots::detail
