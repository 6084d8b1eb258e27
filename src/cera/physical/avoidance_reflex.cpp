// The avoidance reflex (paper 2.2, 3.1): a reactive processor of the physical layer. It watches
// the sonar obstacle complex percepts, rolls the body's outline forward along its current
// motion, and makes a high-priority avoidance simple behavior only when an obstacle is close
// AND the robot is approaching it, not when it is already steering away. It closes inside the
// physical workspace (loop (a)); the mission layer's obstacle detectors make the same judgement
// for mission percepts, with the same code (cera/body.hpp).
// Driving, it turns away from the obstacle. Turning in place (a go_to facing its next waypoint
// beside a wall), a body corner sweeping towards the obstacle is what approaches it: turning
// back would only undo the turn that the behavior needs and will start again, so the robot
// backs straight off the obstacle until the rest of the turn clears it, then its behavior goes
// on. Only when no such back-off is free does it turn away.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"
#include "physical/proximity.hpp"

namespace cera {

namespace {

// The straight move (robot frame: x, negative = reversing) away from `impact` after which the
// rest of the turn in place `turn` keeps the body outline `clearance_m` off every point, and the
// move itself touches none; none when no move within max_back_off_m does.
std::optional<double> back_off_for_turn(const AvoidanceReflexConfig& c, std::span<const RobotPoint> points,
                                        const BodyMotion& turn, const RobotPoint& impact) {
  const double direction = impact.x() >= 0.0 ? -1.0 : 1.0;  // away from it along the heading
  // how far the straight move is free (the horizon: at most max_back_off_m)
  const BodyMotion straight{direction * c.back_off_speed, 0.0, 0.0};
  const ImpactEstimate blocked = predict_impact(c.footprint, points, straight, c.max_back_off_m / c.back_off_speed);
  const double free_m = blocked.impact_point ? blocked.time_to_impact_s * c.back_off_speed - c.turn_clearance_m
                                             : c.max_back_off_m;
  const RobotFootprint wide{c.footprint.front_m + c.turn_clearance_m, c.footprint.rear_m + c.turn_clearance_m,
                            c.footprint.half_width_m + c.turn_clearance_m};
  // the whole rest of the turn (a turn of unknown end: as far as the reflex looks ahead)
  const double turn_s = turn.turning() ? std::abs(turn.turn) / turn.turn_rate : c.horizon_s;
  constexpr double kStepM = 0.02;
  std::vector<RobotPoint> moved(points.size(), RobotPoint(0.0, 0.0));
  for (double d = kStepM; d <= free_m + 1e-9; d += kStepM) {
    bool clear = true;
    for (std::size_t i = 0; i < points.size() && clear; ++i) {
      moved[i] = RobotPoint(points[i].x() - direction * d, points[i].y());
      // a point within the clearance of the outline there would still be in the way
      clear = footprint_distance(wide, moved[i]) > 0.0;
    }
    if (clear && !predict_impact(wide, moved, turn, turn_s).impact_point) return direction * d;
  }
  return std::nullopt;
}

}  // namespace

AvoidanceReflex::AvoidanceReflex(AvoidanceReflexConfig config)
    : SpecializedProcessor("avoidance_reflex"), config_(config) {
  check_footprint(config_.footprint, "avoidance_reflex");
  if (!(config_.trigger_distance_m > 0.0 && config_.max_time_to_impact_s >= 0.0 && config_.horizon_s > 0.0 &&
        std::isfinite(config_.horizon_s) && config_.turn_deg >= 0.0 && config_.refractory_ms >= 0 &&
        config_.turn_clearance_m >= 0.0 && config_.back_off_speed > 0.0 && config_.max_back_off_m >= 0.0 &&
        std::isfinite(config_.max_back_off_m))) {
    physical::bad_input(name(),
                        "config needs trigger_distance_m > 0, max_time_to_impact_s >= 0, horizon_s > 0, "
                        "turn_deg >= 0, refractory_ms >= 0, turn_clearance_m >= 0, back_off_speed > 0 and "
                        "finite max_back_off_m >= 0");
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
  std::optional<double> back_off;  // robot frame x of the move, when the turn in place is the threat
  if (turning_in_place(state.v, state.w)) back_off = back_off_for_turn(config_, obstacles.points, motion, *e.impact_point);
  if (back_off) {
    b.back_off_m = -*back_off;  // the distance to reverse (negative: forward), as evade_bump's
    b.speed = config_.back_off_speed;
  } else {
    b.turn_rad = physical::turn_away_from(std::atan2(e.impact_point->y(), e.impact_point->x()), deg_to_rad(config_.turn_deg));
  }
  b.stimulus_ms = physical::time_of(*threat);  // the scan that showed the threat
  b.planned_from = here;
  std::vector<cranium::ItemId> provenance{threat->id, (*body)->id};
  // where it ends: backed off, or turned in place
  const cranium::ContextIndex index = physical::place_index({back_off.value_or(0.0), 0.0, b.turn_rad});
  ctx.post(std::move(b), physical::post_options(index, std::move(provenance), 1.0));
  last_ms_ = now;
}

}  // namespace cera
