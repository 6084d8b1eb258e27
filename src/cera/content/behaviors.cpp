#include "cera/behaviors.hpp"

#include "content/json_fields.hpp"

namespace cera {

using detail::write_vec;

std::string_view to_string(BehaviorPriority p) {
  switch (p) {
    case BehaviorPriority::mission: return "mission";
    case BehaviorPriority::avoidance: return "avoidance";
    case BehaviorPriority::reflex: return "reflex";
  }
  return "?";
}

std::string_view to_string(SimpleBehaviorKind k) {
  switch (k) {
    case SimpleBehaviorKind::go_to: return "go_to";
    case SimpleBehaviorKind::evade_bump: return "evade_bump";
    case SimpleBehaviorKind::avoid_obstacle: return "avoid_obstacle";
    case SimpleBehaviorKind::stop: return "stop";
  }
  return "?";
}

std::string_view to_string(MissionBehaviorKind k) {
  switch (k) {
    case MissionBehaviorKind::explore_towards: return "explore_towards";
  }
  return "?";
}

std::string_view to_string(BehaviorOutcome o) {
  switch (o) {
    case BehaviorOutcome::started: return "started";
    case BehaviorOutcome::completed: return "completed";
    case BehaviorOutcome::aborted: return "aborted";
    case BehaviorOutcome::preempted: return "preempted";
    case BehaviorOutcome::failed: return "failed";
  }
  return "?";
}

void SimpleBehavior::describe(cranium::JsonWriter& out) const {
  out.field("kind", to_string(kind)).field("priority", to_string(priority));
  if (kind == SimpleBehaviorKind::go_to) write_vec(out, "target", target);
  out.field("speed", speed);
  if (back_off_m != 0.0) out.field("back_off", back_off_m);
  if (turn_rad != 0.0) out.field("turn", turn_rad);
  if (mission_behavior != 0) out.field("mission_behavior", mission_behavior);
  if (stimulus_ms >= 0) out.field("stimulus", stimulus_ms);
}

void MissionBehavior::describe(cranium::JsonWriter& out) const {
  out.field("kind", to_string(kind));
  write_vec(out, "target", target);
  out.field("from_attention", from_attention);
}

void BehaviorStatus::describe(cranium::JsonWriter& out) const {
  out.field("behavior", behavior).field("kind", to_string(kind)).field("outcome", to_string(outcome));
  if (mission_behavior != 0) out.field("mission_behavior", mission_behavior);
}

void MissionStatus::describe(cranium::JsonWriter& out) const {
  out.field("mission_behavior", mission_behavior).field("outcome", to_string(outcome));
  write_vec(out, "target", target);
  out.field("known_area", known_area_m2);
}

}  // namespace cera
