#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cera/mission_layer.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using cranium::type_of;
using test::blank_rows;
using test::draw_grid;
using test::MissionBench;
using test::put;

// A 6 x 4 m room (0.1 m cells) with walls around; `inner_wall` adds a wall at x = 3 m from
// the floor up to y = 2.7 m, leaving a passage at the top; `block` a short wall at x = 1.4 m
// from y = 1 m to 3 m.
OccupancyGrid room(bool inner_wall, bool block = false) {
  std::vector<std::string> rows = blank_rows(60, 40, '.');
  for (int x = 0; x < 60; ++x) {
    put(rows, x, 0, '#');
    put(rows, x, 39, '#');
  }
  for (int y = 0; y < 40; ++y) {
    put(rows, 0, y, '#');
    put(rows, 59, y, '#');
  }
  if (inner_wall) {
    for (int y = 0; y <= 27; ++y) put(rows, 30, y, '#');
  }
  if (block) {
    for (int y = 10; y <= 30; ++y) put(rows, 14, y, '#');
  }
  return draw_grid(rows);
}

// True if the straight segment a-b passes within `clearance` of an occupied cell's centre.
bool near_obstacle(const OccupancyGrid& g, const Vec2& a, const Vec2& b, double clearance) {
  const int steps = static_cast<int>(std::ceil((b - a).norm() / 0.02)) + 1;
  for (int i = 0; i <= steps; ++i) {
    const Vec2 p = a + (b - a) * (static_cast<double>(i) / steps);
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) {
        if (g.is_occupied({x, y}) && (g.center_of({x, y}) - p).norm() < clearance) return true;
      }
    }
  }
  return false;
}

class DecomposerTest : public ::testing::Test {
 protected:
  DecomposerTest()
      : bench_({type_of<MissionBehavior>(), type_of<BehaviorStatus>(), type_of<MapPercept>(), type_of<BodyState>()}) {
    bench_.add(std::make_unique<MissionBehaviorDecomposer>());
  }

  void map(cranium::TimeMs t, const OccupancyGrid& grid) {
    bench_.post(test::map_percept(grid, pose_), test::at_index(pose_.position(), t));
  }
  void at(cranium::TimeMs t, const Pose2& pose) {
    pose_ = pose;
    bench_.post(test::body(pose, 0.0, 0.0, t), test::at_index(pose.position(), t));
  }
  void explore(cranium::TimeMs t, const Vec2& target) {
    MissionBehavior b;
    b.target = OdometryPoint(target);
    bench_.post(b, test::at_index(target, t));
  }
  void behavior_status(cranium::TimeMs t, cranium::ItemId behavior, cranium::ItemId mission, SimpleBehaviorKind kind,
                       BehaviorOutcome outcome) {
    BehaviorStatus s;
    s.behavior = behavior;
    s.mission_behavior = mission;
    s.kind = kind;
    s.outcome = outcome;
    bench_.post(s, test::at_index({0, 0}, t));
  }
  void run(cranium::TimeMs t) { bench_.run_at(t); }

  std::vector<cranium::ItemView> go_tos() { return bench_.items<SimpleBehavior>(); }
  std::vector<MissionStatus> statuses() { return bench_.payloads<MissionStatus>(); }
  cranium::ItemId mission_id() { return bench_.items<MissionBehavior>().back()->id; }
  std::optional<BehaviorOutcome> last_outcome() {
    const std::vector<MissionStatus> s = statuses();
    if (s.empty()) return std::nullopt;
    return s.back().outcome;
  }

  struct Drive {
    std::vector<Vec2> waypoints;              // go_to targets, in the order they came
    std::vector<double> distance_when_next;   // robot to the previous waypoint when the next came
    std::vector<Vec2> trail;                  // where the robot went
    cranium::TimeMs end_ms = 0;
  };
  // Drives the robot like an ideal physical layer: 0.045 m every 100 ms straight at the latest
  // go_to target, until the mission ends or time runs out.
  Drive drive(cranium::TimeMs from, cranium::TimeMs until) {
    Drive d;
    for (cranium::TimeMs t = from; t <= until; t += 100) {
      const std::vector<cranium::ItemView> gs = go_tos();
      for (std::size_t i = d.waypoints.size(); i < gs.size(); ++i) {
        if (!d.waypoints.empty()) d.distance_when_next.push_back((d.waypoints.back() - pose_.position()).norm());
        d.waypoints.push_back(gs[i]->as<SimpleBehavior>().target);
      }
      const std::optional<BehaviorOutcome> o = last_outcome();
      if (o && *o != BehaviorOutcome::started) {
        d.end_ms = t;
        break;
      }
      if (!d.waypoints.empty()) {
        const Vec2 to = d.waypoints.back() - pose_.position();
        const double step = std::min(0.045, to.norm());
        const Vec2 next = pose_.position() + (to.norm() > 0 ? to.normalized() * step : Vec2{0, 0});
        at(t, {next.x(), next.y(), std::atan2(to.y(), to.x())});
        d.trail.push_back(next);
      }
      run(t);
    }
    return d;
  }

  // Sends the robot from `start` to `target` on `g` (drive()); the mission completes and no leg
  // of its plan passes within `clearance` of an occupied cell.
  void expect_trip_keeps(const OccupancyGrid& g, const Vec2& start, const Vec2& target, double clearance) {
    at(0, {start.x(), start.y(), 0.0});
    map(0, g);
    explore(0, target);
    run(0);
    const Drive d = drive(100, 60000);
    ASSERT_EQ(last_outcome(), BehaviorOutcome::completed);
    EXPECT_LE((pose_.position() - target).norm(), 0.4);
    Vec2 from = start;
    for (const Vec2& w : d.waypoints) {
      EXPECT_FALSE(near_obstacle(g, from, w, clearance)) << "leg to (" << w.x() << ", " << w.y() << ")";
      from = w;
    }
  }

  Pose2 pose_;
  MissionBench bench_;
};

TEST_F(DecomposerTest, StartsTheMissionWithAGoToAlongAPlanAroundAWall) {
  const OccupancyGrid g = room(true);
  at(0, {1.0, 1.0, 0.0});
  map(0, g);
  explore(0, {5.0, 1.0});
  run(0);
  ASSERT_EQ(statuses().size(), 1u);
  EXPECT_EQ(statuses()[0].outcome, BehaviorOutcome::started);
  EXPECT_EQ(statuses()[0].mission_behavior, mission_id());
  EXPECT_DOUBLE_EQ(statuses()[0].known_area_m2, g.known_free_area_m2());
  const std::vector<cranium::ItemView> gs = go_tos();
  ASSERT_EQ(gs.size(), 1u);
  const SimpleBehavior& go = gs[0]->as<SimpleBehavior>();
  EXPECT_EQ(go.kind, SimpleBehaviorKind::go_to);
  EXPECT_EQ(go.priority, BehaviorPriority::mission);
  EXPECT_DOUBLE_EQ(go.speed, 0.45);
  EXPECT_EQ(go.mission_behavior, mission_id());
  EXPECT_LE((go.target - Vec2{1.0, 1.0}).norm(), 0.8 + 0.1);  // one waypoint spacing at most
  EXPECT_GT(go.target.y(), 1.0 + 0.3);                         // heading up, for the passage
  // CI-index: the waypoint, in the mission workspace's odometry frame; planned from where the
  // robot stood (the link down re-indexes it in that robot frame).
  EXPECT_EQ(referent_in<OdometryFrame>(gs[0]->index), go.target);
  EXPECT_EQ(go.planned_from.x, 1.0);
  EXPECT_EQ(go.planned_from.y, 1.0);
}

TEST_F(DecomposerTest, LeadsTheRobotAroundAWallWaypointByWaypointAndCompletesAtTheGoal) {
  const OccupancyGrid g = room(true);
  at(0, {1.0, 1.0, 0.0});
  map(0, g);
  explore(0, {5.0, 1.0});
  run(0);
  const Drive d = drive(100, 60000);
  ASSERT_EQ(last_outcome(), BehaviorOutcome::completed);
  EXPECT_LE((pose_.position() - Vec2{5.0, 1.0}).norm(), 0.4);
  ASSERT_GE(d.waypoints.size(), 5u);
  // Waypoints in order along a clear path: no leg passes within the robot's half width of a wall.
  Vec2 from{1.0, 1.0};
  for (const Vec2& w : d.waypoints) {
    EXPECT_LE((w - from).norm(), 0.8 + 0.1);
    EXPECT_FALSE(near_obstacle(g, from, w, 0.2)) << "leg to (" << w.x() << ", " << w.y() << ")";
    from = w;
  }
  EXPECT_NEAR(d.waypoints.back().x(), 5.0, 1e-9);  // the last one is the goal itself
  // The next waypoint came early, while the robot was still on its way to the previous one.
  int early = 0;
  for (double dist : d.distance_when_next) {
    EXPECT_LE(dist, 0.35 + 1e-9);
    early += dist > 0.2;
  }
  EXPECT_GE(early * 2, static_cast<int>(d.distance_when_next.size()));
  // Completion is reported once, with the target.
  const MissionStatus done = statuses().back();
  EXPECT_EQ(done.target, (OdometryPoint{5.0, 1.0}));
  EXPECT_EQ(done.mission_behavior, mission_id());
}

TEST_F(DecomposerTest, PathsKeepExtraClearanceWhereTheMapAllows) {
  // A wall from the floor to y = 2 m at x = 3 m: the shortest way rounds its end 0.3 m off; a
  // plan with room to spare keeps 0.4 m.
  std::vector<std::string> rows = blank_rows(60, 40, '.');
  for (int y = 0; y <= 20; ++y) put(rows, 30, y, '#');
  const OccupancyGrid g = draw_grid(rows);
  expect_trip_keeps(g, {1.0, 1.0}, {5.0, 1.0}, 0.38);
}

TEST_F(DecomposerTest, AGapWithoutRoomToSpareIsStillPassable) {
  // A 0.7 m gap: passable for the robot's radius, not with the extra clearance.
  std::vector<std::string> rows = blank_rows(60, 40, '.');
  for (int y = 0; y < 40; ++y) {
    if (y < 17 || y > 23) put(rows, 30, y, '#');
  }
  const OccupancyGrid g = draw_grid(rows);
  expect_trip_keeps(g, {1.0, 2.0}, {5.0, 2.0}, 0.25);
}

// A wall at x = 3 m with a 1 m door (y 1.5 m to 2.5 m), like the office's; the goal lies
// beyond it, 0.7 m from the door's lower jamb but itself with room to spare (0.5 m from the
// wall). Coming down from the top left, the shortest way through the door skims that jamb.
OccupancyGrid wall_with_door() {
  std::vector<std::string> rows = blank_rows(60, 40, '.');
  for (int y = 0; y < 40; ++y) {
    if (y < 15 || y > 24) put(rows, 30, y, '#');
  }
  return draw_grid(rows);
}

TEST_F(DecomposerTest, ADoorNearAGoalWithRoomToSpareIsPassedWithRoomToSpare) {
  const OccupancyGrid g = wall_with_door();
  expect_trip_keeps(g, {1.0, 3.5}, {3.55, 1.0}, 0.38);
}

TEST_F(DecomposerTest, ARobotWithoutRoomToSpareWhereItStandsStillGetsOut) {
  // The robot stands at the closed end of a 0.6 m wide dead end (walls at y = 1.5 m and
  // 2.2 m, closed at x = 0.6 m): no cell around it has the extra clearance, so the plan out
  // may pass as close as the robot's radius near it, and the mission completes.
  std::vector<std::string> rows = blank_rows(60, 40, '.');
  for (int x = 6; x <= 30; ++x) {
    put(rows, x, 15, '#');
    put(rows, x, 22, '#');
  }
  for (int y = 15; y <= 22; ++y) put(rows, 6, y, '#');
  const OccupancyGrid g = draw_grid(rows);
  expect_trip_keeps(g, {1.2, 1.9}, {4.5, 3.5}, 0.2);
}

TEST_F(DecomposerTest, AGoalInUnknownSpaceSnapsToTheNearestReachableCell) {
  // Known space ends at x = 3 m; the target lies in the unknown beyond.
  std::vector<std::string> rows = blank_rows(60, 40, '?');
  for (int y = 5; y <= 25; ++y) {
    for (int x = 2; x <= 30; ++x) put(rows, x, y, '.');
  }
  for (int x = 1; x <= 30; ++x) {
    put(rows, x, 4, '#');
    put(rows, x, 26, '#');
  }
  const OccupancyGrid g = draw_grid(rows);
  at(0, {0.55, 1.55, 0.0});
  map(0, g);
  explore(0, {5.0, 1.5});
  run(0);
  const Drive d = drive(100, 30000);
  ASSERT_EQ(last_outcome(), BehaviorOutcome::completed);
  ASSERT_FALSE(d.waypoints.empty());
  EXPECT_NEAR(d.waypoints.back().x(), 3.05, 1e-9);  // the last known-free column
  EXPECT_NEAR(d.waypoints.back().y(), 1.55, 1e-9);
}

TEST_F(DecomposerTest, FailsWhenTheTargetCannotBeApproached) {
  // A closed room; the target is outside and the robot already stands as near it as it can.
  const OccupancyGrid g = room(false);
  at(0, {5.6, 2.0, 0.0});
  map(0, g);
  explore(0, {8.0, 2.0});
  run(0);
  ASSERT_EQ(statuses().size(), 2u);
  EXPECT_EQ(statuses()[1].outcome, BehaviorOutcome::failed);
  EXPECT_TRUE(go_tos().empty());
}

TEST_F(DecomposerTest, FailsWhenTheRobotIsBoxedIn) {
  std::vector<std::string> rows = blank_rows(30, 30, '#');
  put(rows, 15, 15, '.');
  at(0, {1.55, 1.55, 0.0});
  map(0, draw_grid(rows));
  explore(0, {2.5, 2.5});
  run(0);
  EXPECT_EQ(last_outcome(), BehaviorOutcome::failed);
}

TEST_F(DecomposerTest, FailsAfterNoProgressForTheStallTime) {
  at(0, {1.0, 1.0, 0.0});
  map(0, room(false));
  explore(0, {5.0, 3.0});
  run(0);
  for (cranium::TimeMs t = 500; t <= 7500; t += 500) {
    at(t, {1.0, 1.0, 0.0});
    run(t);
  }
  EXPECT_EQ(last_outcome(), BehaviorOutcome::started);
  at(8500, {1.0, 1.0, 0.0});
  run(8500);
  EXPECT_EQ(last_outcome(), BehaviorOutcome::failed);
}

TEST_F(DecomposerTest, ProgressKeepsTheMissionAlive) {
  at(0, {1.0, 2.0, 0.0});
  map(0, room(false));
  explore(0, {5.5, 2.0});
  run(0);
  // Slow but steady: 0.2 m per second, 20 s.
  for (cranium::TimeMs t = 1000; t <= 20000; t += 1000) {
    at(t, {1.0 + 0.2 * (t / 1000), 2.0, 0.0});
    run(t);
  }
  EXPECT_EQ(last_outcome(), BehaviorOutcome::started);
}

TEST_F(DecomposerTest, ReplansFromWhereTheReflexLeftTheRobot) {
  at(0, {1.0, 2.0, 0.0});
  map(0, room(false));
  explore(0, {5.0, 2.0});
  run(0);
  ASSERT_EQ(go_tos().size(), 1u);
  const cranium::ItemId go = go_tos()[0]->id;
  // A reflex takes over and moves the robot back and aside.
  behavior_status(100, go, mission_id(), SimpleBehaviorKind::go_to, BehaviorOutcome::preempted);
  at(100, {0.8, 2.6, 0.0});
  run(100);
  EXPECT_EQ(go_tos().size(), 1u);  // nothing new while the reflex runs
  behavior_status(900, 0, 0, SimpleBehaviorKind::evade_bump, BehaviorOutcome::completed);
  run(900);
  ASSERT_EQ(go_tos().size(), 2u);
  const cranium::ItemView again = go_tos()[1];
  // Planned from the new pose (the link down re-indexes it in that robot frame).
  const SimpleBehavior& b = again->as<SimpleBehavior>();
  EXPECT_EQ(b.planned_from.x, 0.8);
  EXPECT_EQ(b.planned_from.y, 2.6);
  EXPECT_EQ(referent_in<OdometryFrame>(again->index), b.target);
  EXPECT_EQ(last_outcome(), BehaviorOutcome::started);
}

TEST_F(DecomposerTest, WithoutNewsOfTheReflexItReplansAfterAShortHold) {
  at(0, {1.0, 2.0, 0.0});
  map(0, room(false));
  explore(0, {5.0, 2.0});
  run(0);
  behavior_status(100, go_tos()[0]->id, mission_id(), SimpleBehaviorKind::go_to, BehaviorOutcome::aborted);
  run(100);
  for (cranium::TimeMs t = 200; t < 2100; t += 200) {
    at(t, {1.0, 2.0, 0.0});
    run(t);
  }
  EXPECT_EQ(go_tos().size(), 1u);
  at(2200, {1.0, 2.0, 0.0});
  run(2200);
  EXPECT_EQ(go_tos().size(), 2u);  // the same waypoint, sent again
}

TEST_F(DecomposerTest, NewsOfAnEarlierGoToChangesNothing) {
  at(0, {1.0, 2.0, 0.0});
  map(0, room(false));
  explore(0, {5.0, 2.0});
  run(0);
  drive(100, 2500);
  ASSERT_GE(go_tos().size(), 2u);
  const std::size_t sent = go_tos().size();
  behavior_status(2600, go_tos()[0]->id, mission_id(), SimpleBehaviorKind::go_to, BehaviorOutcome::preempted);
  run(2600);
  for (cranium::TimeMs t = 2700; t < 3000; t += 100) {
    at(t, pose_);
    run(t);
  }
  EXPECT_EQ(go_tos().size(), sent);
  EXPECT_EQ(last_outcome(), BehaviorOutcome::started);
}

TEST_F(DecomposerTest, ReplansWhenANewMapBlocksThePath) {
  at(0, {1.0, 2.0, 0.0});
  map(0, room(false));
  explore(0, {5.0, 2.0});
  run(0);
  ASSERT_EQ(go_tos().size(), 1u);
  EXPECT_NEAR(go_tos()[0]->as<SimpleBehavior>().target.y(), 2.0, 0.11);  // straight along y = 2
  const OccupancyGrid blocked = room(false, true);  // a wall now stands right in the way
  map(500, blocked);
  at(500, {1.0, 2.0, 0.0});
  run(500);
  ASSERT_EQ(go_tos().size(), 2u);
  const Vec2 around = go_tos()[1]->as<SimpleBehavior>().target;
  EXPECT_GT(std::abs(around.y() - 2.0), 0.3);
  EXPECT_FALSE(near_obstacle(blocked, {1.0, 2.0}, around, 0.2));
}

TEST_F(DecomposerTest, TheFinalGoToCompletingCompletesTheMission) {
  at(0, {1.0, 2.0, 0.0});
  map(0, room(false));
  explore(0, {1.6, 2.0});  // one waypoint away
  run(0);
  ASSERT_EQ(go_tos().size(), 1u);
  behavior_status(300, go_tos()[0]->id, mission_id(), SimpleBehaviorKind::go_to, BehaviorOutcome::completed);
  run(300);
  EXPECT_EQ(last_outcome(), BehaviorOutcome::completed);
}

TEST_F(DecomposerTest, ANewerMissionBehaviorPreemptsTheOlder) {
  at(0, {1.0, 2.0, 0.0});
  map(0, room(false));
  explore(0, {5.0, 2.0});
  run(0);
  const cranium::ItemId first = mission_id();
  explore(200, {1.0, 3.5});
  run(200);
  const std::vector<MissionStatus> s = statuses();
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[1].mission_behavior, first);
  EXPECT_EQ(s[1].outcome, BehaviorOutcome::preempted);
  EXPECT_EQ(s[2].mission_behavior, mission_id());
  EXPECT_EQ(s[2].outcome, BehaviorOutcome::started);
  EXPECT_EQ(go_tos().back()->as<SimpleBehavior>().mission_behavior, mission_id());
}

TEST_F(DecomposerTest, WaitsForAMapBeforePlanning) {
  at(0, {1.0, 2.0, 0.0});
  explore(0, {5.0, 2.0});
  run(0);
  EXPECT_TRUE(go_tos().empty());
  EXPECT_EQ(last_outcome(), BehaviorOutcome::started);
  map(300, room(false));
  run(300);
  EXPECT_EQ(go_tos().size(), 1u);
}

TEST(MissionBehaviorDecomposer, RejectsBadConfig) {
  const auto with = [](auto change) {
    DecomposerConfig c;
    change(c);
    return c;
  };
  EXPECT_THROW(MissionBehaviorDecomposer(with([](auto& c) { c.robot_radius_m = -0.1; })), std::invalid_argument);
  EXPECT_THROW(MissionBehaviorDecomposer(with([](auto& c) { c.waypoint_spacing_m = 0.0; })), std::invalid_argument);
  EXPECT_THROW(MissionBehaviorDecomposer(with([](auto& c) { c.goal_tolerance_m = 0.0; })), std::invalid_argument);
  EXPECT_THROW(MissionBehaviorDecomposer(with([](auto& c) { c.stall_ms = 0; })), std::invalid_argument);
  EXPECT_THROW(MissionBehaviorDecomposer(with([](auto& c) { c.speed = std::nan(""); })), std::invalid_argument);
}

}  // namespace
}  // namespace cera
