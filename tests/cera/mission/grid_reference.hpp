#pragma once
// The grid searches' definitions computed the plain way, over every cell of the grid: what the
// searches, which look only where the evidence is (or at what changed), must equal cell for
// cell. Also the map snapshots recorded from a real episode (tests/cera/mission/data).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cera/occupancy_grid.hpp"

namespace cera::test {

inline std::size_t index_of(const OccupancyGrid& g, GridCell c) {
  return static_cast<std::size_t>(c.iy) * g.width() + c.ix;
}

// Known-free (or, when allowed, unknown) and farther than `radius` from every occupied cell,
// from the whole grid's squared clearance `d2` (g.squared_clearance()).
inline std::vector<std::uint8_t> whole_grid_traversable(const OccupancyGrid& g, const std::vector<double>& d2,
                                                        double radius, bool unknown_ok) {
  const double r = radius / g.resolution();
  std::vector<std::uint8_t> mask(d2.size(), 0);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const GridCell c{x, y};
      const bool standable = g.is_free(c) || (unknown_ok && g.is_unknown(c));
      mask[index_of(g, c)] = standable && d2[index_of(g, c)] > r * r * (1.0 + 1e-9) ? 1 : 0;
    }
  }
  return mask;
}

// Free cells with an unknown 4-neighbour, grouped 8-connected (a group's cells row-major, the
// groups in the row-major order of their first cells), groups below min_cells dropped.
inline std::vector<Frontier> whole_grid_frontiers(const OccupancyGrid& g, std::size_t min_cells) {
  const int w = g.width(), h = g.height();
  const auto unknown = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && g.is_unknown({x, y}); };
  std::vector<int> group_of(static_cast<std::size_t>(w) * h, -1);
  std::vector<std::vector<GridCell>> groups;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const auto frontier = [&](int cx, int cy) {
        return cx >= 0 && cy >= 0 && cx < w && cy < h && g.is_free({cx, cy}) &&
               (unknown(cx + 1, cy) || unknown(cx - 1, cy) || unknown(cx, cy + 1) || unknown(cx, cy - 1));
      };
      if (!frontier(x, y) || group_of[index_of(g, {x, y})] >= 0) continue;
      const int id = static_cast<int>(groups.size());
      groups.emplace_back();
      std::queue<GridCell> open;
      open.push({x, y});
      group_of[index_of(g, {x, y})] = id;
      while (!open.empty()) {
        const GridCell c = open.front();
        open.pop();
        groups[id].push_back(c);
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const GridCell n{c.ix + dx, c.iy + dy};
            if (frontier(n.ix, n.iy) && group_of[index_of(g, n)] < 0) {
              group_of[index_of(g, n)] = id;
              open.push(n);
            }
          }
        }
      }
    }
  }
  std::vector<Frontier> out;
  for (std::vector<GridCell>& cells : groups) {
    if (cells.size() < min_cells) continue;
    std::sort(cells.begin(), cells.end(), [](GridCell a, GridCell b) { return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix; });
    Frontier f;
    f.cells = cells;
    Vec2 sum{0, 0};
    for (GridCell c : cells) sum += g.center_of(c);
    f.centroid = sum / static_cast<double>(cells.size());
    out.push_back(f);
  }
  return out;
}

// Dijkstra on a binary heap over the whole grid: 8-connected steps of 1 and sqrt 2 cells over
// the mask, no diagonal step past a blocked orthogonal neighbour; metres, plus offset_m.
inline std::vector<double> whole_grid_path_distances(const OccupancyGrid& g, const std::vector<std::uint8_t>& mask,
                                                     GridCell start, double offset_m) {
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  const int w = g.width(), h = g.height();
  std::vector<double> d(mask.size(), kInfinity);
  if (!mask[index_of(g, start)]) return d;
  const auto open_at = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && mask[index_of(g, {x, y})] != 0; };
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<>> heap;
  d[index_of(g, start)] = 0.0;
  heap.push({0.0, index_of(g, start)});
  while (!heap.empty()) {
    const auto [cost, i] = heap.top();
    heap.pop();
    if (cost > d[i]) continue;
    const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if ((dx == 0 && dy == 0) || !open_at(x + dx, y + dy)) continue;
        if (dx != 0 && dy != 0 && !(open_at(x + dx, y) && open_at(x, y + dy))) continue;
        const double next = cost + (dx != 0 && dy != 0 ? 1.41421356237309504880 : 1.0);
        const std::size_t n = index_of(g, {x + dx, y + dy});
        if (next < d[n]) {
          d[n] = next;
          heap.push({next, n});
        }
      }
    }
  }
  for (double& v : d) {
    if (std::isfinite(v)) v = v * g.resolution() + offset_m;
  }
  return d;
}

// The capped clearance equals the whole grid's squared clearance `whole`, capped, cell for cell
// (the cap everywhere when no cell is occupied).
inline void expect_capped_clearance(const OccupancyGrid& g, const std::vector<double>& whole, const std::string& where) {
  const std::vector<std::uint8_t> capped = *g.capped_clearance();
  ASSERT_EQ(capped.size(), whole.size()) << where;
  const bool occupied = std::find(whole.begin(), whole.end(), 0.0) != whole.end();
  for (std::size_t i = 0; i < whole.size(); ++i) {
    const double want = occupied ? std::min(whole[i], double{OccupancyGrid::kClearanceCap}) : OccupancyGrid::kClearanceCap;
    ASSERT_EQ(static_cast<double>(capped[i]), want) << where << " cell " << i % g.width() << "," << i / g.width();
  }
}

inline void expect_same_frontiers(const std::vector<Frontier>& got, const std::vector<Frontier>& want,
                                  const std::string& where) {
  ASSERT_EQ(got.size(), want.size()) << where;
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].cells, want[i].cells) << where << ", frontier " << i;
    ASSERT_EQ(got[i].centroid.x(), want[i].centroid.x()) << where << ", frontier " << i;
    ASSERT_EQ(got[i].centroid.y(), want[i].centroid.y()) << where << ", frontier " << i;
  }
}

// A recorded map snapshot: the grid and where the robot was.
struct Snapshot {
  OccupancyGrid grid{Vec2{0, 0}, 1, 1, 0.1};
  Pose2 robot;
};

// Reads a file written as tests/cera/mission/data/office_snapshot_*.txt describes. Evidence
// values stand for the classes: -3 free, 3 occupied, 0.1 unknown with evidence.
inline Snapshot load_snapshot(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot read " << path;
  Snapshot s;
  std::string line, word;
  int w = 0, h = 0;
  double res = 0.0, ox = 0.0, oy = 0.0;
  GridBox box;
  std::vector<std::string> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line.rfind("# ", 0) == 0) continue;  // a comment (map rows hold no spaces)
    std::istringstream fields(line);
    if (line.rfind("grid ", 0) == 0) {
      fields >> word >> w >> h >> res >> ox >> oy;
    } else if (line.rfind("robot ", 0) == 0) {
      fields >> word >> s.robot.x >> s.robot.y >> s.robot.theta;
    } else if (line.rfind("box ", 0) == 0) {
      fields >> word >> box.lo.ix >> box.lo.iy >> box.hi.ix >> box.hi.iy;
    } else {
      rows.push_back(line);
    }
  }
  EXPECT_EQ(static_cast<int>(rows.size()), box.height()) << path;
  s.grid = OccupancyGrid(Vec2{ox, oy}, w, h, res);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    EXPECT_EQ(static_cast<int>(rows[r].size()), box.width()) << path << " row " << r;
    for (int x = 0; x < static_cast<int>(rows[r].size()); ++x) {
      const GridCell c{box.lo.ix + x, box.hi.iy - static_cast<int>(r)};
      const char k = rows[r][static_cast<std::size_t>(x)];
      if (k == '#') s.grid.add_evidence(c, 3.0f);
      if (k == '.') s.grid.add_evidence(c, -3.0f);
      if (k == '~') s.grid.add_evidence(c, 0.1f);
    }
  }
  return s;
}

inline std::vector<std::string> episode_snapshot_files() {
  const std::string dir = std::string(CERA_SOURCE_DIR) + "/tests/cera/mission/data/";
  return {dir + "office_snapshot_30160ms.txt", dir + "office_snapshot_90480ms.txt",
          dir + "office_snapshot_180440ms.txt", dir + "office_snapshot_270400ms.txt"};
}

}  // namespace cera::test
