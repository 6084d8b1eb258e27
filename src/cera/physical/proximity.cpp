#include "physical/proximity.hpp"

#include <algorithm>
#include <bit>
#include <cstdint>
#include <cmath>

#include "physical/physical_support.hpp"

namespace cera::physical {

RecentObstacles recent_obstacles(const cranium::ProcessorContext& ctx, const Pose2& here) {
  // only the recent ones are copied out (newest first), then taken oldest first (ids grow
  // with commit order)
  const cranium::TimeMs now = ctx.now();
  std::vector<cranium::ItemView> items = ctx.items_since<ObstacleComplexPercept>(now - kRecentObstacleMs);
  std::reverse(items.begin(), items.end());
  RecentObstacles out;
  std::size_t total = 0;
  for (const cranium::ItemView& v : items) total += v->as<ObstacleComplexPercept>().points.size();
  out.points.reserve(total);
  out.sources.reserve(total);
  // here.to_robot(o.sensed_from.to_odometry(p)), each pose's cosine and sine taken once
  const double here_c = std::cos(here.theta), here_s = std::sin(here.theta);
  // a scan's percepts share its pose: its cosine and sine are taken again only when its angle
  // changes (bit for bit: -0 and 0 have sines of different sign)
  bool have = false;
  std::uint64_t theta_bits = 0;
  double c = 0.0, s = 0.0;
  for (const cranium::ItemView& v : items) {
    const ObstacleComplexPercept& o = v->as<ObstacleComplexPercept>();
    const auto bits = std::bit_cast<std::uint64_t>(o.sensed_from.theta);
    if (!have || bits != theta_bits) {
      have = true;
      theta_bits = bits;
      c = std::cos(o.sensed_from.theta);
      s = std::sin(o.sensed_from.theta);
    }
    for (const RobotPoint& p : o.points) {
      out.points.push_back(RobotPoint(here.from_parent(o.sensed_from.to_parent(p, c, s), here_c, here_s)));
      out.sources.push_back(v);
    }
  }
  return out;
}

ObstaclesAhead obstacle_ahead(const RobotFootprint& footprint, std::span<const RobotPoint> points) {
  ObstaclesAhead out;
  const auto keep = [](std::optional<double>& nearest, double d) {
    if (!nearest || d < *nearest) nearest = d;
  };
  for (const RobotPoint& p : points) {
    if (!in_the_way(p)) continue;
    const double d = footprint_distance(footprint, p);
    keep(out.lane_m, d);
    if (std::abs(p.y()) <= footprint.half_width_m) keep(out.path_m, d);
  }
  return out;
}

}  // namespace cera::physical
