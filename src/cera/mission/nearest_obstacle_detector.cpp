// Nearest-Obstacle-Detector (paper 3.1): the sonar echo closest to the robot's body.
#include <cmath>
#include <limits>

#include "cera/mission_layer.hpp"
#include "mission/inputs.hpp"

namespace cera {

namespace {
// Echoes farther than this from the body are no concern of local obstacle monitoring.
constexpr double kReportDistanceM = 2.0;
}  // namespace

NearestObstacleDetector::NearestObstacleDetector(RobotFootprint footprint)
    : SpecializedProcessor("nearest_obstacle_detector"), footprint_(footprint) {
  check_footprint(footprint_, "NearestObstacleDetector");
}

cranium::Ports NearestObstacleDetector::ports() const {
  return {{cranium::type_of<SonarScanPercept>()}, {}, {cranium::type_of<NearestObstacle>()}};
}

void NearestObstacleDetector::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
  // Only the newest scan says where obstacles are now.
  const std::optional<cranium::ItemView> newest = mission::newest_input<SonarScanPercept>(inputs);
  if (!newest) return;
  const SonarScanPercept& scan = (*newest)->as<SonarScanPercept>();

  std::optional<NearestObstacle> nearest;
  for (const SonarScanPercept::Reading& r : scan.readings) {
    if (!r.echo || !std::isfinite(r.range_m) || r.range_m <= 0.0) continue;
    const RobotPoint point(r.sensor_position + r.range_m * unit(r.sensor_heading));
    const double distance = footprint_distance(footprint_, point);
    if (distance > kReportDistanceM || (nearest && distance >= nearest->distance_m)) continue;
    NearestObstacle o;
    o.point = point;
    o.distance_m = distance;
    o.bearing = std::atan2(point.y(), point.x());
    o.sensed_from = scan.sensed_from;
    nearest = o;
  }
  if (!nearest) return;

  cranium::PostOptions options;
  options.index = index_at(scan.sensed_from.to_odometry(nearest->point));  // the mission workspace's frame
  options.index.set_time(mission::item_time(**newest));
  options.provenance = {(*newest)->id};
  ctx.post(*nearest, std::move(options));
}

}  // namespace cera
