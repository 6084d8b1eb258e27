#include "static_walls.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "surface_normal.hpp"

namespace robots::detail {
namespace {

// Where a ray enters a box (the exit if it starts inside), by slabs in the box's frame.
std::optional<double> ray_box(const StaticWall& w, const mjtNum origin[3], const mjtNum direction[3]) {
  const mjtNum dif[3] = {origin[0] - w.pos[0], origin[1] - w.pos[1], origin[2] - w.pos[2]};
  mjtNum o[3], d[3];
  mju_mulMatTVec(o, w.mat.data(), dif, 3, 3);
  mju_mulMatTVec(d, w.mat.data(), direction, 3, 3);
  double enter = -std::numeric_limits<double>::infinity(), leave = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < mjMINVAL) {
      if (std::abs(o[i]) > w.size[i]) return std::nullopt;
      continue;
    }
    const double a = (-w.size[i] - o[i]) / d[i], b = (w.size[i] - o[i]) / d[i];
    enter = std::max(enter, std::min(a, b));
    leave = std::min(leave, std::max(a, b));
  }
  if (enter > leave || leave < 0.0) return std::nullopt;
  return enter >= 0.0 ? enter : leave;
}

}  // namespace

StaticWalls::StaticWalls(const mjModel* m, const mjData* d, int body, double cell_size)
    : StaticWalls(m, d, m->body_geomadr[body], m->body_geomnum[body], cell_size) {
  if (std::any_of(walls_.begin(), walls_.end(), [&](const StaticWall& w) { return m->geom_type[w.geom] != mjGEOM_BOX; })) {
    throw std::logic_error("StaticWalls: a wall geom that is not a box");
  }
}

StaticWalls::StaticWalls(const mjModel* m, const mjData* d, int first, int geoms, double cell_size) : cell_(cell_size) {
  for (int g = first; g < first + geoms; ++g) {
    StaticWall w;
    w.geom = g;
    std::copy_n(d->geom_xpos + 3 * g, 3, w.pos.begin());
    std::copy_n(m->geom_quat + 4 * g, 4, w.quat.begin());
    std::copy_n(d->geom_xmat + 9 * g, 9, w.mat.begin());
    std::copy_n(m->geom_size + 3 * g, 3, w.size.begin());
    double ex = m->geom_rbound[g], ey = m->geom_rbound[g];
    if (m->geom_type[g] == mjGEOM_BOX) {
      // footprint: the box's corners projected on the floor
      ex = std::abs(w.mat[0]) * w.size[0] + std::abs(w.mat[1]) * w.size[1] + std::abs(w.mat[2]) * w.size[2];
      ey = std::abs(w.mat[3]) * w.size[0] + std::abs(w.mat[4]) * w.size[1] + std::abs(w.mat[5]) * w.size[2];
    }
    ex += m->geom_margin[g];
    ey += m->geom_margin[g];
    w.xmin = w.pos[0] - ex;
    w.xmax = w.pos[0] + ex;
    w.ymin = w.pos[1] - ey;
    w.ymax = w.pos[1] + ey;
    walls_.push_back(w);
  }
  if (walls_.empty()) return;
  double x1 = walls_[0].xmax, y1 = walls_[0].ymax;
  x0_ = walls_[0].xmin;
  y0_ = walls_[0].ymin;
  for (const StaticWall& w : walls_) {
    x0_ = std::min(x0_, w.xmin);
    y0_ = std::min(y0_, w.ymin);
    x1 = std::max(x1, w.xmax);
    y1 = std::max(y1, w.ymax);
  }
  nx_ = std::max(1, static_cast<int>(std::ceil((x1 - x0_) / cell_)));
  ny_ = std::max(1, static_cast<int>(std::ceil((y1 - y0_) / cell_)));
  // counting pass, then filling (compressed rows: a cell's walls in index order)
  std::vector<std::size_t> count(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  const auto each_cell = [&](const StaticWall& w, auto&& f) {
    for (int iy = cell_y(w.ymin); iy <= cell_y(w.ymax); ++iy) {
      for (int ix = cell_x(w.xmin); ix <= cell_x(w.xmax); ++ix) f(static_cast<std::size_t>(iy) * nx_ + ix);
    }
  };
  for (const StaticWall& w : walls_) each_cell(w, [&](std::size_t c) { ++count[c + 1]; });
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  cell_start_ = count;
  cell_walls_.resize(count.back());
  for (std::size_t i = 0; i < walls_.size(); ++i) {
    each_cell(walls_[i], [&](std::size_t c) { cell_walls_[count[c]++] = i; });
  }
}

int StaticWalls::cell_x(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - x0_) / cell_)), 0, nx_ - 1);
}
int StaticWalls::cell_y(double y) const {
  return std::clamp(static_cast<int>(std::floor((y - y0_) / cell_)), 0, ny_ - 1);
}

void StaticWalls::gather(double x0, double y0, double x1, double y1, std::vector<std::size_t>& out) const {
  if (walls_.empty()) return;
  for (int iy = cell_y(y0); iy <= cell_y(y1); ++iy) {
    for (int ix = cell_x(x0); ix <= cell_x(x1); ++ix) {
      const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
      out.insert(out.end(), cell_walls_.begin() + static_cast<std::ptrdiff_t>(cell_start_[c]),
                 cell_walls_.begin() + static_cast<std::ptrdiff_t>(cell_start_[c + 1]));
    }
  }
}

void StaticWalls::near(double x, double y, double radius, std::vector<std::size_t>& out) const {
  out.clear();
  gather(x - radius, y - radius, x + radius, y + radius, out);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  std::erase_if(out, [&](std::size_t i) {
    const StaticWall& w = walls_[i];
    const double dx = std::max({w.xmin - x, 0.0, x - w.xmax}), dy = std::max({w.ymin - y, 0.0, y - w.ymax});
    return dx * dx + dy * dy > radius * radius;
  });
}

std::size_t StaticWalls::most_near(double radius) const {
  // a point in a square of side `step` sees at most the walls whose box meets the square
  // grown by the radius
  const double step = 0.25;
  std::size_t most = 0;
  std::vector<std::size_t> candidates;
  if (walls_.empty()) return 0;
  for (double y = y0_ - radius; y < y0_ + ny_ * cell_ + radius; y += step) {
    for (double x = x0_ - radius; x < x0_ + nx_ * cell_ + radius; x += step) {
      const double ax = x - radius, ay = y - radius, bx = x + step + radius, by = y + step + radius;
      candidates.clear();
      gather(ax, ay, bx, by, candidates);
      std::sort(candidates.begin(), candidates.end());
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
      const std::size_t n = static_cast<std::size_t>(std::count_if(candidates.begin(), candidates.end(), [&](std::size_t i) {
        const StaticWall& w = walls_[i];
        return w.xmax >= ax && w.xmin <= bx && w.ymax >= ay && w.ymin <= by;
      }));
      most = std::max(most, n);
    }
  }
  return most;
}

std::optional<WallHit> StaticWalls::cast(const mjtNum origin[3], const mjtNum direction[3], double max_distance) const {
  if (walls_.empty()) return std::nullopt;
  std::optional<WallHit> best;
  const auto test = [&](std::size_t i) {
    const auto t = ray_box(walls_[i], origin, direction);
    if (t && *t <= max_distance && (!best || *t < best->distance)) best = WallHit{*t, i, {}};
  };
  const auto test_cell = [&](int ix, int iy) {
    const std::size_t c = static_cast<std::size_t>(iy) * nx_ + ix;
    for (std::size_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) test(cell_walls_[k]);
  };
  const auto normal = [&] {
    const StaticWall& w = walls_[best->wall];
    const Vec3 hit = {origin[0] + best->distance * direction[0], origin[1] + best->distance * direction[1],
                      origin[2] + best->distance * direction[2]};
    if (const auto n = box_surface_normal(w.pos.data(), w.mat.data(), w.size.data(), hit)) best->normal = *n;
  };
  if (origin[0] < x0_ || origin[1] < y0_ || origin[0] > x0_ + nx_ * cell_ || origin[1] > y0_ + ny_ * cell_) {
    // from outside the grid (no floor plan's robot is): every wall
    for (std::size_t i = 0; i < walls_.size(); ++i) test(i);
    if (best) normal();
    return best;
  }
  // walk the cells the ray's floor projection crosses, nearest first (Amanatides and Woo)
  const double dx = direction[0], dy = direction[1];
  int ix = cell_x(origin[0]), iy = cell_y(origin[1]);
  const int step_x = dx > 0 ? 1 : -1, step_y = dy > 0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  const double next_x = x0_ + (ix + (dx > 0 ? 1 : 0)) * cell_, next_y = y0_ + (iy + (dy > 0 ? 1 : 0)) * cell_;
  double t_x = std::abs(dx) < mjMINVAL ? inf : (next_x - origin[0]) / dx;
  double t_y = std::abs(dy) < mjMINVAL ? inf : (next_y - origin[1]) / dy;
  const double dt_x = std::abs(dx) < mjMINVAL ? inf : cell_ / std::abs(dx);
  const double dt_y = std::abs(dy) < mjMINVAL ? inf : cell_ / std::abs(dy);
  while (true) {
    test_cell(ix, iy);
    // every hit before the ray leaves this cell has been seen: walls are listed in every cell
    // their box overlaps
    const double leave = std::min(t_x, t_y);
    if ((best && best->distance <= leave) || leave > max_distance) break;
    if (t_x < t_y) {
      ix += step_x;
      t_x += dt_x;
    } else {
      iy += step_y;
      t_y += dt_y;
    }
    if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) break;
  }
  if (best) normal();
  return best;
}

}  // namespace robots::detail
