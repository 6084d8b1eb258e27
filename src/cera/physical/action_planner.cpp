// The action planner (paper 2.2, 3.1): a simple behavior -> the sequence of atomic actions
// (rotate in place, move straight) that completes it. Every angle of an atomic action is
// relative to the robot's pose at planning, which the action preprocessor records.
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "cera/physical_layer.hpp"
#include "physical/physical_support.hpp"

namespace cera {

ActionPlanner::ActionPlanner(ActionPlannerConfig config)
    : SpecializedProcessor("action_planner"), config_(config) {
  if (!(config_.rotate_threshold_deg >= 0.0 && config_.cruise_speed > 0.0 &&
        config_.approach_gain > 0.0 && config_.min_speed > 0.0 &&
        config_.min_speed <= config_.cruise_speed && config_.turn_rate > 0.0)) {
    physical::bad_input(
        name(),
        "config needs rotate_threshold_deg >= 0, cruise_speed > 0, approach_gain > 0, "
        "0 < min_speed <= cruise_speed and turn_rate > 0");
  }
}

cranium::Ports ActionPlanner::ports() const {
  return {.inputs = {cranium::type_of<SimpleBehavior>()},
          .queries = {cranium::type_of<BodyState>()},
          .outputs = {cranium::type_of<AtomicAction>()}};
}

namespace {

struct Step {
  AtomicAction action;
  Pose2 after;  // the place after the action, robot frame at planning (its I-index)
};

Step rotate(double angle, double rate, const Pose2& from) {
  Step s;
  s.action.kind = AtomicActionKind::rotate_in_place;
  s.action.angle_rad = angle;
  s.action.speed = rate;
  s.after = {from.x, from.y, angle};
  return s;
}

Step move(double distance, double heading, double speed, const Pose2& from) {
  Step s;
  s.action.kind = AtomicActionKind::move_straight;
  s.action.distance_m = distance;
  s.action.angle_rad = heading;
  s.action.speed = speed;
  const Vec2 end = from.position() + distance * unit(heading);
  s.after = {end.x(), end.y(), heading};
  return s;
}

}  // namespace

void ActionPlanner::process(cranium::ProcessorContext& ctx,
                            std::span<const cranium::ItemView> inputs) {
  const std::optional<cranium::ItemView> body = physical::latest_body_state(ctx);
  const Pose2 pose = body ? (*body)->as<BodyState>().pose : Pose2{};

  // highest activation first: the workspace hands them over that way
  for (const cranium::ItemView& v : inputs) {
    const SimpleBehavior& b = v->as<SimpleBehavior>();
    const double preferred = b.speed > 0.0 ? b.speed : config_.cruise_speed;
    const Pose2 origin{};
    std::vector<Step> steps;
    switch (b.kind) {
      case SimpleBehaviorKind::go_to: {
        if (!std::isfinite(b.target.x()) || !std::isfinite(b.target.y())) {
          physical::bad_input(name(), "simple_behavior #" + std::to_string(v->id) +
                                          " is a go_to with a non-finite target; expected a point");
        }
        const Vec2 p = pose.from_parent(b.target);  // robot frame now
        const double d = p.norm();
        const double bearing = d > 0.0 ? std::atan2(p.y(), p.x()) : 0.0;
        const double speed =
            std::max(config_.min_speed, std::min(preferred, config_.approach_gain * d));
        if (std::abs(bearing) > deg_to_rad(config_.rotate_threshold_deg)) {
          steps.push_back(rotate(bearing, config_.turn_rate, origin));
          steps.push_back(move(d, bearing, speed, steps.back().after));
        } else {
          steps.push_back(move(d, bearing, speed, origin));
        }
        break;
      }
      case SimpleBehaviorKind::evade_bump:
        // back_off_m is the distance to reverse (negative: forward), heading unchanged
        steps.push_back(move(-b.back_off_m, 0.0, preferred, origin));
        steps.push_back(rotate(b.turn_rad, config_.turn_rate, steps.back().after));
        break;
      case SimpleBehaviorKind::avoid_obstacle:
        // back off an obstacle a turn in place would sweep into (then the behavior it
        // interrupted turns), or turn away from one being driven at
        if (b.back_off_m != 0.0) {
          steps.push_back(move(-b.back_off_m, 0.0, preferred, origin));
          if (b.turn_rad != 0.0) steps.push_back(rotate(b.turn_rad, config_.turn_rate, steps.back().after));
        } else {
          steps.push_back(rotate(b.turn_rad, config_.turn_rate, origin));
        }
        break;
      case SimpleBehaviorKind::stop: {
        Step s;
        s.action.kind = AtomicActionKind::stop;
        steps.push_back(s);
        break;
      }
    }

    const int count = static_cast<int>(steps.size());
    for (int i = 0; i < count; ++i) {
      Step& s = steps[static_cast<std::size_t>(i)];
      s.action.step = i;
      s.action.steps = count;
      s.action.behavior = v->id;
      s.action.priority = b.priority;
      s.action.stimulus_ms = b.stimulus_ms;
      // provenance: the behavior and the body state the angles are relative to
      std::vector<cranium::ItemId> provenance{v->id};
      if (body) provenance.push_back((*body)->id);
      const cranium::ContextIndex index = physical::place_index(s.after);
      ctx.post(std::move(s.action),
               physical::post_options(index, std::move(provenance), v->salience));
    }
  }
}

}  // namespace cera
