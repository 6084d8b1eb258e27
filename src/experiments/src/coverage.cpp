#include "experiments/metrics.hpp"

namespace experiments {

CoverageMeter::CoverageMeter(const robots::GroundTruthGrid& truth, robots::Pose2D start) {
  const cera::Pose2 odometry_origin{start.x, start.y, start.theta};  // the odometry frame in the world
  cells_.reserve(truth.reachable_count);
  for (int iy = 0; iy < truth.height; ++iy) {
    for (int ix = 0; ix < truth.width; ++ix) {
      if (truth.at(ix, iy) != robots::GroundTruthGrid::Cell::reachable) continue;
      const cera::Vec2 centre{truth.origin_x + (ix + 0.5) * truth.cell_size, truth.origin_y + (iy + 0.5) * truth.cell_size};
      cells_.push_back(odometry_origin.from_parent(centre));
    }
  }
  area_m2_ = static_cast<double>(cells_.size()) * truth.cell_size * truth.cell_size;
}

double CoverageMeter::measure(const cera::OccupancyGrid& map) const {
  if (cells_.empty()) return 0.0;
  std::size_t known_free = 0;
  for (const cera::Vec2& p : cells_) {
    const std::optional<cera::GridCell> c = map.cell_at(p);
    if (c && map.is_free(*c)) ++known_free;
  }
  return static_cast<double>(known_free) / static_cast<double>(cells_.size());
}

std::optional<double> time_to_coverage(std::span<const CoverageSample> samples, double fraction) {
  for (const CoverageSample& s : samples) {
    if (s.coverage >= fraction) return s.time_s;
  }
  return std::nullopt;
}

}  // namespace experiments
