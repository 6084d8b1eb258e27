// Where a disc can go in a building grid: the exact squared Euclidean distance transform
// (Felzenszwalb and Huttenlocher's lower envelope of parabolas, by columns then rows), then a
// flood fill over the pixels whose clearance exceeds the radius.
#include <cmath>
#include <limits>

#include "building_grid.hpp"

namespace robots::detail {
namespace {

// One line of the transform: d[q] = min over p of (q - p)^2 + f[p] (f infinite where there is
// nothing; d infinite where the line has nothing at all).
void distance_1d(const std::vector<double>& f, std::vector<double>& d, std::vector<int>& v, std::vector<double>& z) {
  const int n = static_cast<int>(f.size());
  constexpr double inf = std::numeric_limits<double>::infinity();
  const auto parabola_meet = [&](int q, int p) {
    return ((f[q] + static_cast<double>(q) * q) - (f[p] + static_cast<double>(p) * p)) / (2.0 * (q - p));
  };
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -inf;
      z[1] = inf;
      continue;
    }
    double s = parabola_meet(q, v[k]);
    while (s <= z[k]) s = parabola_meet(q, v[--k]);
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = inf;
  }
  if (k < 0) {
    std::fill(d.begin(), d.end(), inf);
    return;
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = dq * dq + f[v[k]];
  }
}

// Squared distance from each pixel's centre to the nearest occupied pixel's centre.
std::vector<double> squared_distance(const BuildingGrid& grid) {
  const int w = grid.width(), h = grid.height();
  constexpr double inf = std::numeric_limits<double>::infinity();
  std::vector<double> out(static_cast<std::size_t>(w) * h);
  const int n = std::max(w, h);
  std::vector<double> f, d;
  std::vector<int> v(n + 1);
  std::vector<double> z(n + 2);
  for (int x = 0; x < w; ++x) {
    f.assign(h, inf);
    d.assign(h, inf);
    for (int y = 0; y < h; ++y) f[y] = grid.occupied(x, y) ? 0.0 : inf;
    distance_1d(f, d, v, z);
    for (int y = 0; y < h; ++y) out[static_cast<std::size_t>(y) * w + x] = d[y];
  }
  for (int y = 0; y < h; ++y) {
    f.assign(out.begin() + static_cast<std::ptrdiff_t>(y) * w, out.begin() + static_cast<std::ptrdiff_t>(y + 1) * w);
    d.assign(w, inf);
    distance_1d(f, d, v, z);
    std::copy(d.begin(), d.end(), out.begin() + static_cast<std::ptrdiff_t>(y) * w);
  }
  return out;
}

}  // namespace

std::vector<bool> reachable_by_disc(const BuildingGrid& grid, int start_x, int start_y, double radius_px) {
  const int w = grid.width(), h = grid.height();
  const std::vector<double> d2 = squared_distance(grid);
  // a pixel's centre farther than radius + half a diagonal from every occupied centre: the
  // disc there misses every occupied pixel, and so does the disc anywhere between two such
  // neighbours
  const double clearance = radius_px + std::sqrt(0.5);
  const auto open = [&](int x, int y) { return d2[static_cast<std::size_t>(y) * w + x] > clearance * clearance; };
  std::vector<bool> reached(static_cast<std::size_t>(w) * h, false);
  if (!grid.inside(start_x, start_y) || !open(start_x, start_y)) return reached;
  std::vector<std::pair<int, int>> stack{{start_x, start_y}};
  reached[static_cast<std::size_t>(start_y) * w + start_x] = true;
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    const std::pair<int, int> next[4] = {{x + 1, y}, {x - 1, y}, {x, y + 1}, {x, y - 1}};
    for (const auto& [nx, ny] : next) {
      if (!grid.inside(nx, ny) || !open(nx, ny)) continue;
      const std::size_t i = static_cast<std::size_t>(ny) * w + nx;
      if (reached[i]) continue;
      reached[i] = true;
      stack.emplace_back(nx, ny);
    }
  }
  return reached;
}

}  // namespace robots::detail
