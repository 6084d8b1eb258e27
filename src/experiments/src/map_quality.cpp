// The robot's map against the ground truth (metrics.hpp): false free, false occupied, accuracy;
// and dead reckoning against the true pose.
#include <algorithm>
#include <cmath>

#include "experiments/metrics.hpp"

namespace experiments {

using TruthCell = robots::GroundTruthGrid::Cell;

MapQualityMeter::MapQualityMeter(robots::GroundTruthGrid fine_truth, robots::Pose2D start)
    : truth_(std::move(fine_truth)), odometry_origin_{start.x, start.y, start.theta} {}

MapQuality MapQualityMeter::measure(const cera::OccupancyGrid& map, std::vector<MapCellVerdict>* verdicts) const {
  const double res = map.resolution();
  // An occupied cell is right when an obstacle lies within this many truth cells of its centre.
  const int reach = static_cast<int>(std::ceil(res / truth_.cell_size));
  const auto truth_at = [&](const cera::Vec2& world) -> std::optional<std::pair<int, int>> {
    return truth_.cell_of(world.x(), world.y());
  };
  const auto obstacle_near = [&](std::pair<int, int> c) {
    for (int iy = std::max(0, c.second - reach); iy <= std::min(truth_.height - 1, c.second + reach); ++iy) {
      for (int ix = std::max(0, c.first - reach); ix <= std::min(truth_.width - 1, c.first + reach); ++ix) {
        if (truth_.at(ix, iy) == TruthCell::occupied) return true;
      }
    }
    return false;
  };

  MapQuality q;
  std::size_t right = 0, false_free = 0, false_occupied = 0;
  if (verdicts) verdicts->assign(static_cast<std::size_t>(map.width()) * map.height(), MapCellVerdict::unknown);
  for (int iy = 0; iy < map.height(); ++iy) {
    for (int ix = 0; ix < map.width(); ++ix) {
      const cera::GridCell cell{ix, iy};
      const bool free = map.is_free(cell);
      if (!free && !map.is_occupied(cell)) continue;
      const std::optional<std::pair<int, int>> t = truth_at(odometry_origin_.to_parent(map.center_of(cell)));
      MapCellVerdict v;
      if (free) {
        v = t && truth_.at(t->first, t->second) == TruthCell::reachable ? MapCellVerdict::right_free : MapCellVerdict::false_free;
      } else {
        v = t && obstacle_near(*t) ? MapCellVerdict::right_occupied : MapCellVerdict::false_occupied;
      }
      if (v == MapCellVerdict::false_free) ++false_free;
      else if (v == MapCellVerdict::false_occupied) ++false_occupied;
      else ++right;
      if (verdicts) (*verdicts)[static_cast<std::size_t>(iy) * map.width() + ix] = v;
    }
  }
  q.known_cells = right + false_free + false_occupied;
  q.false_free_m2 = static_cast<double>(false_free) * res * res;
  q.false_occupied_m2 = static_cast<double>(false_occupied) * res * res;
  if (q.known_cells > 0) q.accuracy = static_cast<double>(right) / static_cast<double>(q.known_cells);
  return q;
}

void OdometryError::observe(const cera::Pose2& odometry, robots::Pose2D truth) {
  const cera::Vec2 believed = origin_.to_parent(odometry.position());
  final_m_ = std::hypot(believed.x() - truth.x, believed.y() - truth.y);
  max_m_ = std::max(max_m_, final_m_);
}

}  // namespace experiments
