// Which quads of an infinite floor's grid the video still draws: every quad a point in view lies
// in, few others; the office floor's grid is the one MuJoCo makes (the pixels are compared in
// render_gl_tests: SceneRenderer.CullingTheFloorChangesNoPixel).
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "floor_culling.hpp"

namespace render::detail {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<double> lines(int count, double step) {
  std::vector<double> grid(count);
  for (int i = 0; i < count; ++i) grid[i] = step * (i - count / 2);
  return grid;
}

// A camera at `eye`, heading `yaw` about z and pitched down by `pitch`, with a vertical field of
// view of 45 degrees, as mjvGLCamera describes one.
CullView camera(double x, double y, double z, double yaw, double pitch, double near = 0.1, double far = 60.0) {
  CullView view;
  mjvGLCamera& c = view.camera;
  c.pos[0] = static_cast<float>(x);
  c.pos[1] = static_cast<float>(y);
  c.pos[2] = static_cast<float>(z);
  const double f[3] = {std::cos(yaw) * std::cos(pitch), std::sin(yaw) * std::cos(pitch), -std::sin(pitch)};
  const double u[3] = {std::cos(yaw) * std::sin(pitch), std::sin(yaw) * std::sin(pitch), std::cos(pitch)};
  for (int k = 0; k < 3; ++k) {
    c.forward[k] = static_cast<float>(f[k]);
    c.up[k] = static_cast<float>(u[k]);
  }
  c.frustum_center = 0.0f;
  c.frustum_top = static_cast<float>(near * std::tan(22.5 * kPi / 180.0));
  c.frustum_bottom = -c.frustum_top;
  c.frustum_near = static_cast<float>(near);
  c.frustum_far = static_cast<float>(far);
  view.aspect = 4.0 / 3.0;
  return view;
}

// Whether world point p (on z = 0) lies inside the view's frustum.
bool in_view(const CullView& view, double px, double py) {
  const mjvGLCamera& c = view.camera;
  const double e[3] = {px - c.pos[0], py - c.pos[1], 0.0 - c.pos[2]};
  const double f[3] = {c.forward[0], c.forward[1], c.forward[2]};
  const double u[3] = {c.up[0], c.up[1], c.up[2]};
  const double s[3] = {f[1] * u[2] - f[2] * u[1], f[2] * u[0] - f[0] * u[2], f[0] * u[1] - f[1] * u[0]};
  const double depth = e[0] * f[0] + e[1] * f[1] + e[2] * f[2];
  const double side = e[0] * s[0] + e[1] * s[1] + e[2] * s[2];
  const double up = e[0] * u[0] + e[1] * u[1] + e[2] * u[2];
  if (depth < c.frustum_near || depth > c.frustum_far) return false;
  const double half_h = c.frustum_top / c.frustum_near * depth;
  const double half_w = view.aspect * half_h;
  return std::abs(side) <= half_w && std::abs(up) <= half_h;
}

const float kOrigin[3] = {0.0f, 0.0f, 0.0f};
const float kIdentity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};

int count(const std::vector<unsigned char>& mask) { return std::accumulate(mask.begin(), mask.end(), 0); }

// Quads (by index) that hold a sample point in view: the ones that must be kept.
std::vector<unsigned char> seen_by_sampling(const std::vector<double>& gx, const std::vector<double>& gy,
                                            const CullView& view) {
  std::vector<unsigned char> seen((gx.size() - 1) * (gy.size() - 1), 0);
  for (std::size_t x = 0; x + 1 < gx.size(); ++x) {
    for (std::size_t y = 0; y + 1 < gy.size(); ++y) {
      for (int i = 0; i <= 8 && !seen[x * (gy.size() - 1) + y]; ++i) {
        for (int j = 0; j <= 8; ++j) {
          const double px = gx[x] + (gx[x + 1] - gx[x]) * i / 8.0;
          const double py = gy[y] + (gy[y + 1] - gy[y]) * j / 8.0;
          if (in_view(view, px, py)) {
            seen[x * (gy.size() - 1) + y] = 1;
            break;
          }
        }
      }
    }
  }
  return seen;
}

TEST(FloorCulling, KeepsEveryQuadAPointInViewLiesIn) {
  const std::vector<double> grid = lines(101, 2.0);  // -100 .. 100 m
  for (const CullView& view : {camera(0.3, -0.2, 2.0, 0.0, 0.5), camera(10.0, 5.0, 1.5, 2.5, 0.2),
                               camera(-4.0, 3.0, 30.0, -1.0, 1.5), camera(0.0, 0.0, 1.0, 0.7, 0.02, 0.1, 200.0)}) {
    const std::vector<unsigned char> kept = visible_quads(grid, grid, kOrigin, kIdentity, {view});
    const std::vector<unsigned char> seen = seen_by_sampling(grid, grid, view);
    ASSERT_EQ(kept.size(), seen.size());
    int missing = 0;
    for (std::size_t q = 0; q < seen.size(); ++q) missing += seen[q] && !kept[q];
    EXPECT_EQ(missing, 0);
    EXPECT_GT(count(seen), 0);
    // and not much more than what is seen: the margin adds a ring of quads at most
    EXPECT_LT(count(kept), 3 * count(seen) + 60);
  }
}

TEST(FloorCulling, LeavesOutTheQuadsBehindTheCameraAndBeyondTheFarPlane) {
  const std::vector<double> grid = lines(101, 2.0);
  const CullView view = camera(0.0, 0.0, 2.0, 0.0, 0.4, 0.1, 20.0);  // looking along +x
  const std::vector<unsigned char> kept = visible_quads(grid, grid, kOrigin, kIdentity, {view});
  const auto quad = [&](double x, double y) {
    const std::size_t ix = static_cast<std::size_t>(std::floor((x - grid.front()) / 2.0));
    const std::size_t iy = static_cast<std::size_t>(std::floor((y - grid.front()) / 2.0));
    return kept[ix * (grid.size() - 1) + iy];
  };
  EXPECT_EQ(quad(8.0, 0.5), 1);    // ahead
  EXPECT_EQ(quad(-10.0, 0.5), 0);  // behind
  EXPECT_EQ(quad(60.0, 0.5), 0);   // beyond the far plane
  EXPECT_EQ(quad(8.0, 40.0), 0);   // far to the side
  EXPECT_LT(count(kept), 200);     // of 10,000
}

TEST(FloorCulling, FollowsThePlanesPoseAndKeepsWhatAnyViewSees) {
  const std::vector<double> grid = lines(101, 2.0);
  const CullView ahead = camera(0.0, 0.0, 2.0, 0.0, 0.4, 0.1, 20.0);
  const CullView behind = camera(0.0, 0.0, 2.0, kPi, 0.4, 0.1, 20.0);
  const auto a = visible_quads(grid, grid, kOrigin, kIdentity, {ahead});
  const auto b = visible_quads(grid, grid, kOrigin, kIdentity, {behind});
  const auto both = visible_quads(grid, grid, kOrigin, kIdentity, {ahead, behind});
  for (std::size_t q = 0; q < both.size(); ++q) EXPECT_EQ(both[q], a[q] | b[q]) << "quad " << q;
  // the same plane moved 40 m along x and turned half a turn: the quads ahead of the camera
  // are now the plane's quads at negative x... as the plane's own coordinates say
  const float moved[3] = {40.0f, 0.0f, 0.0f};
  const float turned[9] = {-1, 0, 0, 0, -1, 0, 0, 0, 1};
  const auto m = visible_quads(grid, grid, moved, turned, {ahead});
  const CullView shifted = camera(40.0, 0.0, 2.0, kPi, 0.4, 0.1, 20.0);  // the same view, in plane coordinates
  const auto expected = visible_quads(grid, grid, kOrigin, kIdentity, {shifted});
  EXPECT_EQ(m, expected);
}

TEST(FloorCulling, TheOfficeFloorsGridReachesPastTheFarPlane) {
  char error[1000] = "";
  mjModel* office = mj_loadXML(CERA_SOURCE_DIR "/models/mjcf/worlds/office.xml", nullptr, error, sizeof error);
  ASSERT_NE(office, nullptr) << error;
  const int floor = mj_name2id(office, mjOBJ_GEOM, "floor");
  ASSERT_GE(floor, 0);
  const double zfar = office->vis.map.zfar * office->stat.extent;
  for (int k = 0; k < 2; ++k) {
    const std::vector<double> grid = infinite_plane_grid(*office, floor, k);
    ASSERT_EQ(grid.size(), static_cast<std::size_t>(mjMAXPLANEGRID + 1));
    EXPECT_LT(grid.front(), -1.05 * zfar);
    EXPECT_GT(grid.back(), 1.05 * zfar);
    for (std::size_t i = 1; i < grid.size(); ++i) EXPECT_GT(grid[i], grid[i - 1]);
  }
  mj_deleteModel(office);
}

}  // namespace
}  // namespace render::detail
