// Obstacle aggregator: groups a scan's echo points by place. Neighbouring transducers whose
// echo points are closer than join_distance_m see one obstacle.
#include <algorithm>
#include <cmath>
#include <string>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"
#include "physical/sonar_geometry.hpp"

namespace cera {

ObstacleAggregator::ObstacleAggregator(ObstacleAggregatorConfig config)
    : SpecializedProcessor("obstacle_aggregator"), config_(config) {
  if (!(config_.join_distance_m > 0.0)) {
    physical::bad_input(
        name(), "join_distance_m is " + std::to_string(config_.join_distance_m) + "; expected > 0");
  }
}

cranium::Ports ObstacleAggregator::ports() const {
  return {.inputs = {cranium::type_of<SonarScanPercept>()},
          .queries = {},
          .outputs = {cranium::type_of<ObstacleComplexPercept>()}};
}

namespace {

double bearing_of(const Vec2& p) { return std::atan2(p.y(), p.x()); }

void post_obstacle(cranium::ProcessorContext& ctx, ObstacleComplexPercept obstacle,
                   cranium::TimeMs time, cranium::ItemId scan) {
  const auto& pts = obstacle.points;
  const auto by_norm = [](const Vec2& a, const Vec2& b) { return a.norm() < b.norm(); };
  const auto by_bearing = [](const Vec2& a, const Vec2& b) {
    return bearing_of(a) < bearing_of(b);
  };
  const Vec2 nearest = *std::min_element(pts.begin(), pts.end(), by_norm);
  const Vec2 left = *std::max_element(pts.begin(), pts.end(), by_bearing);
  const Vec2 right = *std::min_element(pts.begin(), pts.end(), by_bearing);
  obstacle.nearest_m = nearest.norm();
  ctx.post(std::move(obstacle),
           physical::post_options(physical::extent_index(nearest, left, right, time), {scan}));
}

}  // namespace

void ObstacleAggregator::process(cranium::ProcessorContext& ctx,
                                 std::span<const cranium::ItemView> inputs) {
  const auto by_time = [](const cranium::ContentItem& item) { return physical::time_of(item); };
  for (const cranium::ItemView& v : physical::in_order(inputs, by_time)) {
    const SonarScanPercept& scan = v->as<SonarScanPercept>();
    std::vector<SonarScanPercept::Reading> readings = scan.readings;
    std::stable_sort(readings.begin(), readings.end(),
                     [](const auto& a, const auto& b) { return a.transducer < b.transducer; });

    // walk the echoes in transducer order; a missing echo, a transducer gap or a jump of
    // join_distance_m or more starts a new obstacle
    ObstacleComplexPercept current;
    current.sensed_from = scan.sensed_from;
    const auto flush = [&] {
      if (!current.points.empty())
        post_obstacle(ctx, std::move(current), physical::time_of(*v), v->id);
      current = {};
      current.sensed_from = scan.sensed_from;
    };
    for (const SonarScanPercept::Reading& r : readings) {
      if (!r.echo) {
        flush();
        continue;
      }
      const RobotPoint point = physical::reading_point(r);
      if (!current.points.empty() &&
          (r.transducer != current.transducers.back() + 1 ||
           (point - current.points.back()).norm() >= config_.join_distance_m)) {
        flush();
      }
      current.points.push_back(point);
      current.transducers.push_back(r.transducer);
    }
    flush();
  }
}

}  // namespace cera
