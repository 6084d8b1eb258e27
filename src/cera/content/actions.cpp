#include "cera/actions.hpp"

#include "content/json_fields.hpp"

namespace cera {

using detail::write_pose;

std::string_view to_string(AtomicActionKind k) {
  switch (k) {
    case AtomicActionKind::rotate_in_place: return "rotate_in_place";
    case AtomicActionKind::move_straight: return "move_straight";
    case AtomicActionKind::stop: return "stop";
  }
  return "?";
}

std::string_view to_string(DispatchOutcome o) {
  switch (o) {
    case DispatchOutcome::started: return "started";
    case DispatchOutcome::completed: return "completed";
    case DispatchOutcome::aborted_stale: return "aborted_stale";
    case DispatchOutcome::preempted: return "preempted";
    case DispatchOutcome::superseded: return "superseded";
  }
  return "?";
}

void AtomicAction::describe(cranium::JsonWriter& out) const {
  out.field("kind", to_string(kind)).field("angle", angle_rad).field("distance", distance_m)
      .field("speed", speed).field("step", step).field("steps", steps).field("behavior", behavior)
      .field("priority", to_string(priority));
  if (stimulus_ms >= 0) out.field("stimulus", stimulus_ms);
}

void SingleAction::describe(cranium::JsonWriter& out) const {
  out.field("kind", to_string(action.kind)).field("behavior", action.behavior)
      .field("priority", to_string(action.priority)).field("planned", planned_ms);
  write_pose(out, "planned_pose", planned_pose);
}

void DispatchRecord::describe(cranium::JsonWriter& out) const {
  out.field("single_action", single_action).field("behavior", behavior).field("kind", to_string(kind))
      .field("outcome", to_string(outcome)).field("planned", planned_ms).field("scheduled", scheduled_ms)
      .field("v", v).field("w", w).field("clipped", clipped);
}

}  // namespace cera
