#include "robots/ground_truth.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geom_footprint.hpp"

namespace robots {
namespace {

// A grid this large is a modelling error (a wall kilometres away), not a world.
constexpr double max_cells = 25e6;

}  // namespace

std::optional<std::pair<int, int>> GroundTruthGrid::cell_of(double x, double y) const {
  const double fx = std::floor((x - origin_x) / cell_size);
  const double fy = std::floor((y - origin_y) / cell_size);
  if (fx < 0 || fy < 0 || fx >= width || fy >= height) return std::nullopt;
  return std::pair{static_cast<int>(fx), static_cast<int>(fy)};
}

bool GroundTruthGrid::reachable(double x, double y) const {
  const auto cell = cell_of(x, y);
  return cell && at(cell->first, cell->second) == Cell::reachable;
}

GroundTruthGrid ground_truth_grid(const mjModel* m, const mjData* d, Pose2D start, double cell_size) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("ground_truth_grid: cell_size must be > 0");
  const auto footprints = detail::wall_footprints(m, d, detail::blocking_zlow, detail::blocking_zhigh);

  // extent: every footprint and the start, plus a cell, snapped to multiples of cell_size
  double xmin = start.x, xmax = start.x, ymin = start.y, ymax = start.y;
  for (const auto& f : footprints) {
    xmin = std::min(xmin, f.xmin);
    xmax = std::max(xmax, f.xmax);
    ymin = std::min(ymin, f.ymin);
    ymax = std::max(ymax, f.ymax);
  }
  GroundTruthGrid grid;
  grid.cell_size = cell_size;
  const double ix0 = std::floor(xmin / cell_size) - 1, ix1 = std::ceil(xmax / cell_size) + 1;
  const double iy0 = std::floor(ymin / cell_size) - 1, iy1 = std::ceil(ymax / cell_size) + 1;
  if ((ix1 - ix0) * (iy1 - iy0) > max_cells) {
    throw std::runtime_error("ground_truth_grid: the walls span more than 25 million cells");
  }
  grid.origin_x = ix0 * cell_size;
  grid.origin_y = iy0 * cell_size;
  grid.width = static_cast<int>(ix1 - ix0);
  grid.height = static_cast<int>(iy1 - iy0);
  grid.cells.assign(static_cast<std::size_t>(grid.width) * grid.height, GroundTruthGrid::Cell::free);

  using Cell = GroundTruthGrid::Cell;
  auto index = [&](int ix, int iy) { return static_cast<std::size_t>(iy) * grid.width + ix; };

  // rasterize: test the cells under each footprint's bounding box
  for (const auto& f : footprints) {
    const int cx0 = std::max(0, static_cast<int>(std::floor((f.xmin - grid.origin_x) / cell_size)));
    const int cx1 = std::min(grid.width - 1, static_cast<int>(std::floor((f.xmax - grid.origin_x) / cell_size)));
    const int cy0 = std::max(0, static_cast<int>(std::floor((f.ymin - grid.origin_y) / cell_size)));
    const int cy1 = std::min(grid.height - 1, static_cast<int>(std::floor((f.ymax - grid.origin_y) / cell_size)));
    for (int iy = cy0; iy <= cy1; ++iy) {
      for (int ix = cx0; ix <= cx1; ++ix) {
        Cell& cell = grid.cells[index(ix, iy)];
        if (cell == Cell::occupied) continue;
        const double x0 = grid.origin_x + ix * cell_size, y0 = grid.origin_y + iy * cell_size;
        if (detail::overlaps_rectangle(f, x0, y0, x0 + cell_size, y0 + cell_size)) cell = Cell::occupied;
      }
    }
  }

  // flood fill from the start, 4-connected
  const auto start_cell = grid.cell_of(start.x, start.y);
  if (!start_cell || grid.at(start_cell->first, start_cell->second) == Cell::occupied) return grid;
  std::vector<std::pair<int, int>> frontier{*start_cell};
  grid.cells[index(start_cell->first, start_cell->second)] = Cell::reachable;
  while (!frontier.empty()) {
    const auto [ix, iy] = frontier.back();
    frontier.pop_back();
    ++grid.reachable_count;
    const std::pair<int, int> neighbours[4] = {{ix + 1, iy}, {ix - 1, iy}, {ix, iy + 1}, {ix, iy - 1}};
    for (const auto& [nx, ny] : neighbours) {
      if (nx < 0 || ny < 0 || nx >= grid.width || ny >= grid.height) continue;
      Cell& cell = grid.cells[index(nx, ny)];
      if (cell != Cell::free) continue;
      cell = Cell::reachable;
      frontier.emplace_back(nx, ny);
    }
  }
  return grid;
}

}  // namespace robots
