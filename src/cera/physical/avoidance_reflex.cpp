// The avoidance reflex (paper 2.2, 3.1): a reactive processor of the physical layer. It watches
// the sonar obstacle complex percepts, rolls the body's outline forward along its current
// motion, and makes a high-priority avoidance simple behavior only when an obstacle is close
// AND the robot is approaching it, not when it is already steering away. It closes inside the
// physical workspace (loop (a)); the mission layer's obstacle detectors make the same judgement
// for mission percepts, with the same code (cera/body.hpp).
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"
#include "physical/proximity.hpp"

namespace cera {

AvoidanceReflex::AvoidanceReflex(AvoidanceReflexConfig config)
    : SpecializedProcessor("avoidance_reflex"), config_(config) {
  check_footprint(config_.footprint, "avoidance_reflex");
  if (!(config_.trigger_distance_m > 0.0 && config_.max_time_to_impact_s >= 0.0 && config_.horizon_s > 0.0 &&
        std::isfinite(config_.horizon_s) && config_.turn_deg >= 0.0 && config_.refractory_ms >= 0)) {
    physical::bad_input(name(),
                        "config needs trigger_distance_m > 0, max_time_to_impact_s >= 0, horizon_s > 0, "
                        "turn_deg >= 0 and refractory_ms >= 0");
  }
}

cranium::Ports AvoidanceReflex::ports() const {
  return {.inputs = {cranium::type_of<ObstacleComplexPercept>()},
          .queries = {cranium::type_of<BodyState>(), cranium::type_of<SimpleBehavior>()},
          .outputs = {cranium::type_of<SimpleBehavior>()}};
}

void AvoidanceReflex::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView>) {
  const cranium::TimeMs now = ctx.now();
  if (now - last_ms_ < config_.refractory_ms) return;

  // the situation now: the recent scans' obstacles in the robot frame of the latest body state
  const std::optional<cranium::ItemView> body = physical::latest_body_state(ctx);
  if (!body) return;  // no pose, no motion: nothing to predict
  const BodyState& state = (*body)->as<BodyState>();
  const Pose2 here = state.pose;
  const physical::RecentObstacles obstacles = physical::recent_obstacles(ctx, here);
  if (obstacles.points.empty()) return;
  const std::optional<cranium::ItemView> behavior = ctx.newest<SimpleBehavior>();
  const BodyMotion motion =
      expected_motion(here, state.v, state.w, behavior ? &(*behavior)->as<SimpleBehavior>() : nullptr);
  const ImpactEstimate e = predict_impact(config_.footprint, obstacles.points, motion, config_.horizon_s);
  if (!e.impact_point || e.time_to_impact_s > config_.max_time_to_impact_s ||
      footprint_distance(config_.footprint, *e.impact_point) > config_.trigger_distance_m) {
    return;
  }
  const cranium::ItemView& threat = obstacles.sources[e.impact_index];

  SimpleBehavior b;
  b.kind = SimpleBehaviorKind::avoid_obstacle;
  b.priority = BehaviorPriority::avoidance;
  b.turn_rad = physical::turn_away_from(std::atan2(e.impact_point->y(), e.impact_point->x()), deg_to_rad(config_.turn_deg));
  b.stimulus_ms = physical::time_of(*threat);  // the scan that showed the threat
  b.planned_from = here;
  std::vector<cranium::ItemId> provenance{threat->id, (*body)->id};
  const cranium::ContextIndex index = physical::place_index({0.0, 0.0, b.turn_rad});  // turned in place
  ctx.post(std::move(b), physical::post_options(index, std::move(provenance), 1.0));
  last_ms_ = now;
}

}  // namespace cera
