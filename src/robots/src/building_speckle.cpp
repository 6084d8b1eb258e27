// What SLAM maps have and drawn plans do not: small gaps in thin walls, ragged wall edges and
// isolated specks. None of it may cut the robot's way: nothing lands near doorways or the
// start, dents never pierce a wall, and a speck stands where its keep-out disc touches no
// other obstacle's, so it is an island the robot drives around.
#include <cmath>

#include "building_grid.hpp"

namespace robots::detail {
namespace {

constexpr int kDirections[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};

class Speckle {
 public:
  Speckle(CellPlan& plan, double speckle, cranium::Random& random)
      : grid_(plan.grid), random_(random), speckle_(speckle),
        clear_(static_cast<std::size_t>(grid_.width()) * grid_.height(), false) {
    for (const CellRect& r : plan.keep_clear) {
      for (int y = std::max(r.y0, 0); y < std::min(r.y1, grid_.height()); ++y) {
        for (int x = std::max(r.x0, 0); x < std::min(r.x1, grid_.width()); ++x) clear_[index(x, y)] = true;
      }
    }
  }

  void run() {
    gaps();
    ragged_edges();
    specks();
  }

 private:
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * grid_.width() + x; }
  bool kept_clear(int x, int y) const { return !grid_.inside(x, y) || clear_[index(x, y)]; }

  // An interior wall two pixels thick (free on both sides; the outer wall and walls with
  // furniture against them are thicker) loses one or two pixels' length right through.
  void gaps() {
    const double p = speckle_ / 2.0;
    for (int y = 0; y < grid_.height(); ++y) {
      for (int x = 0; x < grid_.width(); ++x) {
        for (const bool across_x : {true, false}) {
          if (!thin_wall(x, y, across_x) || !random_.bernoulli(p)) continue;
          const int length = 1 + static_cast<int>(random_.below(2));
          for (int k = 0; k < length; ++k) {
            const int gx = across_x ? x : x + k, gy = across_x ? y + k : y;
            if (!thin_wall(gx, gy, across_x)) break;
            grid_.set(gx, gy, false);
            grid_.set(gx + (across_x ? 1 : 0), gy + (across_x ? 0 : 1), false);
          }
        }
      }
    }
  }

  // (x, y) and the next pixel across (along x or y) are a wall between two free pixels.
  bool thin_wall(int x, int y, bool across_x) const {
    const int dx = across_x ? 1 : 0, dy = across_x ? 0 : 1;
    for (int k = -1; k <= 2; ++k) {
      if (kept_clear(x + k * dx, y + k * dy)) return false;
    }
    return !grid_.occupied(x - dx, y - dy) && grid_.occupied(x, y) && grid_.occupied(x + dx, y + dy) &&
           !grid_.occupied(x + 2 * dx, y + 2 * dy);
  }

  // A wall's surface pixel grows a pixel into the free side, or is dented away when the wall
  // behind it stays.
  void ragged_edges() {
    const double p = std::min(0.5, 10.0 * speckle_);
    for (int y = 0; y < grid_.height(); ++y) {
      for (int x = 0; x < grid_.width(); ++x) {
        if (!grid_.occupied(x, y) || kept_clear(x, y)) continue;
        int free_dir = -1;
        for (int d = 0; d < 4 && free_dir < 0; ++d) {
          if (!grid_.occupied(x + kDirections[d][0], y + kDirections[d][1])) free_dir = d;
        }
        if (free_dir < 0 || !random_.bernoulli(p)) continue;
        const int dx = kDirections[free_dir][0], dy = kDirections[free_dir][1];
        if (random_.bernoulli(0.5)) {
          if (!kept_clear(x + dx, y + dy)) grid_.set(x + dx, y + dy, true);
        } else if (grid_.inside(x - dx, y - dy) && grid_.occupied(x - dx, y - dy)) {
          grid_.set(x, y, false);
        }
      }
    }
  }

  // Isolated occupied pixels, each farther than a robot's diameter (and a margin) from any
  // other occupied pixel.
  void specks() {
    const int reach = to_pixels(2.0 * kBuildingRobotRadiusM) + 4;
    for (int y = 0; y < grid_.height(); ++y) {
      for (int x = 0; x < grid_.width(); ++x) {
        if (grid_.occupied(x, y) || kept_clear(x, y) || !random_.bernoulli(speckle_)) continue;
        if (alone(x, y, reach)) grid_.set(x, y, true);
      }
    }
  }

  bool alone(int x, int y, int reach) const {
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        if (dx * dx + dy * dy <= reach * reach && grid_.occupied(x + dx, y + dy)) return false;
      }
    }
    return true;
  }

  BuildingGrid& grid_;
  cranium::Random& random_;
  double speckle_;
  std::vector<bool> clear_;
};

}  // namespace

void add_speckle(CellPlan& plan, double speckle, cranium::Random& random) {
  if (speckle <= 0.0) return;
  Speckle(plan, speckle, random).run();
}

}  // namespace robots::detail
