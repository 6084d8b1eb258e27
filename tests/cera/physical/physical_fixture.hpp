#pragma once
// Test fixture for the physical layer: a physical workspace holding only the processors under
// test, on a SequentialExecutor and a virtual AgentClock driven by the test; the Pioneer 3DX
// geometry; a motor sink that records commands; a unicycle that follows them (simulated
// odometry); and a sonar ray caster against straight walls.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cera/physical_layer.hpp"
#include "cranium/cranium.hpp"

namespace cera::test {

constexpr double kBumperRadius = 0.26;
constexpr double kPanelHalfWidth = deg_to_rad(12.0);

// The point of the bumper ring at `deg` degrees (robot frame).
inline Vec2 at_angle_deg(double deg) {
  return kBumperRadius * Vec2(std::cos(deg_to_rad(deg)), std::sin(deg_to_rad(deg)));
}

// Front panels 0..4 at -52, -19, 0, 19, 52 degrees; rear 5..9 at 180+52 ... 180-52.
inline std::vector<BumperPanel> pioneer_panels() {
  std::vector<BumperPanel> panels;
  const double front[] = {-52, -19, 0, 19, 52};
  for (int i = 0; i < 5; ++i)
    panels.push_back({i, true, deg_to_rad(front[i]), kBumperRadius, kPanelHalfWidth});
  for (int i = 0; i < 5; ++i) {
    panels.push_back(
        {5 + i, false, wrap_angle(deg_to_rad(180.0 - front[i])), kBumperRadius, kPanelHalfWidth});
  }
  return panels;
}

// The front sonar ring of platform-notes.md: 15 degree half cones, 0.1 - 5 m.
inline std::vector<SonarTransducer> pioneer_sonars() {
  const double table[8][3] = {{0.069, 0.136, 90},   {0.114, 0.119, 50},   {0.148, 0.078, 30},
                              {0.166, 0.027, 10},   {0.166, -0.027, -10}, {0.148, -0.078, -30},
                              {0.114, -0.119, -50}, {0.069, -0.136, -90}};
  std::vector<SonarTransducer> ring;
  for (const auto& row : table)
    ring.push_back({row[0], row[1], deg_to_rad(row[2]), deg_to_rad(15.0), 0.1, 5.0});
  return ring;
}

// A physical workspace under test.
class Bench {
 public:
  Bench() : builder_(std::make_unique<cranium::WorkspaceBuilder>("physical", clock, executor)) {
    builder_->set_id(1);
  }

  template <class T>
  Bench& accept(std::string source = "external") {
    builder_->accept_external<T>(std::move(source));
    return *this;
  }
  Bench& add(std::unique_ptr<cranium::SpecializedProcessor> p) {
    builder_->add(std::move(p));
    return *this;
  }
  Bench& params(const cranium::WorkspaceParams& p) {
    builder_->set_params(p);
    return *this;
  }
  cranium::Workspace& build() {
    ws_ = builder_->build();
    return *ws_;
  }
  cranium::Workspace& ws() { return *ws_; }

  template <class T>
  void post(T payload, cranium::PostOptions options = {}) {
    ws_->post(std::move(payload), std::move(options));
  }
  cranium::CycleReport cycle_at(cranium::TimeMs t) {
    clock.advance_to(t);
    return ws_->run_cycle();
  }

  // Every live item of type T, oldest first.
  template <class T>
  std::vector<cranium::ItemView> items() const {
    std::vector<cranium::ItemView> v = ws_->items(cranium::type_of<T>());
    std::sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a->id < b->id; });
    return v;
  }
  template <class T>
  std::vector<T> payloads() const {
    std::vector<T> out;
    for (const cranium::ItemView& v : items<T>()) out.push_back(v->as<T>());
    return out;
  }

  // The live item with this id (it must be there).
  cranium::ItemView find(cranium::ItemId id) const {
    const std::optional<cranium::ItemView> v = ws_->find(id);
    if (!v) throw std::logic_error("no live item " + std::to_string(id));
    return *v;
  }

  cranium::AgentClock clock;
  cranium::SequentialExecutor executor;

 private:
  std::unique_ptr<cranium::WorkspaceBuilder> builder_;
  std::unique_ptr<cranium::Workspace> ws_;
};

// Records what the action dispatcher commands.
struct MotorLog {
  std::vector<MotorCommand> commands;
  MotorSink sink() {
    return [this](const MotorCommand& c) { commands.push_back(c); };
  }
  const MotorCommand& last() const { return commands.back(); }
};

// A differential-drive base that follows motor commands exactly: simulated odometry.
struct Unicycle {
  Pose2 pose;
  double v = 0.0;
  double w = 0.0;
  void follow(const MotorCommand& c, double dt_s) {
    v = c.v;
    w = c.w;
    if (std::abs(w) < 1e-9) {
      pose.x += v * dt_s * std::cos(pose.theta);
      pose.y += v * dt_s * std::sin(pose.theta);
    } else {
      const double theta = pose.theta + w * dt_s;
      pose.x += v / w * (std::sin(theta) - std::sin(pose.theta));
      pose.y -= v / w * (std::cos(theta) - std::cos(pose.theta));
      pose.theta = wrap_angle(theta);
    }
  }
  BodyState body(cranium::TimeMs t) const {
    BodyState b;
    b.pose = pose;
    b.v = v;
    b.w = w;
    b.time_ms = t;
    return b;
  }
  RawOdometry odometry(cranium::TimeMs t) const {
    RawOdometry o;
    o.pose = pose;
    o.v = v;
    o.w = w;
    o.time_ms = t;
    return o;
  }
};

// A straight wall in the odometry frame.
struct Wall {
  Vec2 a;
  Vec2 b;
};

// Where a ray from `origin` along unit `dir` first meets a wall: the distance and the
// incidence angle (from the wall's normal), or none.
struct RayHit {
  double range = kInf;
  double incidence = 0.0;
};
inline std::optional<RayHit> ray_cast(const Vec2& origin, const Vec2& dir,
                                      const std::vector<Wall>& walls) {
  std::optional<RayHit> best;
  for (const Wall& w : walls) {
    const Vec2 e = w.b - w.a;
    const double denom = dir.x() * e.y() - dir.y() * e.x();
    if (std::abs(denom) < 1e-12) continue;
    const Vec2 d = w.a - origin;
    const double range = (d.x() * e.y() - d.y() * e.x()) / denom;
    const double along = (d.x() * dir.y() - d.y() * dir.x()) / denom;
    if (range <= 0.0 || along < 0.0 || along > 1.0 || (best && best->range <= range)) continue;
    const double sin_to_wall = std::abs(denom) / e.norm();  // |sin| of the ray-wall angle
    best = RayHit{range, std::acos(std::min(1.0, sin_to_wall))};
  }
  return best;
}

// What a transducer reads from `robot` (odometry frame), as the simulated sonar does: the
// nearest wall among rays across its cone, where a ray meeting a wall at more than 22.5
// degrees from its normal returns nothing (specular loss); +infinity past max range.
inline double sonar_reading(const Pose2& robot, const SonarTransducer& t,
                            const std::vector<Wall>& walls) {
  constexpr int kRays = 9;
  constexpr double kMaxIncidence = deg_to_rad(22.5);
  const Vec2 origin = robot.to_parent({t.x, t.y});
  double best = kInf;
  for (int i = 0; i < kRays; ++i) {
    const double offset = t.cone_half_angle * (2.0 * i / (kRays - 1) - 1.0);
    const std::optional<RayHit> hit =
        ray_cast(origin, unit(robot.theta + t.heading + offset), walls);
    if (hit && hit->incidence <= kMaxIncidence) best = std::min(best, hit->range);
  }
  return best <= t.max_range ? best : kInf;
}

inline RawSonarEcho echo(int transducer, double range, cranium::TimeMs t, std::uint64_t scan) {
  RawSonarEcho e;
  e.transducer = transducer;
  e.range_m = range;
  e.time_ms = t;
  e.scan = scan;
  return e;
}

inline RawBumperContact contact(int panel, bool pressed, cranium::TimeMs t) {
  RawBumperContact c;
  c.panel = panel;
  c.pressed = pressed;
  c.time_ms = t;
  return c;
}

inline BodyState body_at(Pose2 pose, cranium::TimeMs t, double v = 0.0, double w = 0.0) {
  BodyState b;
  b.pose = pose;
  b.v = v;
  b.w = w;
  b.time_ms = t;
  return b;
}

inline SimpleBehavior go_to(OdometryPoint target, double speed = 0.0) {
  SimpleBehavior b;
  b.kind = SimpleBehaviorKind::go_to;
  b.priority = BehaviorPriority::mission;
  b.target = target;
  b.speed = speed;
  return b;
}

inline SimpleBehavior evade(double back_off_m, double turn_rad, double speed = 0.3) {
  SimpleBehavior b;
  b.kind = SimpleBehaviorKind::evade_bump;
  b.priority = BehaviorPriority::reflex;
  b.back_off_m = back_off_m;
  b.turn_rad = turn_rad;
  b.speed = speed;
  return b;
}

// What a call threw ("" when it did not throw).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

inline Vec2 referent(const cranium::ContentItem& item, std::size_t i) {
  return to_vec2(item.index.referents()[i]);
}

// Vectors equal to 1e-9.
inline ::testing::AssertionResult near(const Vec2& actual, const Vec2& expected,
                                       double tol = 1e-9) {
  if ((actual - expected).norm() <= tol) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "(" << actual.x() << ", " << actual.y() << ") is not ("
                                       << expected.x() << ", " << expected.y() << ")";
}

}  // namespace cera::test
