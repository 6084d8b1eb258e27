// The building's layout. The grid starts solid and spaces are carved out of it, so whatever
// is left between them is wall. Along y: units of a room band, a corridor and a room band,
// back to back; cross corridors along y join the corridors of several units. Every room
// touches a corridor and has a doorway onto it, so every room is reachable.
#include <cmath>

#include "building_grid.hpp"

namespace robots::detail {
namespace {

constexpr int kOuterWall = 4;   // pixels (0.2 m)
constexpr int kInnerWall = 2;   // 0.1 m

int px(double metres) { return to_pixels(metres); }

int uniform_px(cranium::Random& random, double lo_m, double hi_m) { return px(random.uniform(lo_m, hi_m)); }

// Splits `total` pixels into spans proportional to `weights`, exactly.
std::vector<int> split(int total, const std::vector<double>& weights) {
  double sum = 0.0;
  for (double w : weights) sum += w;
  std::vector<int> spans;
  int used = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    const int span = i + 1 == weights.size() ? total - used : static_cast<int>(std::floor(total * weights[i] / sum));
    spans.push_back(span);
    used += span;
  }
  return spans;
}

struct Band {
  int y0, y1;
  bool corridor_above;  // the band's doorways are in its top wall (else its bottom wall)
};

class Layout {
 public:
  Layout(int width, int height, cranium::Random& random) : random_(random) {
    plan_.grid = BuildingGrid(width, height, true);
  }

  CellPlan run() {
    const int w = plan_.grid.width(), h = plan_.grid.height();
    lay_out_units(kOuterWall, h - kOuterWall);
    lay_out_cross_corridors(kOuterWall, w - kOuterWall);
    for (const CellRect& c : plan_.corridors) plan_.grid.fill(c, false);
    for (const Band& band : bands_) lay_out_rooms(band);
    place_start();
    for (std::size_t i = 0; i < plan_.rooms.size(); ++i) furnish(plan_.rooms[i]);
    return std::move(plan_);
  }

 private:
  // Units of (room band, corridor, room band), separated by walls, filling [y0, y1).
  void lay_out_units(int y0, int y1) {
    const int inner = y1 - y0;
    const int min_unit = 2 * px(2.5) + px(1.6) + 2 * kInnerWall;
    int units = std::max(1, static_cast<int>(std::lround(inner * kBuildingResolution / 11.5)));
    while (units > 1 && (inner - (units - 1) * kInnerWall) / units < min_unit) --units;
    std::vector<double> weights;
    for (int u = 0; u < units; ++u) weights.push_back(random_.uniform(0.85, 1.15));
    const std::vector<int> heights = split(inner - (units - 1) * kInnerWall, weights);
    int y = y0;
    for (int u = 0; u < units; ++u) {
      const int unit = heights[u];
      int corridor = uniform_px(random_, 1.6, 2.4);
      const int rooms = unit - corridor - 2 * kInnerWall;
      const int min_room = px(2.5);
      if (rooms < 2 * min_room) corridor = unit - 2 * kInnerWall - 2 * min_room;
      const int depth = unit - corridor - 2 * kInnerWall;
      const int lower = std::clamp(static_cast<int>(std::lround(depth * random_.uniform(0.4, 0.6))), min_room,
                                   depth - min_room);
      bands_.push_back({y, y + lower, true});
      const int cy = y + lower + kInnerWall;
      corridor_rows_.push_back({cy, cy + corridor});
      bands_.push_back({cy + corridor + kInnerWall, y + unit, false});
      y += unit + kInnerWall;
    }
    inner_x0_ = kOuterWall;
    inner_x1_ = plan_.grid.width() - kOuterWall;
    for (const auto& [a, b] : corridor_rows_) plan_.corridors.push_back({inner_x0_, a, inner_x1_, b});
  }

  // Cross corridors along y through every band, when there are several corridors to join.
  void lay_out_cross_corridors(int x0, int x1) {
    segments_.clear();
    const int inner = x1 - x0;
    int count = 0;
    if (corridor_rows_.size() > 1) count = std::max(1, static_cast<int>(inner * kBuildingResolution / 25.0));
    int x = x0;
    const int y0 = kOuterWall, y1 = plan_.grid.height() - kOuterWall;
    for (int k = 0; k < count; ++k) {
      const int width = uniform_px(random_, 1.6, 2.4);
      const double spacing = static_cast<double>(inner) / count;
      const int centre = x0 + static_cast<int>(spacing * (k + 0.5) + random_.uniform(-0.1, 0.1) * spacing);
      const int cx0 = centre - width / 2;
      plan_.corridors.push_back({cx0, y0, cx0 + width, y1});
      cross_.push_back({cx0, y0, cx0 + width, y1});
      segments_.push_back({x, cx0 - kInnerWall});
      x = cx0 + width + kInnerWall;
    }
    segments_.push_back({x, x1});
  }

  // Rooms side by side along a band, in each segment between cross corridors.
  void lay_out_rooms(const Band& band) {
    const int min_room = px(2.5);
    for (const auto& [s0, s1] : segments_) {
      bool first = true;
      for (int x = s0; s1 - x >= min_room;) {
        int width = random_.bernoulli(0.1) ? uniform_px(random_, 8.0, 12.0) : uniform_px(random_, 2.5, 6.0);
        if (s1 - x - width - kInnerWall < min_room) width = s1 - x;
        const CellRect room{x, band.y0, x + width, band.y1};
        plan_.grid.fill(room, false);
        plan_.rooms.push_back(room);
        corridor_door(room, band);
        side_doors(room);
        if (!first && random_.bernoulli(0.25)) {
          // a doorway to the neighbour room, in the middle of the band
          const int door = uniform_px(random_, 0.9, 1.2);
          const int y = band.y0 + (band.y1 - band.y0 - door) / 2;
          add_doorway({x - kInnerWall, y, x, y + door}, door);
        }
        first = false;
        x += width + kInnerWall;
      }
    }
  }

  void corridor_door(const CellRect& room, const Band& band) {
    const int door = std::min(uniform_px(random_, 0.9, 1.2), room.width() - 2 * px(0.2));
    const int x = room.x0 + px(0.2) + static_cast<int>(random_.below(room.width() - door - 2 * px(0.2) + 1));
    const CellRect opening = band.corridor_above ? CellRect{x, room.y1, x + door, room.y1 + kInnerWall}
                                                 : CellRect{x, room.y0 - kInnerWall, x + door, room.y0};
    add_doorway(opening, door);
  }

  // A doorway onto a cross corridor beside the room, sometimes.
  void side_doors(const CellRect& room) {
    for (const CellRect& c : cross_) {
      const bool left = room.x0 == c.x1 + kInnerWall, right = room.x1 == c.x0 - kInnerWall;
      if (!(left || right) || !random_.bernoulli(0.4)) continue;
      const int door = uniform_px(random_, 0.9, 1.2);
      const int y = room.y0 + px(0.2) + static_cast<int>(random_.below(room.height() - door - 2 * px(0.2) + 1));
      add_doorway(left ? CellRect{c.x1, y, room.x0, y + door} : CellRect{room.x1, y, c.x0, y + door}, door);
    }
  }

  void add_doorway(const CellRect& opening, int width) {
    plan_.grid.fill(opening, false);
    plan_.doorways.push_back(opening);
    plan_.doorway_widths.push_back(width);
    // the approach on both sides stays clear
    const bool across_y = opening.height() <= kInnerWall;  // the passage runs along y
    const int along = px(0.3), approach = px(0.8);
    plan_.keep_clear.push_back(across_y ? CellRect{opening.x0 - along, opening.y0 - approach, opening.x1 + along,
                                                   opening.y1 + approach}
                                        : CellRect{opening.x0 - approach, opening.y0 - along, opening.x1 + approach,
                                                   opening.y1 + along});
  }

  void place_start() {
    const auto& [a, b] = corridor_rows_[corridor_rows_.size() / 2];
    plan_.start_x = (inner_x0_ + inner_x1_) / 2;
    plan_.start_y = (a + b) / 2;
    const int clear = px(1.0);
    plan_.keep_clear.push_back({plan_.start_x - clear, plan_.start_y - clear, plan_.start_x + clear, plan_.start_y + clear});
  }

  // Furniture against the walls (cabinets, desks) and free-standing (tables), each at least
  // a robot's passage from the others and from doorways; tables also from the walls.
  void furnish(const CellRect& room) {
    const double area_m2 = room.width() * room.height() * kBuildingResolution * kBuildingResolution;
    const int wanted = static_cast<int>(random_.below(1 + static_cast<std::uint64_t>(std::min(4.0, area_m2 / 8.0))));
    const int gap = px(2.0 * kBuildingRobotRadiusM + 0.3);
    std::vector<CellRect> placed;
    for (int attempt = 0; attempt < 4 * wanted && static_cast<int>(placed.size()) < wanted; ++attempt) {
      const CellRect piece = random_.bernoulli(0.6) ? wall_piece(room, gap) : table(room, gap);
      if (piece.width() <= 0 || piece.height() <= 0) continue;
      bool fits = true;
      for (const CellRect& other : placed) fits = fits && !piece.grown(gap).overlaps(other);
      for (const CellRect& clear : plan_.keep_clear) fits = fits && !piece.overlaps(clear);
      if (!fits) continue;
      placed.push_back(piece);
    }
    for (const CellRect& piece : placed) {
      plan_.grid.fill(piece, true);
      plan_.furniture.push_back(piece);
    }
  }

  CellRect wall_piece(const CellRect& room, int gap) {
    const int side = static_cast<int>(random_.below(4));  // left, right, bottom, top
    const bool vertical = side < 2;
    const int span = vertical ? room.height() : room.width();
    const int length = std::min(uniform_px(random_, 0.8, 2.0), span);
    const int depth = uniform_px(random_, 0.4, 0.7);
    int at = static_cast<int>(random_.below(span - length + 1));
    // flush with a corner, or a passage away from it: no pockets too narrow to sweep
    if (at < gap) at = 0;
    if (span - at - length < gap) at = span - length;
    switch (side) {
      case 0: return {room.x0, room.y0 + at, room.x0 + depth, room.y0 + at + length};
      case 1: return {room.x1 - depth, room.y0 + at, room.x1, room.y0 + at + length};
      case 2: return {room.x0 + at, room.y0, room.x0 + at + length, room.y0 + depth};
      default: return {room.x0 + at, room.y1 - depth, room.x0 + at + length, room.y1};
    }
  }

  CellRect table(const CellRect& room, int gap) {
    int w = uniform_px(random_, 0.8, 1.4), h = uniform_px(random_, 1.0, 2.0);
    if (random_.bernoulli(0.5)) std::swap(w, h);
    const int free_x = room.width() - w - 2 * gap, free_y = room.height() - h - 2 * gap;
    if (free_x < 0 || free_y < 0) return {};
    const int x = room.x0 + gap + static_cast<int>(random_.below(free_x + 1));
    const int y = room.y0 + gap + static_cast<int>(random_.below(free_y + 1));
    return {x, y, x + w, y + h};
  }

  cranium::Random& random_;
  CellPlan plan_;
  std::vector<Band> bands_;
  std::vector<std::pair<int, int>> corridor_rows_;  // [y0, y1) of each corridor along x
  std::vector<CellRect> cross_;
  std::vector<std::pair<int, int>> segments_;       // [x0, x1) between cross corridors
  int inner_x0_ = 0, inner_x1_ = 0;
};

}  // namespace

int to_pixels(double metres) { return static_cast<int>(std::lround(metres / kBuildingResolution)); }

CellPlan lay_out_building(int width, int height, cranium::Random& random) {
  return Layout(width, height, random).run();
}

}  // namespace robots::detail
