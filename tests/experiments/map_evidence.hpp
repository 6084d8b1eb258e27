#pragma once
// Robot maps drawn by hand for the coverage and map-quality tests.
#include "cera/occupancy_grid.hpp"

namespace experiments::testing {

constexpr float kFree = -3.0f;
constexpr float kOccupied = 3.0f;

// A robot's map of `cells` x `cells` 0.1 m cells from (`origin`, `origin`) (odometry frame),
// every cell unknown.
inline cera::OccupancyGrid unknown_map(double origin, int cells) {
  return cera::OccupancyGrid({origin, origin}, cells, cells, 0.1);
}

// Adds `evidence` to the map's cells whose centres lie in [x0, x1) x [y0, y1).
inline void mark(cera::OccupancyGrid& map, double x0, double x1, double y0, double y1, float evidence) {
  for (int iy = 0; iy < map.height(); ++iy) {
    for (int ix = 0; ix < map.width(); ++ix) {
      const cera::Vec2 c = map.center_of({ix, iy});
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) map.add_evidence({ix, iy}, evidence);
    }
  }
}

}  // namespace experiments::testing
