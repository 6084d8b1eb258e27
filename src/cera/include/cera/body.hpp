#pragma once
// The robot's body outline in its own frame and where its current motion takes it: shared by
// the physical layer's avoidance reflex and action dispatcher and by the mission layer's
// obstacle detectors, so that reflexes and mission percepts judge obstacles alike.
#include <optional>
#include <span>

#include "cera/behaviors.hpp"
#include "cera/geometry.hpp"

namespace cera {

struct RobotFootprint {
  double front_m = 0.26;   // centre to front bumper
  double rear_m = 0.26;
  double half_width_m = 0.2;
};

// Distance from a robot-frame point to the footprint rectangle; 0 on or inside it.
double footprint_distance(const RobotFootprint& f, const RobotPoint& p);
bool inside_footprint(const RobotFootprint& f, const RobotPoint& p);
// Throws std::invalid_argument naming `who` unless every dimension is positive and finite.
void check_footprint(const RobotFootprint& f, const char* who);

// A motion the footprint is rolled along: a constant (v, w) arc, after first turning in place
// by `turn` (a go_to: the robot faces its target before it drives), at once when turn_rate is 0
// (the robot stands: the drive it is about to start), else at that rate (a rotation under way,
// whose corners sweep round until it ends).
struct BodyMotion {
  double v = 0.0;          // m/s
  double w = 0.0;          // rad/s
  double turn = 0.0;       // rad
  double turn_rate = 0.0;  // rad/s, > 0: the turn takes |turn| / turn_rate
  bool moving() const;
  bool turning() const { return turn_rate > 0.0 && turn != 0.0; }  // a rotation in place first
};

// The body turns in place at (v, w): hardly any forward speed, but a turn rate.
bool turning_in_place(double v, double w);

// The motion to roll from where the robot is (`here`, odometry frame) moving at (v, w); when it
// stands still under a go_to behavior, the drive that go_to is about to start. When it turns in
// place under a behavior whose rotation goes the way it turns, the rest of that rotation at its
// rate and then standing still (what the action dispatcher does: the rotation ends at its
// heading; the drive after it is judged once it starts), not a spin on past that heading.
BodyMotion expected_motion(const Pose2& here, double v, double w, const SimpleBehavior* behavior);

// The obstacle point (robot frame) the footprint would touch first along `motion` within
// `horizon_s`, when it would, and the nearest point of all.
struct ImpactEstimate {
  std::optional<RobotPoint> impact_point;
  std::size_t impact_index = 0;     // which of the points it is
  double time_to_impact_s = kInf;
  std::optional<RobotPoint> nearest_point;
  double nearest_distance_m = kInf;
};
ImpactEstimate predict_impact(const RobotFootprint& f, std::span<const RobotPoint> points, const BodyMotion& motion,
                              double horizon_s);

}  // namespace cera
