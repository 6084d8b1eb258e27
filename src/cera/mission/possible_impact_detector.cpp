// Possible-Impact-Detector (paper 3.1): rolls the robot's footprint forward along its current
// motion and reports the first obstacle point it would touch.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "cera/mission_layer.hpp"
#include "mission/footprint.hpp"
#include "mission/inputs.hpp"

namespace cera {

namespace {

// An obstacle this close is reported even when the robot is not heading for it.
constexpr double kCloseDistanceM = 0.5;
// Below these the body is taken as standing still.
constexpr double kStillSpeed = 0.05;     // m/s
constexpr double kStillTurnRate = 0.1;   // rad/s
// Roll step; at cruise speed the footprint moves under 1 cm per step.
constexpr double kRollStepS = 0.02;
constexpr int kRefineIterations = 10;

// The motion the footprint is rolled along: a constant (v, w) arc, after first turning in
// place by `turn` (the go_to case: the robot faces its target before moving).
struct Motion {
  double v = 0.0;
  double w = 0.0;
  double turn = 0.0;
  bool moving() const { return std::abs(v) >= kStillSpeed || std::abs(w) >= kStillTurnRate; }
};

// The robot's pose at time t along the motion, in the frame it starts from.
Pose2 pose_at(const Motion& m, double t) {
  if (std::abs(m.w) < 1e-9) return Pose2{0, 0, m.turn}.compose({m.v * t, 0.0, 0.0});
  const double a = m.w * t;
  return Pose2{0, 0, m.turn}.compose({m.v / m.w * std::sin(a), m.v / m.w * (1.0 - std::cos(a)), a});
}

struct Impact {
  double time = kInf;
  Vec2 point{0, 0};
};

// The first time the footprint rolled along `motion` touches `point` within the horizon.
double time_to_touch(const RobotFootprint& f, const Motion& motion, const Vec2& point, double horizon) {
  const auto touches = [&](double t) { return mission::inside_footprint(f, pose_at(motion, t).from_parent(point)); };
  for (double t = kRollStepS; t < horizon + kRollStepS; t += kRollStepS) {
    const double t_hi = std::min(t, horizon);
    if (!touches(t_hi)) continue;
    double lo = t_hi - kRollStepS, hi = t_hi;
    for (int i = 0; i < kRefineIterations; ++i) {
      const double mid = 0.5 * (lo + hi);
      (touches(mid) ? hi : lo) = mid;
    }
    return hi;
  }
  return kInf;
}

}  // namespace

PossibleImpactDetector::PossibleImpactDetector(RobotFootprint footprint, PossibleImpactConfig config)
    : SpecializedProcessor("possible_impact_detector"), footprint_(footprint), config_(config) {
  mission::check_footprint(footprint_, "PossibleImpactDetector");
  if (!(std::isfinite(config_.horizon_s) && config_.horizon_s > 0.0)) {
    throw std::invalid_argument("PossibleImpactDetector: horizon_s must be positive, got " +
                                std::to_string(config_.horizon_s));
  }
}

cranium::Ports PossibleImpactDetector::ports() const {
  return {{cranium::type_of<ObstacleComplexPercept>()},
          {cranium::type_of<BodyState>(), cranium::type_of<SimpleBehavior>()},
          {cranium::type_of<PossibleImpact>()}};
}

void PossibleImpactDetector::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
  const std::vector<cranium::ItemView> obstacles = mission::inputs_of<ObstacleComplexPercept>(inputs);
  if (obstacles.empty()) return;

  // Everything is put in the robot frame of the latest body state (or of the newest sonar
  // percept when there is none): points sensed a few milliseconds ago move with the robot.
  Pose2 here = obstacles.back()->as<ObstacleComplexPercept>().sensed_from;
  Motion motion;
  if (const std::optional<cranium::ItemView> body = mission::newest_live<BodyState>(ctx)) {
    const BodyState& b = (*body)->as<BodyState>();
    here = b.pose;
    motion.v = b.v;
    motion.w = b.w;
  }
  if (!motion.moving()) {
    // Standing still under a go_to: the robot is about to turn towards its target and drive.
    if (const std::optional<cranium::ItemView> behavior = mission::newest_live<SimpleBehavior>(ctx)) {
      const SimpleBehavior& sb = (*behavior)->as<SimpleBehavior>();
      const Vec2 to_target = here.from_parent(sb.target);
      if (sb.kind == SimpleBehaviorKind::go_to && sb.speed > 0.0 && to_target.norm() > kStillSpeed) {
        motion = {sb.speed, 0.0, std::atan2(to_target.y(), to_target.x())};
      }
    }
  }

  std::vector<Vec2> points;
  std::vector<cranium::ItemId> provenance;
  for (const cranium::ItemView& item : obstacles) {
    const ObstacleComplexPercept& o = item->as<ObstacleComplexPercept>();
    for (const Vec2& p : o.points) {
      if (std::isfinite(p.x()) && std::isfinite(p.y())) points.push_back(here.from_parent(o.sensed_from.to_parent(p)));
    }
    provenance.push_back(item->id);
  }

  // Only points the footprint can sweep within the horizon need rolling.
  const double corner = std::hypot(std::max(footprint_.front_m, footprint_.rear_m), footprint_.half_width_m);
  const double reach = std::abs(motion.v) * config_.horizon_s + corner;
  Impact impact;
  std::optional<Vec2> nearest;
  double nearest_distance = kInf;
  for (const Vec2& p : points) {
    const double distance = mission::footprint_distance(footprint_, p);
    if (distance < nearest_distance) {
      nearest_distance = distance;
      nearest = p;
    }
    // A point already inside the outline is not a prediction (the bumpers report contacts).
    if (!motion.moving() || distance == 0.0 || p.norm() > reach) continue;
    const double t = time_to_touch(footprint_, motion, p, config_.horizon_s);
    if (t < impact.time) impact = {t, p};
  }

  PossibleImpact out;
  out.sensed_from = here;
  if (std::isfinite(impact.time)) {
    out.point = impact.point;
    out.distance_m = mission::footprint_distance(footprint_, impact.point);
    out.time_to_impact_s = impact.time;
    out.approaching = true;
  } else if (nearest && nearest_distance <= kCloseDistanceM) {
    out.point = *nearest;
    out.distance_m = nearest_distance;
    out.time_to_impact_s = kInf;
    out.approaching = false;
  } else {
    return;
  }
  cranium::PostOptions options;
  options.index.add_referent(to_referent(out.point)).set_time(mission::item_time(*obstacles.back()));
  options.provenance = std::move(provenance);
  ctx.post(out, std::move(options));
}

}  // namespace cera
