// The avoidance reflex (paper 3.1): watches the Nearest-Obstacle-Detector and the
// Possible-Impact-Detector (mission layer, linked down) and makes a high-priority avoidance
// behavior only when an obstacle is close AND the robot is approaching it, not when it is
// already steering away.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"
#include "physical/proximity.hpp"

namespace cera {

namespace {
// Forward speeds below this are standing still (odometry noise).
constexpr double kMovingSpeed = 0.05;
}  // namespace

AvoidanceReflex::AvoidanceReflex(AvoidanceReflexConfig config)
    : SpecializedProcessor("avoidance_reflex"), config_(config) {
  if (!(config_.trigger_distance_m > 0.0 && config_.max_time_to_impact_s >= 0.0 &&
        config_.turn_deg >= 0.0 && config_.refractory_ms >= 0)) {
    physical::bad_input(name(),
                        "config needs trigger_distance_m > 0, max_time_to_impact_s >= 0, "
                        "turn_deg >= 0 and refractory_ms >= 0");
  }
}

cranium::Ports AvoidanceReflex::ports() const {
  return {.inputs = {cranium::type_of<NearestObstacle>(), cranium::type_of<PossibleImpact>()},
          .queries = {cranium::type_of<BodyState>()},
          .outputs = {cranium::type_of<SimpleBehavior>()}};
}

void AvoidanceReflex::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView>) {
  const cranium::TimeMs now = ctx.now();
  if (now - last_ms_ < config_.refractory_ms) return;

  // the situation now: the newest obstacle percepts that are still recent
  const std::optional<cranium::ItemView> nearest = physical::recent<NearestObstacle>(ctx);
  const std::optional<cranium::ItemView> impact = physical::recent<PossibleImpact>(ctx);
  const std::optional<cranium::ItemView> body = physical::latest_body_state(ctx);

  std::optional<cranium::ItemView> trigger;  // the obstacle that is close and approached
  double bearing = 0.0;
  if (impact) {
    const PossibleImpact& i = (*impact)->as<PossibleImpact>();
    if (i.approaching && i.time_to_impact_s <= config_.max_time_to_impact_s &&
        i.distance_m <= config_.trigger_distance_m) {
      trigger = impact;
      bearing = std::atan2(i.point.y(), i.point.x());
    }
  }
  // The nearest obstacle stands in only when there is no impact estimate: an estimate that
  // says "not approaching" (a wall alongside) is the better judge.
  if (!trigger && !impact && nearest && body) {
    const NearestObstacle& n = (*nearest)->as<NearestObstacle>();
    if (n.distance_m <= config_.trigger_distance_m && physical::in_the_way(n.point) &&
        (*body)->as<BodyState>().v > kMovingSpeed) {
      trigger = nearest;
      bearing = n.bearing;
    }
  }
  if (!trigger) return;

  SimpleBehavior b;
  b.kind = SimpleBehaviorKind::avoid_obstacle;
  b.priority = BehaviorPriority::avoidance;
  b.turn_rad = physical::turn_away_from(bearing, deg_to_rad(config_.turn_deg));
  b.stimulus_ms = physical::time_of(**trigger);
  std::vector<cranium::ItemId> provenance{(*trigger)->id};
  if (body) provenance.push_back((*body)->id);
  const cranium::ContextIndex index =
      physical::place_index({0.0, 0.0, b.turn_rad});  // turned in place
  ctx.post(std::move(b), physical::post_options(index, std::move(provenance), 1.0));
  last_ms_ = now;
}

}  // namespace cera
