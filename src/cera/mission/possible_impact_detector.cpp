// Possible-Impact-Detector (paper 3.1): rolls the robot's footprint forward along its current
// motion and reports the first obstacle point it would touch.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cera/mission_layer.hpp"
#include "mission/inputs.hpp"

namespace cera {

namespace {

// An obstacle this close is reported even when the robot is not heading for it.
constexpr double kCloseDistanceM = 0.5;

}  // namespace

PossibleImpactDetector::PossibleImpactDetector(RobotFootprint footprint, PossibleImpactConfig config)
    : SpecializedProcessor("possible_impact_detector"), footprint_(footprint), config_(config) {
  check_footprint(footprint_, "PossibleImpactDetector");
  if (!(std::isfinite(config_.horizon_s) && config_.horizon_s > 0.0)) {
    throw std::invalid_argument("PossibleImpactDetector: horizon_s must be positive, got " +
                                std::to_string(config_.horizon_s));
  }
}

cranium::Ports PossibleImpactDetector::ports() const {
  return {{cranium::type_of<ObstacleComplexPercept>()},
          {cranium::type_of<BodyState>(), cranium::type_of<SimpleBehavior>()},
          {cranium::type_of<PossibleImpact>()}};
}

void PossibleImpactDetector::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
  const std::vector<cranium::ItemView> obstacles = mission::inputs_of<ObstacleComplexPercept>(inputs);
  if (obstacles.empty()) return;

  // Everything is put in the robot frame of the latest body state (or of the newest sonar
  // percept when there is none): points sensed a few milliseconds ago move with the robot.
  Pose2 here = obstacles.back()->as<ObstacleComplexPercept>().sensed_from;
  double v = 0.0, w = 0.0;
  if (const std::optional<cranium::ItemView> body = mission::newest_live<BodyState>(ctx)) {
    const BodyState& b = (*body)->as<BodyState>();
    here = b.pose;
    v = b.v;
    w = b.w;
  }
  const std::optional<cranium::ItemView> behavior = mission::newest_live<SimpleBehavior>(ctx);
  const BodyMotion motion = expected_motion(here, v, w, behavior ? &(*behavior)->as<SimpleBehavior>() : nullptr);

  std::vector<RobotPoint> points;
  std::vector<cranium::ItemId> provenance;
  for (const cranium::ItemView& item : obstacles) {
    const ObstacleComplexPercept& o = item->as<ObstacleComplexPercept>();
    for (const RobotPoint& p : o.points) points.push_back(here.to_robot(o.sensed_from.to_odometry(p)));
    provenance.push_back(item->id);
  }
  const ImpactEstimate e = predict_impact(footprint_, points, motion, config_.horizon_s);

  PossibleImpact out;
  out.sensed_from = here;
  if (e.impact_point) {
    out.point = *e.impact_point;
    out.distance_m = footprint_distance(footprint_, *e.impact_point);
    out.time_to_impact_s = e.time_to_impact_s;
    out.approaching = true;
  } else if (e.nearest_point && e.nearest_distance_m <= kCloseDistanceM) {
    out.point = *e.nearest_point;
    out.distance_m = e.nearest_distance_m;
    out.time_to_impact_s = kInf;
    out.approaching = false;
  } else {
    return;
  }
  cranium::PostOptions options;
  options.index = index_at(here.to_odometry(out.point));  // the mission workspace's frame
  options.index.set_time(mission::item_time(*obstacles.back()));
  options.provenance = std::move(provenance);
  ctx.post(out, std::move(options));
}

}  // namespace cera
