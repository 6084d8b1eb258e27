#pragma once
// Ground truth for metrics (never for the agent): the floor area a coverage metric counts.
// The world's wall and obstacle geoms (group 1) that reach into the robot's height are
// rasterized into a grid aligned with the world axes; the free cells reachable from the start
// (4-connected) are the area an explorer can be asked to cover. Works for any world.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <mujoco/mjdata.h>
#include <mujoco/mjmodel.h>

#include "robots/pose.hpp"

namespace robots {

struct GroundTruthGrid {
  enum class Cell : std::uint8_t { occupied, free, reachable };

  double origin_x = 0.0;       // world position of cell (0, 0)'s lower-left corner,
  double origin_y = 0.0;       // a multiple of cell_size
  double cell_size = 0.1;
  int width = 0;               // cells along x
  int height = 0;              // cells along y
  std::vector<Cell> cells;     // row-major: index = iy * width + ix
  std::size_t reachable_count = 0;

  Cell at(int ix, int iy) const { return cells[static_cast<std::size_t>(iy) * width + ix]; }
  // The cell holding (x, y), or nothing outside the grid.
  std::optional<std::pair<int, int>> cell_of(double x, double y) const;
  bool reachable(double x, double y) const;
  double reachable_area() const { return static_cast<double>(reachable_count) * cell_size * cell_size; }
};

// Occupied: a cell overlapping (with positive area) the footprint of a group-1 geom whose
// vertical extent meets [0.02, 0.25] m (parked obstacles under the floor do not count).
// The grid spans those footprints plus one cell. If the start cell is occupied nothing is
// reachable. Positions come from `data` (call mj_kinematics or step it first).
GroundTruthGrid ground_truth_grid(const mjModel* model, const mjData* data, Pose2D start,
                                  double cell_size = 0.1);

}  // namespace robots
