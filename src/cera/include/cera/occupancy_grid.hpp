#pragma once
// The robot's own map: a log-odds occupancy grid in the odometry frame (Moravec-Elfes
// style evidence from sonar cones), plus the grid searches that planners and models share.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "cera/geometry.hpp"

namespace cera {

struct GridCell {
  int ix = 0;
  int iy = 0;
  friend bool operator==(const GridCell&, const GridCell&) = default;
};

// A rectangle of cells, corners inclusive; empty when lo lies past hi on either axis.
struct GridBox {
  GridCell lo{0, 0};
  GridCell hi{-1, -1};
  bool empty() const { return lo.ix > hi.ix || lo.iy > hi.iy; }
  bool contains(GridCell c) const { return c.ix >= lo.ix && c.iy >= lo.iy && c.ix <= hi.ix && c.iy <= hi.iy; }
  int width() const { return empty() ? 0 : hi.ix - lo.ix + 1; }
  int height() const { return empty() ? 0 : hi.iy - lo.iy + 1; }
  friend bool operator==(const GridBox&, const GridBox&) = default;
};

class OccupancyGrid {
 public:
  // A square-celled grid covering [origin, origin + size*resolution).
  OccupancyGrid(Vec2 origin, int width, int height, double resolution);

  int width() const { return width_; }
  int height() const { return height_; }
  double resolution() const { return resolution_; }
  Vec2 origin() const { return origin_; }

  bool contains(GridCell c) const { return c.ix >= 0 && c.iy >= 0 && c.ix < width_ && c.iy < height_; }
  std::optional<GridCell> cell_at(const Vec2& p) const {  // inline: the mapper's cone walks call it per step
    const double gx = std::floor((p.x() - origin_.x()) / resolution_);
    const double gy = std::floor((p.y() - origin_.y()) / resolution_);
    // Comparing in double first keeps NaN and huge coordinates away from the int conversion.
    if (!(gx >= 0.0 && gy >= 0.0 && gx < width_ && gy < height_)) return std::nullopt;
    return GridCell{static_cast<int>(gx), static_cast<int>(gy)};
  }
  // inline: the mapper asks for every cell of every sonar cone
  Vec2 center_of(GridCell c) const {
    return {origin_.x() + (c.ix + 0.5) * resolution_, origin_.y() + (c.iy + 0.5) * resolution_};
  }

  // Log-odds evidence, clamped to [-clamp, clamp]; 0 is unknown.
  float log_odds(GridCell c) const { return cells_[index(c)]; }
  void add_evidence(GridCell c, float delta);
  double probability(GridCell c) const;

  // Classification with the grid's thresholds (probability of occupancy).
  bool is_free(GridCell c) const { return log_odds(c) < free_log_odds_; }
  bool is_occupied(GridCell c) const { return log_odds(c) > occupied_log_odds_; }
  bool is_unknown(GridCell c) const { return !is_free(c) && !is_occupied(c); }
  void set_thresholds(double free_probability, double occupied_probability, float clamp);
  // The thresholds as log-odds: free below the first, occupied above the second.
  float free_log_odds() const { return free_log_odds_; }
  float occupied_log_odds() const { return occupied_log_odds_; }

  // Every cell outside this box has never had evidence (log-odds 0: unknown), so every free
  // and occupied cell lies inside it: the searches look no further. Empty for a grid without
  // evidence; it only grows (evidence that returns to 0 leaves the box as it was).
  const GridBox& evidence_bounds() const { return evidence_; }

  std::size_t free_cell_count() const;
  double known_free_area_m2() const { return free_cell_count() * resolution_ * resolution_; }

  const std::vector<float>& raw() const { return cells_; }

  // Squared distance, in cells, from every cell centre to the nearest occupied cell centre (the
  // distance transform traversable_cells thresholds), row-major over the whole grid; farther
  // than any two cells are apart where the grid has no occupied cell. Computed afresh.
  std::vector<double> squared_clearance() const;
  // The clearance traversable_cells thresholds: min(squared clearance, kClearanceCap) for every
  // cell, row-major (kClearanceCap everywhere on a grid without an occupied cell). Capped, a cell's value depends only on the cells within kClearanceReach of
  // it, so keep_clearance() can keep it up to date at the cost of what changed: the first call
  // computes it, and each later one recomputes only around the cells that became or stopped
  // being occupied since (or, when that is more, around the evidence bounds). Every planner
  // reading one map snapshot shares it; a crop that holds the evidence bounds takes its part.
  // Without a kept, current one, capped_clearance() computes a fresh one.
  static constexpr std::uint8_t kClearanceCap = 255;
  static constexpr int kClearanceReach = 16;  // cells; kClearanceReach^2 >= kClearanceCap
  void keep_clearance();
  std::shared_ptr<const std::vector<std::uint8_t>> capped_clearance() const;

  // The cells [lo, hi] (inclusive, clipped to the grid) as a grid of their own, with the same
  // resolution and thresholds: a point maps to the same place in both. Throws if the clipped
  // box is empty.
  OccupancyGrid crop(GridCell lo, GridCell hi) const;

 private:
  std::size_t index(GridCell c) const { return static_cast<std::size_t>(c.iy) * width_ + c.ix; }
  Vec2 origin_;
  int width_;
  int height_;
  double resolution_;
  float free_log_odds_;
  float occupied_log_odds_;
  float clamp_;
  void mark_occupancy_change(GridCell c);

  std::vector<float> cells_;
  GridBox evidence_;
  // Kept by keep_clearance(), else empty; a snapshot shares it, so it is copied before it changes.
  std::shared_ptr<const std::vector<std::uint8_t>> clearance_;
  GridBox occupancy_changes_;  // cells that became or stopped being occupied since it was kept
};

// Which cells a robot of the given radius can stand on: known-free and farther than `radius`
// from every occupied cell. Unknown cells are allowed when `unknown_is_traversable`.
std::vector<std::uint8_t> traversable_cells(const OccupancyGrid& grid, double radius,
                                            bool unknown_is_traversable);

// Breadth-first path distances (metres, 8-connected) over traversable cells from `start`, plus
// `offset_m` (the way onto the start cell, say); unreachable cells are +infinity.
std::vector<double> path_distances(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                   GridCell start, double offset_m = 0.0);

// A* over traversable cells; the path runs from start to goal inclusive; empty if none.
std::vector<GridCell> plan_path(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                GridCell start, GridCell goal);

// Frontier cells: known-free cells with an unknown 4-neighbour, grouped 8-connected.
struct Frontier {
  std::vector<GridCell> cells;
  Vec2 centroid{0, 0};
};
std::vector<Frontier> find_frontiers(const OccupancyGrid& grid, std::size_t min_cells);

// The open unknown space behind a frontier, in cells: unknown cells with no occupied cell among
// their 8 neighbours (unknown cells against a wall are the slivers oblique sonar views leave
// along it; driving to them shows nothing new), flooded 4-connected from the frontier cells'
// neighbours, up to max_cells, and only through cells within radius_m of `around` when radius_m
// is finite. `marks` is scratch: grid-sized zeros (an empty one is sized), left as it was found.
std::size_t open_unknown_cells(const OccupancyGrid& grid, const std::vector<GridCell>& frontier, std::size_t max_cells,
                               std::vector<std::uint8_t>& marks, Vec2 around = {0, 0},
                               double radius_m = std::numeric_limits<double>::infinity());

}  // namespace cera
