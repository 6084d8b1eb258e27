#include "mission/robot_on_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cera::mission {

std::optional<GridCell> standing_cell(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                      const Vec2& robot, double max_distance_m) {
  const std::optional<GridCell> own = grid.cell_at(robot);
  if (!own) return std::nullopt;
  const int w = grid.width();
  const auto at = [w](GridCell c) { return static_cast<std::size_t>(c.iy) * w + c.ix; };
  if (traversable[at(*own)]) return own;

  // Flood 4-connected through cells that are not occupied, inside the escape window.
  const double max_d2 = max_distance_m * max_distance_m;
  const auto in_window = [&](GridCell c) { return (grid.center_of(c) - robot).squaredNorm() <= max_d2; };
  std::vector<std::uint8_t> seen(traversable.size(), 0);
  std::vector<GridCell> stack{*own};
  seen[at(*own)] = 1;
  std::optional<GridCell> best;
  double best_d2 = kInf;
  while (!stack.empty()) {
    const GridCell c = stack.back();
    stack.pop_back();
    if (traversable[at(c)]) {
      const double d2 = (grid.center_of(c) - robot).squaredNorm();
      if (d2 < best_d2 || (d2 == best_d2 && at(c) < at(*best))) {
        best = c;
        best_d2 = d2;
      }
      continue;  // the robot stops at the first traversable cell on each way out
    }
    for (GridCell n : {GridCell{c.ix + 1, c.iy}, GridCell{c.ix - 1, c.iy}, GridCell{c.ix, c.iy + 1},
                       GridCell{c.ix, c.iy - 1}}) {
      if (!grid.contains(n) || seen[at(n)] || grid.is_occupied(n) || !in_window(n)) continue;
      seen[at(n)] = 1;
      stack.push_back(n);
    }
  }
  return best;
}

std::optional<GridCell> nearest_reachable(const OccupancyGrid& grid, const std::vector<double>& distances,
                                          const Vec2& target) {
  // Square rings of cells around the target, nearest first, until no farther ring can hold a
  // nearer cell than the best found.
  const int w = grid.width(), h = grid.height();
  const double res = grid.resolution();
  const auto clamp_index = [](double v, int n) { return static_cast<int>(std::clamp(std::floor(v), 0.0, n - 1.0)); };
  const GridCell centre{clamp_index((target.x() - grid.origin().x()) / res, w),
                        clamp_index((target.y() - grid.origin().y()) / res, h)};
  const double offset = (grid.center_of(centre) - target).norm();
  std::optional<GridCell> best;
  double best_d2 = kInf, best_path = kInf;
  std::size_t best_index = 0;
  const auto consider = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return;
    const std::size_t i = static_cast<std::size_t>(y) * w + x;
    if (!std::isfinite(distances[i])) return;
    const double d2 = (grid.center_of({x, y}) - target).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && (distances[i] < best_path || (distances[i] == best_path && i < best_index)))) {
      best = GridCell{x, y};
      best_d2 = d2;
      best_path = distances[i];
      best_index = i;
    }
  };
  for (int k = 0; k <= std::max(w, h); ++k) {
    if (best && k * res - offset > std::sqrt(best_d2)) break;
    if (k == 0) {
      consider(centre.ix, centre.iy);
      continue;
    }
    for (int d = -k; d <= k; ++d) {
      consider(centre.ix + d, centre.iy - k);
      consider(centre.ix + d, centre.iy + k);
      if (d != -k && d != k) {
        consider(centre.ix - k, centre.iy + d);
        consider(centre.ix + k, centre.iy + d);
      }
    }
  }
  return best;
}

double Reach::distance_to(GridCell c) const {
  if (distances.empty() || c.ix < 0 || c.iy < 0 || c.ix >= width) return kInf;
  const std::size_t i = static_cast<std::size_t>(c.iy) * width + c.ix;
  return i < distances.size() ? distances[i] : kInf;
}

Reach reach_from(const OccupancyGrid& grid, const Vec2& robot, double radius_m) {
  Reach reach;
  reach.width = grid.width();
  reach.traversable = traversable_cells(grid, radius_m, false);
  reach.start = standing_cell(grid, reach.traversable, robot);
  if (!reach.start) return reach;
  // Path distances count from the robot itself, including the way onto the start cell.
  const double offset = (grid.center_of(*reach.start) - robot).norm();
  reach.distances = path_distances(grid, reach.traversable, *reach.start, offset);
  return reach;
}

}  // namespace cera::mission
