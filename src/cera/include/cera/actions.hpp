#pragma once
// Atomic actions (rotate in place, move straight: paper 3.1) and the single actions the action
// dispatcher queues.
#include <cstdint>
#include <string_view>

#include "cera/behaviors.hpp"
#include "cera/geometry.hpp"
#include "cranium/item.hpp"

namespace cera {

enum class AtomicActionKind : std::uint8_t { rotate_in_place, move_straight, stop };
std::string_view to_string(AtomicActionKind k);

// dB_I. I-index: the intermediate place the action leads to (robot frame at planning).
struct AtomicAction : cranium::Payload {
  static constexpr std::string_view kTypeName = "atomic_action";
  AtomicActionKind kind = AtomicActionKind::stop;
  double angle_rad = 0.0;        // rotate_in_place: signed, counter-clockwise positive
  double distance_m = 0.0;       // move_straight: signed, negative backwards
  double speed = 0.0;            // m/s (move) or rad/s (rotate), positive
  int step = 0;                  // position in its behavior's sequence
  int steps = 1;                 // length of that sequence
  cranium::ItemId behavior = 0;
  BehaviorPriority priority = BehaviorPriority::mission;
  cranium::TimeMs stimulus_ms = -1;
  void describe(cranium::JsonWriter& out) const override;
};

// An atomic action with its context: when it was planned and the proprioceptive state then.
// The dispatcher assigns the scheduled (execution) timestamp when it starts it.
struct SingleAction : cranium::Payload {
  static constexpr std::string_view kTypeName = "single_action";
  AtomicAction action;
  cranium::TimeMs planned_ms = 0;
  Pose2 planned_pose;            // odometry pose at planning (proprioception)
  double planned_v = 0.0;
  double planned_w = 0.0;
  void describe(cranium::JsonWriter& out) const override;
};

enum class DispatchOutcome : std::uint8_t { started, completed, aborted_stale, preempted, superseded };
std::string_view to_string(DispatchOutcome o);

// The dispatcher's record of what it did with a single action (traced; feeds BehaviorStatus).
struct DispatchRecord : cranium::Payload {
  static constexpr std::string_view kTypeName = "dispatch_record";
  cranium::ItemId single_action = 0;
  cranium::ItemId behavior = 0;
  AtomicActionKind kind = AtomicActionKind::stop;
  DispatchOutcome outcome = DispatchOutcome::started;
  cranium::TimeMs planned_ms = 0;
  cranium::TimeMs scheduled_ms = 0;
  double v = 0.0;                // the motor command, after safety clipping
  double w = 0.0;
  bool clipped = false;
  void describe(cranium::JsonWriter& out) const override;
};

}  // namespace cera
