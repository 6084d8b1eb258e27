#pragma once
// The building generator's working grid: pixels of kBuildingResolution, x to the right, y up
// (row 0 at the bottom; the image's rows run the other way), and rectangles of pixels.
#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "cranium/random.hpp"
#include "robots/building_generator.hpp"

namespace robots::detail {

// Pixels [x0, x1) x [y0, y1).
struct CellRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;

  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
  CellRect grown(int by) const { return {x0 - by, y0 - by, x1 + by, y1 + by}; }
  bool overlaps(const CellRect& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

class BuildingGrid {
 public:
  BuildingGrid(int width, int height, bool occupied)
      : width_(width), height_(height), cells_(static_cast<std::size_t>(width) * height, occupied ? 1 : 0) {}

  int width() const { return width_; }
  int height() const { return height_; }
  bool inside(int x, int y) const { return x >= 0 && y >= 0 && x < width_ && y < height_; }
  // Outside the grid counts as occupied.
  bool occupied(int x, int y) const { return !inside(x, y) || cells_[index(x, y)] != 0; }
  void set(int x, int y, bool occupied) { cells_[index(x, y)] = occupied ? 1 : 0; }
  void fill(const CellRect& r, bool occupied) {
    for (int y = std::max(r.y0, 0); y < std::min(r.y1, height_); ++y) {
      for (int x = std::max(r.x0, 0); x < std::min(r.x1, width_); ++x) set(x, y, occupied);
    }
  }
  BuildingGrid transposed() const {
    BuildingGrid t(height_, width_, false);
    for (int y = 0; y < height_; ++y) {
      for (int x = 0; x < width_; ++x) t.set(y, x, occupied(x, y));
    }
    return t;
  }

 private:
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width_ + x; }
  int width_, height_;
  std::vector<std::uint8_t> cells_;
};

// The plan in pixels, before it becomes an OccupancyMap.
struct CellPlan {
  BuildingGrid grid{0, 0, true};
  int start_x = 0, start_y = 0;       // a pixel in a corridor
  std::vector<CellRect> corridors, rooms, furniture;
  std::vector<CellRect> doorways;     // the openings
  std::vector<int> doorway_widths;    // pixels across the passage
  std::vector<CellRect> keep_clear;   // around doorways and the start: no furniture, no speckle
};

int to_pixels(double metres);

// The spec's numbers in messages and in the YAML: %.9g.
std::string number(double v);

// Corridors, rooms, doorways and furniture of a building `width` x `height` pixels (width >=
// height), drawn into plan.grid.
CellPlan lay_out_building(int width, int height, cranium::Random& random);

// Gaps, ragged edges and specks (BuildingSpec::speckle) drawn into plan.grid.
void add_speckle(CellPlan& plan, double speckle, cranium::Random& random);

// Which pixels a disc of `radius_px` centred on them can reach from the start, moving through
// 4-neighbours, without touching an occupied pixel.
std::vector<bool> reachable_by_disc(const BuildingGrid& grid, int start_x, int start_y, double radius_px);

}  // namespace robots::detail
