#include "cera/body.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cera {

namespace {

// Below these the body is taken as standing still.
constexpr double kStillSpeed = 0.05;     // m/s
constexpr double kStillTurnRate = 0.1;   // rad/s
// Roll step; at cruise speed the footprint moves under 1 cm per step.
constexpr double kRollStepS = 0.02;
constexpr int kRefineIterations = 10;

// The robot's pose at time t along the motion, in the frame it starts from.
Pose2 pose_at(const BodyMotion& m, double t) {
  if (m.turning()) {
    const double turn_s = std::abs(m.turn) / m.turn_rate;
    if (t < turn_s) return Pose2{0, 0, std::copysign(m.turn_rate * t, m.turn)};
    t -= turn_s;
  }
  if (std::abs(m.w) < 1e-9) return Pose2{0, 0, m.turn}.compose({m.v * t, 0.0, 0.0});
  const double a = m.w * t;
  return Pose2{0, 0, m.turn}.compose({m.v / m.w * std::sin(a), m.v / m.w * (1.0 - std::cos(a)), a});
}

// The poses the roll steps through (pose_at at each step's time, with its cosine and sine), the
// same for every point: made once per prediction, when a first point needs rolling.
struct RollStep {
  double t = 0.0;
  Pose2 pose;
  double c = 1.0, s = 0.0;
};
std::vector<RollStep> roll_steps(const BodyMotion& motion, double horizon) {
  std::vector<RollStep> steps;
  for (double t = kRollStepS; t < horizon + kRollStepS; t += kRollStepS) {
    const double t_hi = std::min(t, horizon);
    const Pose2 pose = pose_at(motion, t_hi);
    steps.push_back({t_hi, pose, std::cos(pose.theta), std::sin(pose.theta)});
  }
  return steps;
}

// The first time the footprint rolled along `motion` (through `steps`, roll_steps' for this
// motion and horizon) touches `point` within the horizon.
double time_to_touch(const RobotFootprint& f, const BodyMotion& motion, std::span<const RollStep> steps,
                     const RobotPoint& point) {
  const auto touches = [&](double t) { return inside_footprint(f, RobotPoint(pose_at(motion, t).from_parent(point))); };
  for (const RollStep& step : steps) {
    if (!inside_footprint(f, RobotPoint(step.pose.from_parent(point, step.c, step.s)))) continue;
    double lo = step.t - kRollStepS, hi = step.t;
    for (int i = 0; i < kRefineIterations; ++i) {
      const double mid = 0.5 * (lo + hi);
      (touches(mid) ? hi : lo) = mid;
    }
    return hi;
  }
  return kInf;
}

}  // namespace

double footprint_distance(const RobotFootprint& f, const RobotPoint& p) {
  const double dx = std::max({-f.rear_m - p.x(), 0.0, p.x() - f.front_m});
  const double dy = std::max({-f.half_width_m - p.y(), 0.0, p.y() - f.half_width_m});
  return std::hypot(dx, dy);
}

bool inside_footprint(const RobotFootprint& f, const RobotPoint& p) {
  return p.x() >= -f.rear_m && p.x() <= f.front_m && std::abs(p.y()) <= f.half_width_m;
}

void check_footprint(const RobotFootprint& f, const char* who) {
  const auto ok = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!ok(f.front_m) || !ok(f.rear_m) || !ok(f.half_width_m)) {
    throw std::invalid_argument(std::string(who) + ": the robot footprint needs positive front, rear and half width, got " +
                                std::to_string(f.front_m) + ", " + std::to_string(f.rear_m) + ", " +
                                std::to_string(f.half_width_m));
  }
}

bool turning_in_place(double v, double w) { return std::abs(v) < kStillSpeed && std::abs(w) >= kStillTurnRate; }

namespace {

// The bearing (robot frame at `here`) a go_to behavior faces before it drives; none for another
// kind, or when the robot is already on its target.
std::optional<double> go_to_bearing(const Pose2& here, const SimpleBehavior& b) {
  if (b.kind != SimpleBehaviorKind::go_to) return std::nullopt;
  const Vec2 to_target = here.from_parent(b.target);
  if (to_target.norm() <= kStillSpeed) return std::nullopt;
  return std::atan2(to_target.y(), to_target.x());
}

}  // namespace

BodyMotion expected_motion(const Pose2& here, double v, double w, const SimpleBehavior* behavior) {
  BodyMotion motion{v, w, 0.0};
  if (behavior && turning_in_place(v, w)) {
    // the rest of the behavior's rotation: a go_to faces its target; a reflex's turn (after its
    // back-off) ends at turn_rad from where it was planned
    std::optional<double> rest;
    if (behavior->kind == SimpleBehaviorKind::go_to) {
      rest = go_to_bearing(here, *behavior);
    } else if (behavior->kind == SimpleBehaviorKind::avoid_obstacle || behavior->kind == SimpleBehaviorKind::evade_bump) {
      rest = wrap_angle(behavior->planned_from.theta + behavior->turn_rad - here.theta);
    }
    // only a rotation the robot is making (the same way); anything else rolls on at (v, w)
    if (rest && *rest * w > 0.0) return {0.0, 0.0, *rest, std::abs(w)};
    return motion;
  }
  if (motion.moving() || !behavior || !(behavior->speed > 0.0)) return motion;
  if (const std::optional<double> bearing = go_to_bearing(here, *behavior)) motion = {behavior->speed, 0.0, *bearing};
  return motion;
}

bool BodyMotion::moving() const { return std::abs(v) >= kStillSpeed || std::abs(w) >= kStillTurnRate || turning(); }

ImpactEstimate predict_impact(const RobotFootprint& f, std::span<const RobotPoint> points, const BodyMotion& motion,
                              double horizon_s) {
  // Only points the footprint can sweep within the horizon need rolling.
  const double corner = std::hypot(std::max(f.front_m, f.rear_m), f.half_width_m);
  const double reach = std::abs(motion.v) * horizon_s + corner;
  ImpactEstimate e;
  std::optional<std::vector<RollStep>> steps;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RobotPoint& p = points[i];
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    const double distance = footprint_distance(f, p);
    if (distance < e.nearest_distance_m) {
      e.nearest_distance_m = distance;
      e.nearest_point = p;
    }
    // A point already inside the outline is not a prediction (the bumpers report contacts).
    if (!motion.moving() || distance == 0.0 || p.norm() > reach) continue;
    if (!steps) steps = roll_steps(motion, horizon_s);
    const double t = time_to_touch(f, motion, *steps, p);
    if (t < e.time_to_impact_s) {
      e.time_to_impact_s = t;
      e.impact_point = p;
      e.impact_index = i;
    }
  }
  return e;
}

}  // namespace cera
