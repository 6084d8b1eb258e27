// The grid searches that planners and models share: inflation, path distances, A*, frontiers.
// Every search breaks ties by cell index, so results never depend on container order.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cera/occupancy_grid.hpp"

namespace cera {

namespace {

constexpr double kSqrt2 = 1.41421356237309504880;

struct Step {
  int dx;
  int dy;
  bool diagonal;
};
// Orthogonal steps first: a diagonal step is checked against the two orthogonal ones it passes.
constexpr std::array<Step, 8> kSteps{{{1, 0, false},
                                      {-1, 0, false},
                                      {0, 1, false},
                                      {0, -1, false},
                                      {1, 1, true},
                                      {-1, 1, true},
                                      {1, -1, true},
                                      {-1, -1, true}}};

std::size_t cell_count(const OccupancyGrid& grid) {
  return static_cast<std::size_t>(grid.width()) * static_cast<std::size_t>(grid.height());
}

void check_mask(const OccupancyGrid& grid, const std::vector<std::uint8_t>& mask, const char* what) {
  if (mask.size() != cell_count(grid)) {
    throw std::invalid_argument(std::string(what) + ": the traversable mask has " + std::to_string(mask.size()) +
                                " cells, the grid " + std::to_string(cell_count(grid)));
  }
}

void check_cell(const OccupancyGrid& grid, GridCell c, const char* what, const char* role) {
  if (!grid.contains(c)) {
    throw std::out_of_range(std::string(what) + ": " + role + " cell (" + std::to_string(c.ix) + ", " +
                            std::to_string(c.iy) + ") is outside the " + std::to_string(grid.width()) + " x " +
                            std::to_string(grid.height()) + " grid");
  }
}

// Calls f(neighbour index, step length in cells) for each 8-neighbour of (x, y) that is
// traversable; a diagonal step needs both orthogonal cells beside it traversable (no corner
// cutting past a blocked cell).
template <class F>
void each_step(int x, int y, int width, int height, const std::vector<std::uint8_t>& mask, F&& f) {
  bool open[4] = {false, false, false, false};
  for (int k = 0; k < 8; ++k) {
    const Step& s = kSteps[k];
    const int nx = x + s.dx, ny = y + s.dy;
    if (nx < 0 || ny < 0 || nx >= width || ny >= height) continue;
    const std::size_t n = static_cast<std::size_t>(ny) * width + nx;
    if (!s.diagonal) {
      open[k] = mask[n] != 0;
      if (open[k]) f(n, 1.0);
      continue;
    }
    const bool side_x = open[s.dx > 0 ? 0 : 1];
    const bool side_y = open[s.dy > 0 ? 2 : 3];
    if (side_x && side_y && mask[n]) f(n, kSqrt2);
  }
}

// A monotone bucket queue (Dial): bucket i holds keys in [i * width, (i + 1) * width), and keys
// never go below the bucket being emptied. Within a bucket the last in is the first out, which
// makes A* run down one of several equally good paths instead of widening over all of them.
// O(1) per operation; the order depends only on the order of pushes (deterministic).
class BucketQueue {
 public:
  struct Entry {
    std::uint32_t cell;
    double cost;  // the cell's cost when pushed; stale if it has improved since
  };
  BucketQueue(double width, double max_key_step)
      : inverse_width_(1.0 / width),
        buckets_(std::bit_ceil(static_cast<std::size_t>(std::ceil(max_key_step / width)) + 2)),
        mask_(buckets_.size() - 1) {}

  void push(double key, Entry e) {
    // Rounding may put a key a hair below the current bucket: it belongs to the current one.
    const std::uint64_t b = std::max(current_, static_cast<std::uint64_t>(std::max(0.0, key * inverse_width_)));
    buckets_[b & mask_].push_back(e);
    ++size_;
  }
  bool empty() const { return size_ == 0; }
  std::uint64_t current_bucket() const { return current_; }
  // The next entry (the queue must not be empty); current_bucket() is then the one it came from.
  Entry pop() {
    while (buckets_[current_ & mask_].empty()) ++current_;
    std::vector<Entry>& bucket = buckets_[current_ & mask_];
    const Entry e = bucket.back();
    bucket.pop_back();
    --size_;
    return e;
  }

 private:
  double inverse_width_;
  std::vector<std::vector<Entry>> buckets_;  // a ring; a power of two long
  std::uint64_t mask_;
  std::uint64_t current_ = 0;
  std::size_t size_ = 0;
};

// The columns' nearest obstacles, as the row pass takes them: squared distances in cells, or
// kNoObstacleInColumn.
constexpr std::int64_t kNoObstacleInColumn = -1;

// One row of the exact squared distance transform (Felzenszwalb and Huttenlocher 2012):
// d[x] = min_p (x - p)^2 + g2[p] over the samples p with an obstacle in their column, or `far`
// for every x when there is none. The lower envelope of those parabolas is built in exact
// integer arithmetic: the intersection of two is a fraction num / den (den > 0), compared
// cross-multiplied in Wide (wide enough for num * den) instead of divided out.
template <class Wide>
void squared_clearance_row(const std::int64_t* g2, int n, double far, double* d, int* v, std::int64_t* znum,
                   std::int64_t* zden) {
  int k = -1;  // the envelope: parabolas v[0..k]; v[j] is lowest from znum[j] / zden[j] on (j > 0)
  for (int q = 0; q < n; ++q) {
    if (g2[q] == kNoObstacleInColumn) continue;
    const std::int64_t hq = g2[q] + std::int64_t{q} * q;
    std::int64_t num = 0, den = 1;
    while (k >= 0) {
      const int p = v[k];
      num = hq - (g2[p] + std::int64_t{p} * p);
      den = 2 * std::int64_t{q - p};
      // keep v[k] if the new parabola passes below it only after v[k] became the lowest
      if (k == 0 || Wide{num} * zden[k] > Wide{znum[k]} * den) break;
      --k;
    }
    ++k;
    v[k] = q;
    znum[k] = num;
    zden[k] = den;
  }
  if (k < 0) {
    std::fill(d, d + n, far);
    return;
  }
  int j = 0;
  for (int x = 0; x < n; ++x) {
    while (j < k && znum[j + 1] < Wide{x} * zden[j + 1]) ++j;
    const double dx = x - v[j];
    d[x] = dx * dx + static_cast<double>(g2[v[j]]);
  }
}

// The squared clearance of every cell of a grid without an occupied cell: farther than any
// two cells of the grid are apart.
double no_obstacle_clearance(const OccupancyGrid& grid) {
  return 4.0 * (double(grid.width()) * grid.width() + double(grid.height()) * grid.height()) + 1.0;
}

// Squared distance, in cells, from the centre of every cell of `box` to the nearest occupied
// cell centre, row-major over the box. Exact for the whole grid when the box holds every
// occupied cell (evidence_bounds() does). First down the columns: the cells to the nearest
// occupied cell in the same column, from a sweep down and a sweep up the rows (each reads the
// grid in its storage order). Then along the rows, the 1-D transform of those squared column
// distances.
std::vector<double> squared_distance_to_occupied(const OccupancyGrid& grid, const GridBox& box) {
  const int w = box.width(), h = box.height();
  const std::size_t n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const double far = no_obstacle_clearance(grid);
  constexpr int kNone = std::numeric_limits<int>::max();
  std::vector<int> column(n);
  std::vector<int> run(static_cast<std::size_t>(w), kNone);  // cells since the last occupied one
  for (int y = 0; y < h; ++y) {  // down: the nearest occupied cell at or above
    int* out = column.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      run[x] = grid.is_occupied({box.lo.ix + x, box.lo.iy + y}) ? 0 : run[x] == kNone ? kNone : run[x] + 1;
      out[x] = run[x];
    }
  }
  std::fill(run.begin(), run.end(), kNone);
  for (int y = h - 1; y >= 0; --y) {  // up: or below, if nearer
    int* out = column.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      run[x] = out[x] == 0 ? 0 : run[x] == kNone ? kNone : run[x] + 1;
      out[x] = std::min(out[x], run[x]);
    }
  }
  // num < w^2 + h^2 and den <= 2 w: 64 bits hold num * den unless the grid is a long strip
  const bool narrow = 2.0 * w * (double(w) * w + double(h) * h) < 0x1p62;
  std::vector<double> dist(n);
  std::vector<std::int64_t> g2(w), znum(w), zden(w);
  std::vector<int> v(w);
  for (int y = 0; y < h; ++y) {  // rows
    const int* in = column.data() + static_cast<std::size_t>(y) * w;
    for (int x = 0; x < w; ++x) g2[x] = in[x] == kNone ? kNoObstacleInColumn : std::int64_t{in[x]} * in[x];
    double* out = dist.data() + static_cast<std::size_t>(y) * w;
    if (narrow) {
      squared_clearance_row<std::int64_t>(g2.data(), w, far, out, v.data(), znum.data(), zden.data());
    } else {
      squared_clearance_row<__int128>(g2.data(), w, far, out, v.data(), znum.data(), zden.data());
    }
  }
  return dist;
}

GridBox whole(const OccupancyGrid& grid) { return {{0, 0}, {grid.width() - 1, grid.height() - 1}}; }

// The box and `by` more cells on every side, clipped to the grid.
GridBox grown(const OccupancyGrid& grid, const GridBox& b, int by) {
  return {{std::max(b.lo.ix - by, 0), std::max(b.lo.iy - by, 0)},
          {std::min(b.hi.ix + by, grid.width() - 1), std::min(b.hi.iy + by, grid.height() - 1)}};
}

std::size_t area(const GridBox& b) { return static_cast<std::size_t>(b.width()) * static_cast<std::size_t>(b.height()); }

// min(d, cap) into `out` (the whole grid's, row-major) for the cells of `region`, d the squared
// distance to the nearest occupied cell of `window` (which holds `region`). Exact for the
// region's cells when every occupied cell within kClearanceReach of them lies in the window.
void write_capped(const OccupancyGrid& grid, const GridBox& window, const GridBox& region, std::vector<std::uint8_t>& out) {
  constexpr double cap = OccupancyGrid::kClearanceCap;
  const std::vector<double> d = squared_distance_to_occupied(grid, window);
  for (int y = region.lo.iy; y <= region.hi.iy; ++y) {
    const double* in = d.data() + static_cast<std::size_t>(y - window.lo.iy) * window.width();
    std::uint8_t* row = out.data() + static_cast<std::size_t>(y) * grid.width();
    for (int x = region.lo.ix; x <= region.hi.ix; ++x) {
      const double v = in[x - window.lo.ix];
      row[x] = v < cap ? static_cast<std::uint8_t>(v) : OccupancyGrid::kClearanceCap;
    }
  }
}

// Every occupied cell lies in the evidence bounds: farther than the reach from them, every cell
// is at the cap; within it, a transform over that box alone is exact.
std::shared_ptr<std::vector<std::uint8_t>> fresh_capped_clearance(const OccupancyGrid& grid) {
  auto out = std::make_shared<std::vector<std::uint8_t>>(cell_count(grid), OccupancyGrid::kClearanceCap);
  if (grid.evidence_bounds().empty()) return out;
  const GridBox near = grown(grid, grid.evidence_bounds(), OccupancyGrid::kClearanceReach);
  write_capped(grid, near, near, *out);
  return out;
}

}  // namespace

std::vector<double> OccupancyGrid::squared_clearance() const {
  return squared_distance_to_occupied(*this, whole(*this));
}

void OccupancyGrid::keep_clearance() {
  static_assert(kClearanceReach * kClearanceReach >= kClearanceCap);
  if (clearance_ && occupancy_changes_.empty()) return;  // current
  if (clearance_) {
    // Values change only within the reach of what changed; they depend on the cells within the
    // reach of those. Redo that, unless redoing everything near the evidence is less work.
    const GridBox changed = grown(*this, occupancy_changes_, kClearanceReach);
    const GridBox window = grown(*this, changed, kClearanceReach);
    if (area(window) < area(grown(*this, evidence_, kClearanceReach))) {
      auto next = clearance_.use_count() == 1 ? std::const_pointer_cast<std::vector<std::uint8_t>>(clearance_)
                                              : std::make_shared<std::vector<std::uint8_t>>(*clearance_);
      write_capped(*this, window, changed, *next);
      clearance_ = std::move(next);
      occupancy_changes_ = {};
      return;
    }
  }
  clearance_ = fresh_capped_clearance(*this);
  occupancy_changes_ = {};
}

std::shared_ptr<const std::vector<std::uint8_t>> OccupancyGrid::capped_clearance() const {
  if (clearance_ && occupancy_changes_.empty()) return clearance_;
  return fresh_capped_clearance(*this);
}

std::vector<std::uint8_t> traversable_cells(const OccupancyGrid& grid, double radius, bool unknown_is_traversable) {
  if (!(std::isfinite(radius) && radius >= 0.0)) {
    throw std::invalid_argument("traversable_cells: radius must be a non-negative number of metres, got " +
                                std::to_string(radius));
  }
  // "Farther than radius": a cell exactly at the radius is blocked, whatever the rounding of
  // radius / resolution.
  const double r_cells = radius / grid.resolution();
  const double r2 = r_cells * r_cells * (1.0 + 1e-9);
  const int w = grid.width();
  std::vector<std::uint8_t> mask(cell_count(grid), 0);
  if (unknown_is_traversable) {  // unknown cells anywhere on the grid may be stood on
    const std::vector<double> d2 = grid.squared_clearance();
    for (int y = 0; y < grid.height(); ++y) {
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        mask[i] = !grid.is_occupied({x, y}) && d2[i] > r2 ? 1 : 0;
      }
    }
    return mask;
  }
  // Only known-free cells, all inside the evidence bounds, can be stood on. Below the cap (and
  // the no-obstacle clearance, below it on grids a few cells wide) the capped clearance answers
  // "farther than the radius" exactly; beyond, the exact transform does.
  const GridBox& box = grid.evidence_bounds();
  if (r2 < OccupancyGrid::kClearanceCap && r2 < no_obstacle_clearance(grid)) {
    const std::shared_ptr<const std::vector<std::uint8_t>> clearance = grid.capped_clearance();
    for (int y = box.lo.iy; y <= box.hi.iy; ++y) {
      const std::size_t row = static_cast<std::size_t>(y) * w;
      for (int x = box.lo.ix; x <= box.hi.ix; ++x) {
        mask[row + x] = grid.is_free({x, y}) && (*clearance)[row + x] > r2 ? 1 : 0;
      }
    }
    return mask;
  }
  const std::vector<double> d2 = squared_distance_to_occupied(grid, box);
  const double* d = d2.data();
  for (int y = box.lo.iy; y <= box.hi.iy; ++y) {
    std::uint8_t* out = mask.data() + static_cast<std::size_t>(y) * w;
    for (int x = box.lo.ix; x <= box.hi.ix; ++x, ++d) out[x] = grid.is_free({x, y}) && *d > r2 ? 1 : 0;
  }
  return mask;
}

std::vector<double> path_distances(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                   GridCell start, double offset_m) {
  check_mask(grid, traversable, "path_distances");
  check_cell(grid, start, "path_distances", "start");
  const int w = grid.width(), h = grid.height();
  std::vector<double> dist(cell_count(grid), kInf);
  const std::size_t s = static_cast<std::size_t>(start.iy) * w + start.ix;
  if (!traversable[s]) return dist;

  // Dijkstra in cell units (steps of 1 and sqrt 2) on buckets one step wide: a cell's
  // neighbours always land in a later bucket, so every cell is final when it is popped.
  BucketQueue open(1.0, kSqrt2);
  std::vector<std::uint32_t> reached;  // each cell once, when it is final
  dist[s] = 0.0;
  open.push(0.0, {static_cast<std::uint32_t>(s), 0.0});
  while (!open.empty()) {
    const BucketQueue::Entry e = open.pop();
    if (e.cost > dist[e.cell]) continue;
    reached.push_back(e.cell);
    const double d = e.cost;
    each_step(static_cast<int>(e.cell % w), static_cast<int>(e.cell / w), w, h, traversable,
              [&](std::size_t n, double len) {
                const double nd = d + len;
                if (nd < dist[n]) {
                  dist[n] = nd;
                  open.push(nd, {static_cast<std::uint32_t>(n), nd});
                }
              });
  }
  const double res = grid.resolution();
  for (const std::uint32_t i : reached) dist[i] = dist[i] * res + offset_m;  // the rest stays inf
  return dist;
}

std::vector<GridCell> plan_path(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                GridCell start, GridCell goal) {
  check_mask(grid, traversable, "plan_path");
  check_cell(grid, start, "plan_path", "start");
  check_cell(grid, goal, "plan_path", "goal");
  const int w = grid.width(), h = grid.height();
  const std::size_t s = static_cast<std::size_t>(start.iy) * w + start.ix;
  const std::size_t g = static_cast<std::size_t>(goal.iy) * w + goal.ix;
  if (!traversable[s] || !traversable[g]) return {};
  if (s == g) return {start};

  // Octile distance: exact on an empty 8-connected grid, so admissible and consistent.
  const auto heuristic = [&](std::size_t i) {
    const int dx = std::abs(static_cast<int>(i % w) - goal.ix), dy = std::abs(static_cast<int>(i / w) - goal.iy);
    return std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy);
  };
  // A* on a bucket queue keyed by f = g + h, a tenth of a step wide. Cells in one bucket come
  // out in no particular f order, so a cell may be expanded again when a better g reaches it
  // (label correcting); the goal's cost is final once its bucket is empty (every cell on a
  // better path would have f below it, hence in that bucket or an earlier one).
  constexpr double kBucketWidth = 0.1;
  std::vector<double> cost(cell_count(grid), kInf);
  std::vector<std::int32_t> parent(cell_count(grid), -1);
  BucketQueue open(kBucketWidth, 2.0 * 2.0 * kSqrt2);  // f grows by at most w + |dh| <= 2 sqrt 2 per step
  cost[s] = 0.0;
  open.push(heuristic(s), {static_cast<std::uint32_t>(s), 0.0});
  std::optional<std::uint64_t> goal_bucket;
  while (!open.empty()) {
    const BucketQueue::Entry e = open.pop();
    if (goal_bucket && open.current_bucket() > *goal_bucket) break;
    if (e.cost > cost[e.cell]) continue;
    if (e.cell == g) {
      goal_bucket = open.current_bucket();
      continue;
    }
    const std::size_t i = e.cell;
    each_step(static_cast<int>(i % w), static_cast<int>(i / w), w, h, traversable, [&](std::size_t n, double len) {
      const double nc = cost[i] + len;
      if (nc < cost[n]) {
        cost[n] = nc;
        parent[n] = static_cast<std::int32_t>(i);
        open.push(nc + heuristic(n), {static_cast<std::uint32_t>(n), nc});
      }
    });
  }
  if (!goal_bucket) return {};
  std::vector<GridCell> path;
  for (std::int64_t i = static_cast<std::int64_t>(g); i >= 0; i = parent[static_cast<std::size_t>(i)]) {
    path.push_back({static_cast<int>(i % w), static_cast<int>(i / w)});
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Frontier> find_frontiers(const OccupancyGrid& grid, std::size_t min_cells) {
  const int w = grid.width(), h = grid.height();
  const auto unknown_at = [&](int x, int y) { return x >= 0 && y >= 0 && x < w && y < h && grid.is_unknown({x, y}); };
  std::vector<std::uint8_t> frontier(cell_count(grid), 0);
  const GridBox& box = grid.evidence_bounds();  // every free cell lies inside
  for (int y = box.lo.iy; y <= box.hi.iy; ++y) {
    for (int x = box.lo.ix; x <= box.hi.ix; ++x) {
      if (grid.is_free({x, y}) &&
          (unknown_at(x + 1, y) || unknown_at(x - 1, y) || unknown_at(x, y + 1) || unknown_at(x, y - 1))) {
        frontier[static_cast<std::size_t>(y) * w + x] = 1;
      }
    }
  }
  // Group 8-connected, seeds in row-major order; cells listed row-major within a group.
  std::vector<Frontier> groups;
  std::vector<std::size_t> stack;
  const auto group_from = [&](std::size_t seed) {
    Frontier group;
    frontier[seed] = 2;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      const int x = static_cast<int>(i % w), y = static_cast<int>(i / w);
      group.cells.push_back({x, y});
      for (const Step& s : kSteps) {
        const int nx = x + s.dx, ny = y + s.dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
        const std::size_t n = static_cast<std::size_t>(ny) * w + nx;
        if (frontier[n] == 1) {
          frontier[n] = 2;
          stack.push_back(n);
        }
      }
    }
    if (group.cells.size() < min_cells) return;
    std::sort(group.cells.begin(), group.cells.end(),
              [](GridCell a, GridCell b) { return a.iy != b.iy ? a.iy < b.iy : a.ix < b.ix; });
    Vec2 sum{0, 0};
    for (GridCell c : group.cells) sum += grid.center_of(c);
    group.centroid = sum / static_cast<double>(group.cells.size());
    groups.push_back(std::move(group));
  };
  for (int y = box.lo.iy; y <= box.hi.iy; ++y) {
    for (int x = box.lo.ix; x <= box.hi.ix; ++x) {
      const std::size_t seed = static_cast<std::size_t>(y) * w + x;
      if (frontier[seed] == 1) group_from(seed);
    }
  }
  return groups;
}

namespace {

bool open_unknown(const OccupancyGrid& grid, GridCell c) {
  if (!grid.contains(c) || !grid.is_unknown(c)) return false;
  for (int dy = -1; dy <= 1; ++dy) {
    for (int dx = -1; dx <= 1; ++dx) {
      const GridCell n{c.ix + dx, c.iy + dy};
      if (grid.contains(n) && grid.is_occupied(n)) return false;
    }
  }
  return true;
}

}  // namespace

std::size_t open_unknown_cells(const OccupancyGrid& grid, const std::vector<GridCell>& frontier, std::size_t max_cells,
                               std::vector<std::uint8_t>& marks, Vec2 around, double radius_m) {
  if (marks.empty()) marks.assign(cell_count(grid), 0);
  if (marks.size() != cell_count(grid)) {
    throw std::invalid_argument("open_unknown_cells: the scratch has " + std::to_string(marks.size()) +
                                " cells, the grid " + std::to_string(cell_count(grid)));
  }
  const bool bounded = std::isfinite(radius_m);
  const double r2 = radius_m * radius_m;
  std::vector<std::size_t> seen;
  std::vector<GridCell> stack;
  const auto visit = [&](GridCell c) {
    if (seen.size() >= max_cells || !open_unknown(grid, c)) return;
    if (bounded && (grid.center_of(c) - around).squaredNorm() > r2) return;
    const std::size_t i = static_cast<std::size_t>(c.iy) * grid.width() + c.ix;
    if (marks[i]) return;
    marks[i] = 1;
    seen.push_back(i);
    stack.push_back(c);
  };
  const auto visit_neighbours = [&](GridCell c) {
    for (GridCell n : {GridCell{c.ix + 1, c.iy}, GridCell{c.ix - 1, c.iy}, GridCell{c.ix, c.iy + 1},
                       GridCell{c.ix, c.iy - 1}}) {
      visit(n);
    }
  };
  for (GridCell c : frontier) visit_neighbours(c);
  while (!stack.empty()) {
    const GridCell c = stack.back();
    stack.pop_back();
    visit_neighbours(c);
  }
  for (std::size_t i : seen) marks[i] = 0;
  return seen.size();
}

}  // namespace cera
