#pragma once
// The action dispatcher's control law: how one atomic action is driven to completion, closed
// on odometry, and the safety limits every motor command passes through. All angles of an
// atomic action are relative to the pose at planning (SingleAction::planned_pose).
#include <algorithm>
#include <cmath>
#include <optional>

#include "cera/actions.hpp"
#include "cera/geometry.hpp"
#include "cera/physical_layer.hpp"

namespace cera::physical {

inline constexpr double kMoveTolerance = 0.02;  // m: a move is done this close to its end
inline constexpr double kBraking = 0.5;  // m/s^2: near the end, v = sqrt(2 * braking * remaining)
inline constexpr double kMinMoveSpeed = 0.05;  // m/s: the taper never goes below this
inline constexpr double kMinTurnRate = 0.15;   // rad/s: nor does a rotation

struct Command {
  double v = 0.0;
  double w = 0.0;
  bool clipped = false;  // the safety limits changed it
};

// A single action being executed since the robot was at `start`.
struct ActionTracker {
  SingleAction single;
  Pose2 start;

  // The heading to reach (rotate) or hold (move), odometry frame.
  double target_heading() const { return single.planned_pose.theta + single.action.angle_rad; }

  // move_straight: the distance still to go along the target heading (negative past the end).
  double remaining(const Pose2& pose) const {
    const double d = single.action.distance_m;
    const double progress = (pose.position() - start.position()).dot(unit(target_heading()));
    return std::abs(d) - (d < 0.0 ? -progress : progress);
  }

  bool done(const Pose2& pose, const ActionDispatcherConfig& config) const {
    switch (single.action.kind) {
      case AtomicActionKind::rotate_in_place:
        return std::abs(wrap_angle(target_heading() - pose.theta)) <=
               deg_to_rad(config.angle_tolerance_deg);
      case AtomicActionKind::move_straight:
        return remaining(pose) <= kMoveTolerance;
      case AtomicActionKind::stop:
        return true;
    }
    return true;
  }

  // The command that drives the action on from `pose`, before the safety limits.
  Command command(const Pose2& pose, const ActionDispatcherConfig& config) const {
    const AtomicAction& a = single.action;
    const double heading_error = wrap_angle(target_heading() - pose.theta);
    Command c;
    switch (a.kind) {
      case AtomicActionKind::rotate_in_place: {
        double w = config.rotate_gain * heading_error;
        if (a.speed > 0.0) w = std::clamp(w, -a.speed, a.speed);
        if (std::abs(w) < kMinTurnRate) w = std::copysign(kMinTurnRate, heading_error);
        c.w = w;
        break;
      }
      case AtomicActionKind::move_straight: {
        const double taper =
            std::max(kMinMoveSpeed, std::sqrt(2.0 * kBraking * std::max(0.0, remaining(pose))));
        c.v = std::copysign(std::min(a.speed > 0.0 ? a.speed : kMinMoveSpeed, taper), a.distance_m);
        c.w = config.heading_gain * heading_error;
        break;
      }
      case AtomicActionKind::stop:
        break;
    }
    return c;
  }
};

// The safety limits: the tighter of the dispatcher's and the motors' speed and turn-rate
// limits, and the forward speed of non-reflex actions fading from 1 at slow_zone_m to 0 at
// stop_zone_m of an obstacle ahead. An obstacle in the lane's side margins, beside the body's
// own path, slows the robot to a creep (kMinMoveSpeed) but does not stop it: driving on cannot
// touch it, and stopping there left the robot standing for good beside a wall, with a go_to
// it could never finish and nothing approaching that would make the avoidance reflex act.
// A reflex may have to move towards an obstacle to get away from a contact.
inline Command limit(Command c, BehaviorPriority priority, std::optional<double> obstacle_ahead_m,
                     std::optional<double> obstacle_in_path_m, const ActionDispatcherConfig& config,
                     const MotorLimits& motors) {
  const double v_limit = std::min(config.max_speed, motors.max_speed);
  const double w_limit = std::min(config.max_turn_rate, motors.max_turn_rate);
  double v = std::clamp(c.v, -v_limit, v_limit);
  const double w = std::clamp(c.w, -w_limit, w_limit);
  if (v > 0.0 && priority != BehaviorPriority::reflex) {
    const auto scale = [&](std::optional<double> d) {
      if (!d) return 1.0;
      return std::clamp((*d - config.stop_zone_m) / (config.slow_zone_m - config.stop_zone_m), 0.0, 1.0);
    };
    const double in_lane = std::max(v * scale(obstacle_ahead_m), std::min(v, kMinMoveSpeed));
    v = std::min(in_lane, v * scale(obstacle_in_path_m));
  }
  return {v, w, v != c.v || w != c.w};
}

}  // namespace cera::physical
