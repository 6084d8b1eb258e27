#pragma once
// MuJoCo 2.2.2 draws an infinite plane (every world's floor) from one display list of
// mjMAXPLANEGRID x mjMAXPLANEGRID = 40,000 quads spanning 2.1 x zfar (mjr_makeContext's
// makePlane; zfar is 50 x the model's extent, about 5.7 km for the office world, whose parked
// obstacles widen the extent), and llvmpipe transforms, lights and clips all 160,000 vertices
// every frame, although a few thousand quads at most lie in the camera's view: a third of the
// render thread's CPU time per office frame.
//
// FloorCulling rebuilds those display lists (MuJoCo's own list names) before mjr_render with
// only the quads that may touch the view frustum: the same vertices (the grid computed as
// makePlane computes it, passed as the same glVertex3d values), in the same order, so the
// pixels do not change; a quad is left out only when all four corners lie more than
// kMarginM outside one plane of the frustum. A list is rebuilt only when its set of quads
// changed. Planes of finite size are left as MuJoCo made them.
//
// Only valid where the floor is drawn from the camera alone: with shadows (the floor is drawn
// into the light's shadow map) or reflections, the renderer does not use it.
#include <cstddef>
#include <vector>

#include <mujoco/mujoco.h>

namespace render::detail {

// A camera MuJoCo draws a scene from, and the aspect (width / height) of its viewport.
struct CullView {
  mjvGLCamera camera;
  double aspect = 1.0;
};

// The quads of one infinite plane's grid that may be seen from any of `views`, as a mask
// indexed x * (n - 1) + y over the grid lines `grid_x`, `grid_y` (each of n lines), for a plane
// drawn at `pos` with the row-major rotation `mat` (as MuJoCo's renderGeom draws it). Exposed
// for tests.
std::vector<unsigned char> visible_quads(const std::vector<double>& grid_x, const std::vector<double>& grid_y,
                                         const float pos[3], const float mat[9],
                                         const std::vector<CullView>& views);

// The grid lines of an infinite dimension k (0: x, 1: y) of plane geom `geom`, as makePlane
// computes them: mjMAXPLANEGRID + 1 values.
std::vector<double> infinite_plane_grid(const mjModel& model, int geom, int k);

class FloorCulling {
 public:
  explicit FloorCulling(const mjModel& model);

  // Rebuilds the display list of each infinite plane in `scene` (MuJoCo's context `con`
  // current on this thread) to the quads seen from `views`. Call after mjv_updateScene and
  // before mjr_render.
  void prepare(const mjvScene& scene, const mjrContext& con, const std::vector<CullView>& views);

  std::size_t quads_listed() const { return quads_listed_; }  // over all planes, last prepare()
  std::size_t rebuilds() const { return rebuilds_; }          // display lists compiled so far

 private:
  struct Plane {
    bool infinite = false;  // both dimensions; only these are culled
    std::vector<double> grid_x, grid_y;
    std::vector<unsigned char> listed;  // the quads its list holds now (empty: MuJoCo's own list)
  };
  std::vector<Plane> planes_;  // by plane index (mjvGeom::dataid)
  std::size_t quads_listed_ = 0;
  std::size_t rebuilds_ = 0;
};

}  // namespace render::detail
