#include "cera/occupancy_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cera {

namespace {

// Grids beyond this many cells are a configuration mistake (a 40 m map at 1 mm), not a map.
constexpr std::size_t kMaxCells = std::size_t{1} << 26;

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

std::string cell_text(GridCell c) { return "(" + std::to_string(c.ix) + ", " + std::to_string(c.iy) + ")"; }

}  // namespace

OccupancyGrid::OccupancyGrid(Vec2 origin, int width, int height, double resolution)
    : origin_(origin), width_(width), height_(height), resolution_(resolution) {
  if (width <= 0 || height <= 0) {
    throw std::invalid_argument("OccupancyGrid: width and height must be positive, got " + std::to_string(width) +
                                " x " + std::to_string(height));
  }
  if (static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > kMaxCells) {
    throw std::invalid_argument("OccupancyGrid: " + std::to_string(width) + " x " + std::to_string(height) +
                                " cells is more than the " + std::to_string(kMaxCells) + " allowed");
  }
  if (!(std::isfinite(resolution) && resolution > 0.0)) {
    throw std::invalid_argument("OccupancyGrid: resolution must be a positive number of metres, got " +
                                std::to_string(resolution));
  }
  if (!std::isfinite(origin.x()) || !std::isfinite(origin.y())) {
    throw std::invalid_argument("OccupancyGrid: origin must be finite");
  }
  cells_.assign(static_cast<std::size_t>(width) * static_cast<std::size_t>(height), 0.0f);
  set_thresholds(0.35, 0.65, 6.0f);
}

void OccupancyGrid::add_evidence(GridCell c, float delta) {
  if (!contains(c)) {
    throw std::out_of_range("OccupancyGrid::add_evidence: cell " + cell_text(c) + " is outside the " +
                            std::to_string(width_) + " x " + std::to_string(height_) + " grid");
  }
  if (!std::isfinite(delta)) throw std::invalid_argument("OccupancyGrid::add_evidence: evidence must be finite");
  float& cell = cells_[index(c)];
  const bool was_occupied = cell > occupied_log_odds_;
  cell = std::clamp(cell + delta, -clamp_, clamp_);
  if (clearance_ && was_occupied != (cell > occupied_log_odds_)) mark_occupancy_change(c);
  if (evidence_.empty()) {
    evidence_ = {c, c};
  } else {
    evidence_.lo = {std::min(evidence_.lo.ix, c.ix), std::min(evidence_.lo.iy, c.iy)};
    evidence_.hi = {std::max(evidence_.hi.ix, c.ix), std::max(evidence_.hi.iy, c.iy)};
  }
}

void OccupancyGrid::mark_occupancy_change(GridCell c) {
  if (occupancy_changes_.empty()) {
    occupancy_changes_ = {c, c};
    return;
  }
  occupancy_changes_.lo = {std::min(occupancy_changes_.lo.ix, c.ix), std::min(occupancy_changes_.lo.iy, c.iy)};
  occupancy_changes_.hi = {std::max(occupancy_changes_.hi.ix, c.ix), std::max(occupancy_changes_.hi.iy, c.iy)};
}

double OccupancyGrid::probability(GridCell c) const {
  return 1.0 - 1.0 / (1.0 + std::exp(static_cast<double>(log_odds(c))));
}

void OccupancyGrid::set_thresholds(double free_probability, double occupied_probability, float clamp) {
  // Unknown (log-odds 0, probability 0.5) must lie strictly between the two classes.
  if (!(free_probability > 0.0 && free_probability < 0.5 && occupied_probability > 0.5 &&
        occupied_probability < 1.0)) {
    throw std::invalid_argument("OccupancyGrid::set_thresholds: expected 0 < free < 0.5 < occupied < 1, got free " +
                                std::to_string(free_probability) + ", occupied " +
                                std::to_string(occupied_probability));
  }
  const float free_lo = logit(free_probability);
  const float occupied_lo = logit(occupied_probability);
  // A clamp inside the thresholds would make a class unreachable.
  if (!(std::isfinite(clamp) && clamp > -free_lo && clamp > occupied_lo)) {
    throw std::invalid_argument("OccupancyGrid::set_thresholds: clamp " + std::to_string(clamp) +
                                " must exceed the thresholds' log-odds (" + std::to_string(-free_lo) + ", " +
                                std::to_string(occupied_lo) + ")");
  }
  free_log_odds_ = free_lo;
  occupied_log_odds_ = occupied_lo;
  clamp_ = clamp;
  for (int y = evidence_.lo.iy; y <= evidence_.hi.iy; ++y) {  // outside the bounds every cell is 0
    float* row = cells_.data() + index({0, y});
    for (int x = evidence_.lo.ix; x <= evidence_.hi.ix; ++x) row[x] = std::clamp(row[x], -clamp_, clamp_);
  }
  clearance_.reset();  // any cell may have changed class
  occupancy_changes_ = {};
}

OccupancyGrid OccupancyGrid::crop(GridCell lo, GridCell hi) const {
  const int x0 = std::max(lo.ix, 0), y0 = std::max(lo.iy, 0);
  const int x1 = std::min(hi.ix, width_ - 1), y1 = std::min(hi.iy, height_ - 1);
  if (x0 > x1 || y0 > y1) {
    throw std::invalid_argument("OccupancyGrid::crop: cells " + cell_text(lo) + " to " + cell_text(hi) +
                                " leave nothing of the " + std::to_string(width_) + " x " + std::to_string(height_) +
                                " grid");
  }
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  // A one-cell grid made the crop's size: its cells are written once each below, not zeroed
  // first (resize's zeros are a memset, where inserting copies of 0.0f is not).
  OccupancyGrid out(origin_ + Vec2{x0 * resolution_, y0 * resolution_}, 1, 1, resolution_);
  out.width_ = w;
  out.height_ = h;
  out.free_log_odds_ = free_log_odds_;
  out.occupied_log_odds_ = occupied_log_odds_;
  out.clamp_ = clamp_;
  // Only the rows and columns that can hold evidence need copying: the rest is 0 in both.
  const GridBox kept{{std::max(x0, evidence_.lo.ix), std::max(y0, evidence_.lo.iy)},
                     {std::min(x1, evidence_.hi.ix), std::min(y1, evidence_.hi.iy)}};
  std::vector<float>& cells = out.cells_;
  if (kept.empty()) {
    cells.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0f);
    return out;
  }
  cells.clear();
  cells.reserve(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  cells.resize(cells.size() + static_cast<std::size_t>(kept.lo.iy - y0) * w);  // rows above
  for (int y = kept.lo.iy; y <= kept.hi.iy; ++y) {
    const auto row = cells_.begin() + static_cast<std::ptrdiff_t>(index({kept.lo.ix, y}));
    cells.resize(cells.size() + static_cast<std::size_t>(kept.lo.ix - x0));
    cells.insert(cells.end(), row, row + kept.width());
    cells.resize(cells.size() + static_cast<std::size_t>(x1 - kept.hi.ix));
  }
  cells.resize(cells.size() + static_cast<std::size_t>(y1 - kept.hi.iy) * w);  // rows below
  out.evidence_ = {{kept.lo.ix - x0, kept.lo.iy - y0}, {kept.hi.ix - x0, kept.hi.iy - y0}};
  // A current kept clearance holds for the crop too when every cell with evidence (every
  // occupied one) is inside it.
  if (clearance_ && occupancy_changes_.empty() && kept == evidence_) {
    auto part = std::make_shared<std::vector<std::uint8_t>>();
    part->reserve(out.cells_.size());
    for (int y = y0; y <= y1; ++y) {
      const auto row = clearance_->begin() + static_cast<std::ptrdiff_t>(index({x0, y}));
      part->insert(part->end(), row, row + w);
    }
    out.clearance_ = std::move(part);
  }
  return out;
}

std::size_t OccupancyGrid::free_cell_count() const {
  std::size_t count = 0;
  for (int y = evidence_.lo.iy; y <= evidence_.hi.iy; ++y) {
    const float* row = cells_.data() + index({0, y});
    for (int x = evidence_.lo.ix; x <= evidence_.hi.ix; ++x) count += row[x] < free_log_odds_ ? 1 : 0;
  }
  return count;
}

}  // namespace cera
