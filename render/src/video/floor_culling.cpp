#include "floor_culling.hpp"

#include <GL/gl.h>

#include <algorithm>
#include <cmath>

namespace render::detail {
namespace culling {  // named: this file shares a unity translation unit with scene_decorations.cpp

// How far outside a frustum plane all four corners of a quad must lie for it to be left out.
// The quads are about 60 m wide; a metre keeps every quad that float rounding could bring in.
constexpr double kMarginM = 1.0;

struct Vec {
  double x, y, z;
};
Vec operator-(Vec a, Vec b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec operator+(Vec a, Vec b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec operator*(double s, Vec a) { return {s * a.x, s * a.y, s * a.z}; }
double dot(Vec a, Vec b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec cross(Vec a, Vec b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
Vec unit(Vec a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0.0 ? (1.0 / n) * a : a;
}
Vec vec(const float v[3]) { return {v[0], v[1], v[2]}; }

// A frustum plane as a signed distance (positive inside) that is affine in the plane's own
// coordinates (u, v): a * u + b * v + c.
struct Affine {
  double a, b, c;
};

// A view's frustum as glFrustum makes it in mjr_render (half width from the viewport's aspect),
// with left and right, bottom and top taken symmetric (which only keeps more): at depth z along
// `forward` it spans |x| <= w z / n along `side` and |y| <= h z / n along `up`, n <= z <= f.
struct Frustum {
  Vec eye, forward, side, up;
  double n, f, w, h;
};

Frustum frustum_of(const CullView& view) {
  const mjvGLCamera& cam = view.camera;
  Frustum fr;
  fr.eye = vec(cam.pos);
  fr.forward = unit(vec(cam.forward));
  fr.side = unit(cross(fr.forward, vec(cam.up)));
  fr.up = unit(cross(fr.side, fr.forward));
  fr.n = cam.frustum_near;
  fr.f = cam.frustum_far;
  fr.w = std::abs(cam.frustum_center) + 0.5 * view.aspect * (cam.frustum_top - cam.frustum_bottom);
  fr.h = std::max(std::abs(cam.frustum_bottom), std::abs(cam.frustum_top));
  return fr;
}

// The six planes of the frustum, for points pos + u * col0 + v * col1.
void frustum_planes(const Frustum& fr, Vec pos, Vec col0, Vec col1, std::vector<Affine>& out) {
  const auto& [eye, forward, side, up, n, f, w, h] = fr;
  // inward normals in world coordinates and offsets, for dot(normal, p - eye) + offset
  const struct {
    Vec normal;
    double offset;
  } planes[6] = {
      {forward, -n},                           // depth >= near
      {-1.0 * forward, f},                     // depth <= far
      {(w / n) * forward + side, 0.0},         // x >= -w z / n
      {(w / n) * forward - 1.0 * side, 0.0},   // x <= w z / n
      {(h / n) * forward + up, 0.0},           // y >= -h z / n
      {(h / n) * forward - 1.0 * up, 0.0},     // y <= h z / n
  };
  for (const auto& p : planes) {
    const double length = std::sqrt(dot(p.normal, p.normal));
    const Vec normal = (1.0 / length) * p.normal;
    out.push_back({dot(normal, col0), dot(normal, col1), dot(normal, pos - eye) + p.offset / length});
  }
}

// The bounding box, in the plane's coordinates (u, v), of where the frustum meets the
// plane w = 0 of the frame (origin; col0, col1, col2); empty when it does not.
struct Box {
  double u0 = 1.0, u1 = -1.0, v0 = 1.0, v1 = -1.0;
  bool empty() const { return u0 > u1; }
  void add(double u, double v) {
    if (empty()) {
      u0 = u1 = u;
      v0 = v1 = v;
      return;
    }
    u0 = std::min(u0, u);
    u1 = std::max(u1, u);
    v0 = std::min(v0, v);
    v1 = std::max(v1, v);
  }
};

Box footprint(const Frustum& fr, Vec origin, Vec col0, Vec col1, Vec col2) {
  const auto& [eye, forward, side, up, n, f, w, h] = fr;
  // corners: [near, far] x [-side, +side] x [-up, +up], in the plane's coordinates
  Vec corner[8];
  for (int i = 0; i < 8; ++i) {
    const double d = (i & 4) ? f : n;
    const double sx = (i & 1) ? 1.0 : -1.0, sy = (i & 2) ? 1.0 : -1.0;
    const Vec p = eye + d * forward + (sx * w * d / n) * side + (sy * h * d / n) * up - origin;
    corner[i] = {dot(p, col0), dot(p, col1), dot(p, col2)};
  }
  Box box;
  for (int i = 0; i < 8; ++i) {
    for (int bit = 1; bit < 8; bit <<= 1) {  // the 12 edges: corners that differ in one bit
      const int j = i | bit;
      if (j == i) continue;
      const Vec a = corner[i], b = corner[j];
      if ((a.z > 0.0 && b.z > 0.0) || (a.z < 0.0 && b.z < 0.0)) continue;
      const double t = a.z == b.z ? 0.0 : a.z / (a.z - b.z);
      box.add(a.x + t * (b.x - a.x), a.y + t * (b.y - a.y));
      if (a.z == b.z) box.add(b.x, b.y);
    }
  }
  return box;
}

}  // namespace culling

using culling::Affine;
using culling::Box;
using culling::footprint;
using culling::Vec;
using culling::frustum_planes;
using culling::kMarginM;
using culling::vec;

std::vector<double> infinite_plane_grid(const mjModel& model, int geom, int k) {
  // as makePlane (MuJoCo 2.2.2, render_context.c) computes an infinite dimension's grid
  const mjtNum zfar = model.vis.map.zfar * model.stat.extent;
  mjtNum step;
  const int mat = model.geom_matid[geom];
  if (mat >= 0 && model.mat_texrepeat[2 * mat + k] > 0) {
    step = 2 / model.mat_texrepeat[2 * mat + k];
  } else {
    step = 2.1 * zfar / (mjMAXPLANEGRID - 2);
  }
  const double d = (2.1 * zfar + 2 * step) / mjMAXPLANEGRID;
  std::vector<double> grid(mjMAXPLANEGRID + 1);
  for (int x = 0; x <= mjMAXPLANEGRID; ++x) grid[x] = d * x - d * (mjMAXPLANEGRID / 2);
  return grid;
}

std::vector<unsigned char> visible_quads(const std::vector<double>& grid_x, const std::vector<double>& grid_y,
                                         const float pos[3], const float mat[9],
                                         const std::vector<CullView>& views) {
  const std::size_t nx = grid_x.size(), ny = grid_y.size();
  std::vector<unsigned char> visible(nx > 1 && ny > 1 ? (nx - 1) * (ny - 1) : 0, 0);
  if (visible.empty()) return visible;
  // renderGeom: glTranslatef(pos), glMultMatrixf(mat transposed): world = pos + mat * (u, v, w)
  const Vec origin = vec(pos);
  const Vec col0{mat[0], mat[3], mat[6]};
  const Vec col1{mat[1], mat[4], mat[7]};
  const Vec col2{mat[2], mat[5], mat[8]};
  std::vector<Affine> planes;
  for (const CullView& view : views) {
    // The frustum meets the plane (w = 0) in a convex polygon whose corners lie on the
    // frustum's edges: their bounding box, widened by the margin, bounds the quads to test.
    const culling::Frustum frustum = culling::frustum_of(view);
    const Box box = footprint(frustum, origin, col0, col1, col2);
    if (box.empty()) continue;
    const auto first = [](const std::vector<double>& grid, double lo) {
      const auto it = std::upper_bound(grid.begin(), grid.end(), lo);
      return it == grid.begin() ? std::size_t{0} : static_cast<std::size_t>(it - grid.begin() - 1);
    };
    const auto last = [](const std::vector<double>& grid, double hi) {  // one past the last quad
      const auto it = std::lower_bound(grid.begin(), grid.end(), hi);
      return std::min(static_cast<std::size_t>(it - grid.begin()), grid.size() - 1);
    };
    const std::size_t x0 = first(grid_x, box.u0 - kMarginM), x1 = last(grid_x, box.u1 + kMarginM);
    const std::size_t y0 = first(grid_y, box.v0 - kMarginM), y1 = last(grid_y, box.v1 + kMarginM);
    if (x0 >= x1 || y0 >= y1) continue;
    planes.clear();
    frustum_planes(frustum, origin, col0, col1, planes);
    // outcode of a grid vertex: bit p set when it lies beyond plane p by more than the margin
    const auto outcode = [&](std::size_t x, std::size_t y) {
      unsigned code = 0;
      for (std::size_t p = 0; p < planes.size(); ++p) {
        if (planes[p].a * grid_x[x] + planes[p].b * grid_y[y] + planes[p].c + kMarginM < 0.0) code |= 1u << p;
      }
      return code;
    };
    for (std::size_t x = x0; x < x1; ++x) {
      for (std::size_t y = y0; y < y1; ++y) {
        const unsigned all = outcode(x, y) & outcode(x + 1, y) & outcode(x + 1, y + 1) & outcode(x, y + 1);
        if (all == 0) visible[x * (ny - 1) + y] = 1;
      }
    }
  }
  return visible;
}

FloorCulling::FloorCulling(const mjModel& model) {
  for (int g = 0; g < model.ngeom; ++g) {
    if (model.geom_type[g] != mjGEOM_PLANE) continue;
    Plane plane;
    plane.infinite = model.geom_size[3 * g] <= 0 && model.geom_size[3 * g + 1] <= 0;
    if (plane.infinite) {
      plane.grid_x = infinite_plane_grid(model, g, 0);
      plane.grid_y = infinite_plane_grid(model, g, 1);
    }
    planes_.push_back(std::move(plane));
  }
}

void FloorCulling::prepare(const mjvScene& scene, const mjrContext& con, const std::vector<CullView>& views) {
  quads_listed_ = 0;
  for (int i = 0; i < scene.ngeom; ++i) {
    const mjvGeom& geom = scene.geoms[i];
    if (geom.type != mjGEOM_PLANE || geom.dataid < 0 || geom.dataid >= static_cast<int>(planes_.size())) continue;
    Plane& plane = planes_[geom.dataid];
    if (!plane.infinite) continue;
    std::vector<unsigned char> visible = visible_quads(plane.grid_x, plane.grid_y, geom.pos, geom.mat, views);
    quads_listed_ += static_cast<std::size_t>(std::count(visible.begin(), visible.end(), 1));
    if (visible == plane.listed) continue;
    // makePlane's list, with the quads nobody sees left out
    const std::size_t ny = plane.grid_y.size();
    glNewList(con.basePlane + geom.dataid + 1, GL_COMPILE);
    glBegin(GL_QUADS);
    glNormal3d(0, 0, 1);
    for (std::size_t x = 0; x + 1 < plane.grid_x.size(); ++x) {
      for (std::size_t y = 0; y + 1 < ny; ++y) {
        if (!visible[x * (ny - 1) + y]) continue;
        glVertex3d(plane.grid_x[x + 0], plane.grid_y[y + 0], 0);
        glVertex3d(plane.grid_x[x + 1], plane.grid_y[y + 0], 0);
        glVertex3d(plane.grid_x[x + 1], plane.grid_y[y + 1], 0);
        glVertex3d(plane.grid_x[x + 0], plane.grid_y[y + 1], 0);
      }
    }
    glEnd();
    glEndList();
    plane.listed = std::move(visible);
    ++rebuilds_;
  }
}

}  // namespace render::detail
