#pragma once
// A floor plan's wall boxes outside MuJoCo's stepped model, in a uniform grid over the floor,
// so that what the robot does near one wall costs the same in any building:
// - near(): the walls within reach of the robot, which WallPool puts into the physics model;
// - cast(): a sonar ray's nearest wall, visiting only the grid cells along the ray.
// Immutable once built; shared by every Simulation of a World.
#include <array>
#include <cstddef>
#include <optional>
#include <vector>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>

namespace robots::detail {

// An upright box: its frame, size and contact settings as the world's full model has them.
struct StaticWall {
  int geom = -1;                       // in the full model
  std::array<mjtNum, 3> pos{};         // world frame
  std::array<mjtNum, 4> quat{};
  std::array<mjtNum, 9> mat{};
  std::array<mjtNum, 3> size{};
  double xmin = 0.0, xmax = 0.0, ymin = 0.0, ymax = 0.0;  // footprint's bounding box
};

struct WallHit {
  double distance = 0.0;
  std::size_t wall = 0;
  std::array<double, 3> normal{};      // outward, world frame, of the face the ray meets
};

class StaticWalls {
 public:
  // The box geoms of `body` (static, at the world's origin) at `data`'s kinematics.
  StaticWalls() = default;
  StaticWalls(const mjModel* model, const mjData* data, int body, double cell_size = 1.0);
  // Geoms [first, first + geoms), static: boxes by their footprint, other shapes (an MJCF
  // world's furniture) by their bounding sphere; each grown by its contact margin. cast() is
  // for walls that are all boxes.
  StaticWalls(const mjModel* model, const mjData* data, int first, int geoms, double cell_size);

  std::size_t size() const { return walls_.size(); }
  const StaticWall& operator[](std::size_t i) const { return walls_[i]; }

  // Replaces `out` with the walls whose footprint's bounding box comes within `radius` of
  // (x, y), in index order.
  void near(double x, double y, double radius, std::vector<std::size_t>& out) const;
  // At least as many as near() returns for any point.
  std::size_t most_near(double radius) const;

  // The nearest wall the ray from `origin` along the unit vector `direction` meets within
  // `max_distance`.
  std::optional<WallHit> cast(const mjtNum origin[3], const mjtNum direction[3], double max_distance) const;

 private:
  // Walls listed in the cells overlapping [x0, x1] x [y0, y1], appended (with repeats).
  void gather(double x0, double y0, double x1, double y1, std::vector<std::size_t>& out) const;
  int cell_x(double x) const;
  int cell_y(double y) const;

  std::vector<StaticWall> walls_;
  double cell_ = 1.0;
  double x0_ = 0.0, y0_ = 0.0;        // the grid's lower-left corner
  int nx_ = 0, ny_ = 0;
  std::vector<std::size_t> cell_start_;  // nx * ny + 1 offsets into cell_walls_
  std::vector<std::size_t> cell_walls_;
};

}  // namespace robots::detail
