#pragma once
// Straight lines on the grid: the cells a segment passes through (Amanatides-Woo traversal),
// shared by the novelty detector's scans and the planners' line-of-sight checks.
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include "cera/occupancy_grid.hpp"

namespace cera::mission {

// Visits, in order from `a`, every cell the segment a-b passes through, for as long as
// visit(cell) returns true. Where the segment crosses a cell corner exactly, both cells beside
// the corner are visited too (a line never slips between two diagonal neighbours). The walk
// stops at the grid's edge. Returns true if the whole segment was walked inside the grid.
template <class Visit>
bool walk_cells(const OccupancyGrid& grid, const Vec2& a, const Vec2& b, Visit&& visit) {
  const double res = grid.resolution();
  const double ax = (a.x() - grid.origin().x()) / res, ay = (a.y() - grid.origin().y()) / res;
  const double dx = (b.x() - a.x()) / res, dy = (b.y() - a.y()) / res;
  if (!std::isfinite(ax) || !std::isfinite(ay) || !std::isfinite(dx) || !std::isfinite(dy)) return false;
  GridCell cell{static_cast<int>(std::floor(ax)), static_cast<int>(std::floor(ay))};
  if (!grid.contains(cell)) return false;
  const GridCell last{static_cast<int>(std::floor(ax + dx)), static_cast<int>(std::floor(ay + dy))};

  const int step_x = dx > 0 ? 1 : (dx < 0 ? -1 : 0);
  const int step_y = dy > 0 ? 1 : (dy < 0 ? -1 : 0);
  // Segment parameter t in [0, 1] at which the walk crosses the next vertical/horizontal line.
  double next_x = step_x ? ((cell.ix + (step_x > 0 ? 1 : 0)) - ax) / dx : kInf;
  double next_y = step_y ? ((cell.iy + (step_y > 0 ? 1 : 0)) - ay) / dy : kInf;
  const double delta_x = step_x ? std::abs(1.0 / dx) : kInf;
  const double delta_y = step_y ? std::abs(1.0 / dy) : kInf;
  constexpr double kCornerEps = 1e-9;

  if (!visit(cell)) return false;
  while (!(cell == last)) {
    const double t = std::min(next_x, next_y);
    if (t > 1.0) break;
    if (std::abs(next_x - next_y) < kCornerEps) {
      // Through a corner: the two side cells, then the diagonal one.
      for (GridCell side : {GridCell{cell.ix + step_x, cell.iy}, GridCell{cell.ix, cell.iy + step_y}}) {
        if (!grid.contains(side)) return false;
        if (!visit(side)) return false;
      }
      cell.ix += step_x;
      cell.iy += step_y;
      next_x += delta_x;
      next_y += delta_y;
    } else if (next_x < next_y) {
      cell.ix += step_x;
      next_x += delta_x;
    } else {
      cell.iy += step_y;
      next_y += delta_y;
    }
    if (!grid.contains(cell)) return false;
    if (!visit(cell)) return false;
  }
  return true;
}

// True when every cell on the straight line between the two cells' centres is marked in `mask`.
inline bool line_of_sight(const OccupancyGrid& grid, const std::vector<std::uint8_t>& mask, GridCell from,
                          GridCell to) {
  const int width = grid.width();
  return walk_cells(grid, grid.center_of(from), grid.center_of(to), [&](GridCell c) {
    return mask[static_cast<std::size_t>(c.iy) * width + c.ix] != 0;
  });
}

// The same from a point (the robot, possibly on a cell the mask excludes) to a point: the
// cell under `from` is not checked.
inline bool line_of_sight(const OccupancyGrid& grid, const std::vector<std::uint8_t>& mask, const Vec2& from,
                          const Vec2& to) {
  const int width = grid.width();
  const std::optional<GridCell> own = grid.cell_at(from);
  return walk_cells(grid, from, to, [&](GridCell c) {
    return (own && c == *own) || mask[static_cast<std::size_t>(c.iy) * width + c.ix] != 0;
  });
}

}  // namespace cera::mission
