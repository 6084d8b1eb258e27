// The mission layer's exploration loop as a whole: occupancy mapper -> novelty detector ->
// exploration behavior generator -> mission behavior decomposer, in one workspace, closed over
// an ideal physical layer (exact odometry, eight cone sonars ray-cast in a drawn office, a
// robot that drives at each go_to target). No core layer: the null model's case.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "cera/mission_layer.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using cranium::type_of;
using test::MissionBench;


// A 12 x 9 m office at 5 cm: four rooms, 1.0 m doorways, a few boxes of furniture.
class Office {
 public:
  static constexpr double kCell = 0.05;
  static constexpr int kW = 240, kH = 180;

  Office() : wall_(static_cast<std::size_t>(kW) * kH, 0) {
    box(0, 0, 12, 0.1);
    box(0, 8.9, 12, 9);
    box(0, 0, 0.1, 9);
    box(11.9, 0, 12, 9);
    box(6, 0, 6.1, 6.5);    // the middle wall, a door at y 6.5..7.5
    box(6, 7.5, 6.1, 9);
    box(0, 4.5, 2, 4.6);    // left rooms, a door at x 2..3
    box(3, 4.5, 6, 4.6);
    box(6, 3, 9, 3.1);      // right rooms, a door at x 9..10
    box(10, 3, 12, 3.1);
    box(2.0, 2.0, 2.6, 2.6);  // furniture
    box(8.0, 6.5, 9.0, 7.1);
    box(4.0, 7.0, 4.8, 7.6);
  }
  bool blocked(const Vec2& p) const {
    const int x = static_cast<int>(std::floor(p.x() / kCell)), y = static_cast<int>(std::floor(p.y() / kCell));
    return x < 0 || y < 0 || x >= kW || y >= kH || wall_[static_cast<std::size_t>(y) * kW + x];
  }
  // The first obstacle along a ray, or +infinity within max_range.
  double cast(const Vec2& from, double angle, double max_range) const {
    for (double r = 0.0; r <= max_range; r += 0.02) {
      if (blocked(from + r * unit(angle))) return r;
    }
    return kInf;
  }
  // Free 5 cm cells reachable from `start`.
  std::vector<Vec2> reachable_free(const Vec2& start) const {
    std::vector<std::uint8_t> seen(wall_.size(), 0);
    std::vector<int> stack{index_of(start)};
    seen[stack[0]] = 1;
    std::vector<Vec2> out;
    while (!stack.empty()) {
      const int i = stack.back();
      stack.pop_back();
      const int x = i % kW, y = i / kW;
      out.push_back({(x + 0.5) * kCell, (y + 0.5) * kCell});
      for (const auto& [dx, dy] : {std::pair{1, 0}, std::pair{-1, 0}, std::pair{0, 1}, std::pair{0, -1}}) {
        const int nx = x + dx, ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= kW || ny >= kH) continue;
        const int n = ny * kW + nx;
        if (!wall_[n] && !seen[n]) {
          seen[n] = 1;
          stack.push_back(n);
        }
      }
    }
    return out;
  }

 private:
  int index_of(const Vec2& p) const {
    return static_cast<int>(std::floor(p.y() / kCell)) * kW + static_cast<int>(std::floor(p.x() / kCell));
  }
  void box(double x0, double y0, double x1, double y1) {
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const double cx = (x + 0.5) * kCell, cy = (y + 0.5) * kCell;
        if (cx >= x0 && cx <= x1 && cy >= y0 && cy <= y1) wall_[static_cast<std::size_t>(y) * kW + x] = 1;
      }
    }
  }
  std::vector<std::uint8_t> wall_;
};

// A robot that turns towards the latest go_to target and drives at it. Where a wall stops it, a
// reflex backs it off (the go_to is preempted), as the physical layer's would.
struct IdealRobot {
  static constexpr double kBodyRadius = 0.22;
  Pose2 world{1.5, 1.5, 0.0};  // the odometry frame is the start pose
  Pose2 start = world;

  Pose2 odometry() const {
    const Vec2 p = start.from_parent(world.position());
    return {p.x(), p.y(), wrap_angle(world.theta - start.theta)};
  }
  bool clear_at(const Office& office, const Vec2& p) const {
    for (int k = 0; k < 16; ++k) {
      if (office.blocked(p + kBodyRadius * unit(k * kPi / 8))) return false;
    }
    return true;
  }
  enum class Step { moving, arrived, bumped };
  // One step of dt seconds towards an odometry-frame target.
  Step step(const Office& office, const Vec2& target_odom, double dt) {
    const Vec2 target = start.to_parent(target_odom);
    const Vec2 to = target - world.position();
    if (to.norm() < 0.05) return Step::arrived;
    const double bearing = wrap_angle(std::atan2(to.y(), to.x()) - world.theta);
    const double turn = std::clamp(bearing, -1.5 * dt, 1.5 * dt);
    world.theta = wrap_angle(world.theta + turn);
    if (std::abs(bearing) > deg_to_rad(20)) return Step::moving;  // turn in place first
    const double advance = std::min(0.45 * dt, to.norm());
    const Vec2 next = world.position() + advance * unit(world.theta);
    if (!clear_at(office, next)) {
      const Vec2 back = world.position() - 0.15 * unit(world.theta);
      if (clear_at(office, back)) world = {back.x(), back.y(), world.theta};
      return Step::bumped;
    }
    world = {next.x(), next.y(), world.theta};
    return Step::moving;
  }
};

TEST(MissionLayer, ExploresAnOfficeOnItsOwn) {
  const Office office;
  MissionBench bench({type_of<SonarScanPercept>(), type_of<BumperComplexPercept>(), type_of<BodyState>(),
                      type_of<BehaviorStatus>()},
                     cranium::WorkspaceParams{});
  OccupancyMapperConfig mapper;
  mapper.size_m = 26.0;  // the office fits around the start pose
  bench.add(std::make_unique<OccupancyMapper>(mapper))
      .add(std::make_unique<NoveltyDetector>())
      .add(std::make_unique<ExplorationBehaviorGenerator>())
      .add(std::make_unique<MissionBehaviorDecomposer>());

  IdealRobot robot;
  std::optional<cranium::ItemView> go_to;
  bool reported = false;
  int bumps = 0;
  const cranium::TimeMs kStepMs = 100, kEndMs = 300000;
  for (cranium::TimeMs t = 0; t <= kEndMs; t += kStepMs) {
    // The physical layer: drive at the newest go_to, report its completion once.
    const std::vector<cranium::ItemView> gos = bench.workspace().items(type_of<SimpleBehavior>());
    if (!gos.empty() && (!go_to || gos.front()->id != (*go_to)->id)) {
      go_to = gos.front();
      reported = false;
    }
    const auto report = [&](cranium::ItemId behavior, cranium::ItemId mission, SimpleBehaviorKind kind,
                            BehaviorOutcome outcome) {
      BehaviorStatus s;
      s.behavior = behavior;
      s.mission_behavior = mission;
      s.kind = kind;
      s.outcome = outcome;
      bench.post(s, test::at_index({0, 0}, t));
    };
    if (go_to && !reported) {
      const SimpleBehavior& go = (*go_to)->as<SimpleBehavior>();
      const IdealRobot::Step step = robot.step(office, go.target, kStepMs / 1000.0);
      if (step == IdealRobot::Step::arrived) {
        report((*go_to)->id, go.mission_behavior, SimpleBehaviorKind::go_to, BehaviorOutcome::completed);
        reported = true;
      } else if (step == IdealRobot::Step::bumped) {
        report((*go_to)->id, go.mission_behavior, SimpleBehaviorKind::go_to, BehaviorOutcome::preempted);
        report(0, 0, SimpleBehaviorKind::evade_bump, BehaviorOutcome::completed);
        reported = true;
        ++bumps;
      }
    }
    const Pose2 pose = robot.odometry();
    bench.post(test::body(pose, 0.0, 0.0, t), test::at_index(pose.position(), t));
    std::vector<SonarScanPercept::Reading> readings;
    for (int k = 0; k < 8; ++k) {
      SonarScanPercept::Reading r = test::sonar_reading(k, kInf);
      const Pose2 sensor = robot.world.compose({r.sensor_position.x(), r.sensor_position.y(), r.sensor_heading});
      double range = kInf;
      for (int ray = -2; ray <= 2; ++ray) {  // the nearest echo across the cone
        range = std::min(range, office.cast(sensor.position(), sensor.theta + ray * deg_to_rad(7.0), 5.0));
      }
      readings.push_back(test::sonar_reading(k, range));
    }
    bench.post(test::sonar_scan(pose, readings), test::at_index(pose.position(), t));
    bench.run_at(t);
  }

  // Coverage: the reachable free space the robot's own map knows to be free.
  const std::vector<cranium::ItemView> maps = bench.workspace().items(type_of<MapPercept>());
  ASSERT_FALSE(maps.empty());
  const OccupancyGrid& map = *maps.front()->as<MapPercept>().grid;
  const std::vector<Vec2> free_space = office.reachable_free(robot.start.position());
  std::size_t known = 0;
  for (const Vec2& p : free_space) {
    const std::optional<GridCell> c = map.cell_at(robot.start.from_parent(p));
    known += c && map.is_free(*c);
  }
  const double coverage = static_cast<double>(known) / static_cast<double>(free_space.size());
  RecordProperty("coverage", std::to_string(coverage));
  RecordProperty("bumps", std::to_string(bumps));
  // 0.76 on this code. (It was 0.85 while readings without an echo cleared the cone out to 4 m,
  // through walls: such free space is no longer counted.)
  EXPECT_GE(coverage, 0.7) << "explored " << coverage * 100 << "% of the reachable free space in 300 s";
}

}  // namespace
}  // namespace cera
