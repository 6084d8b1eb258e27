#pragma once
// Motor content (paper 2.4): behaviors M(B_CI) are decomposed top-down into atomic actions
// dB_I, which action preprocessors turn into single actions for the action dispatcher.
#include <cstdint>
#include <string_view>

#include "cera/geometry.hpp"
#include "cranium/item.hpp"

namespace cera {

// Higher priority wins the action dispatcher's queue: reflexes (loop a) preempt obstacle
// avoidance, which preempts mission behaviors (loop b/c).
enum class BehaviorPriority : int { mission = 1, avoidance = 2, reflex = 3 };
std::string_view to_string(BehaviorPriority p);

enum class SimpleBehaviorKind : std::uint8_t {
  go_to,          // reach a point of the odometry frame
  evade_bump,     // back away from a contact, then turn away from it
  avoid_obstacle, // stop and turn away from an imminent obstacle, or back off one a turn in place would sweep into
  stop,
};
std::string_view to_string(SimpleBehaviorKind k);

// A simple behavior. CI-index: the place expected when it is done, in the robot frame of
// planned_from (in the mission workspace, where go_to behaviors are planned: the odometry frame).
struct SimpleBehavior : cranium::Payload {
  static constexpr std::string_view kTypeName = "simple_behavior";
  SimpleBehaviorKind kind = SimpleBehaviorKind::stop;
  BehaviorPriority priority = BehaviorPriority::mission;
  OdometryPoint target;          // go_to; others unused
  double speed = 0.0;            // preferred speed, m/s
  double back_off_m = 0.0;       // evade_bump / avoid_obstacle: distance to reverse (negative: forward)
  double turn_rad = 0.0;         // evade_bump / avoid_obstacle: rotation after backing off
  cranium::ItemId mission_behavior = 0;  // the mission behavior it serves (0: none)
  cranium::TimeMs stimulus_ms = -1;      // reflexes: when the stimulus was sensed
  Pose2 planned_from;            // the robot's odometry pose when it was planned
  void describe(cranium::JsonWriter& out) const override;
};

enum class MissionBehaviorKind : std::uint8_t { explore_towards };
std::string_view to_string(MissionBehaviorKind k);

// A mission behavior (mission-specific layer). CI-index: its target in the odometry frame.
struct MissionBehavior : cranium::Payload {
  static constexpr std::string_view kTypeName = "mission_behavior";
  MissionBehaviorKind kind = MissionBehaviorKind::explore_towards;
  OdometryPoint target;
  bool from_attention = false;   // generated towards the contextual J-index (else: a winning novelty)
  void describe(cranium::JsonWriter& out) const override;
};

enum class BehaviorOutcome : std::uint8_t { started, completed, aborted, preempted, failed };
std::string_view to_string(BehaviorOutcome o);

// Feedback: what became of a behavior (its item id in the workspace where it was made).
struct BehaviorStatus : cranium::Payload {
  static constexpr std::string_view kTypeName = "behavior_status";
  cranium::ItemId behavior = 0;
  cranium::ItemId mission_behavior = 0;
  SimpleBehaviorKind kind = SimpleBehaviorKind::stop;
  BehaviorOutcome outcome = BehaviorOutcome::started;
  Pose2 planned_from;            // the behavior's (its index is the behavior's)
  void describe(cranium::JsonWriter& out) const override;
};

// The mission's progress as the mission layer sees it (goal accomplishment).
struct MissionStatus : cranium::Payload {
  static constexpr std::string_view kTypeName = "mission_status";
  cranium::ItemId mission_behavior = 0;
  BehaviorOutcome outcome = BehaviorOutcome::started;
  OdometryPoint target;
  double known_area_m2 = 0.0;    // known-free area of the robot's own map
  void describe(cranium::JsonWriter& out) const override;
};

}  // namespace cera
