#pragma once
// Where the robot stands on its map and what it can reach from there: shared by the novelty
// detector (path distances to novelty) and the decomposer (plans and goal snapping).
#include <cstdint>
#include <optional>
#include <vector>

#include "cera/occupancy_grid.hpp"

namespace cera::mission {

// A robot near a wall stands on a cell the inflation rules out; it plans from the nearest
// traversable cell it can get to over cells that are not occupied, within this distance.
constexpr double kMaxEscapeDistanceM = 1.0;

// The cell the robot plans from: its own cell when traversable, else the nearest traversable
// cell (Euclidean, ties by cell index) connected to it through cells that are not occupied,
// within max_distance_m. Empty when the robot is off the map or boxed in.
std::optional<GridCell> standing_cell(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                      const Vec2& robot, double max_distance_m = kMaxEscapeDistanceM);

// The reachable cell (finite path distance) nearest to `target` in a straight line; ties go to
// the smaller path distance, then the lower cell index. Empty when nothing is reachable.
std::optional<GridCell> nearest_reachable(const OccupancyGrid& grid, const std::vector<double>& distances,
                                          const Vec2& target);

// Everything reachable from the robot for a given inflation radius.
struct Reach {
  std::vector<std::uint8_t> traversable;
  std::optional<GridCell> start;    // where the robot plans from (see standing_cell)
  std::vector<double> distances;    // path distances (m) from the robot, through `start`; +inf: unreachable
  int width = 0;                    // the grid's, to index the vectors
  double distance_to(GridCell c) const;
};
Reach reach_from(const OccupancyGrid& grid, const Vec2& robot, double radius_m);

}  // namespace cera::mission
