// The avoidance reflex (physical layer): the sonar obstacle complex percepts and the body's
// motion, judged inside the physical workspace (loop (a)), with no mission-layer percept.
#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct AvoidanceReflexTest : ::testing::Test {
  Bench bench;
  void SetUp() override {
    bench.accept<ObstacleComplexPercept>("sonar_scan_aggregator")
        .accept<BodyState>("proprioception")
        .accept<SimpleBehavior>("mission")
        .add(std::make_unique<AvoidanceReflex>())
        .build();
  }
  // An obstacle seen `distance` metres from the front of the body outline (0.26 m ahead of the
  // centre, 0.2 m aside) at `bearing_deg`, by a scan at time t taken from `from`.
  static ObstacleComplexPercept obstacle_at(double distance, double bearing_deg, const Pose2& from = {}) {
    ObstacleComplexPercept o;
    const double b = deg_to_rad(bearing_deg);
    // along the bearing, from where the ray leaves the outline's front or side
    const double to_outline = std::min(0.26 / std::max(std::cos(b), 1e-9), 0.2 / std::max(std::abs(std::sin(b)), 1e-9));
    o.points = {RobotPoint((to_outline + distance) * unit(b))};
    o.sensed_from = from;
    return o;
  }
  void scan(cranium::TimeMs t, const ObstacleComplexPercept& o) { bench.post(o, at_time(t)); }
  static cranium::PostOptions at_time(cranium::TimeMs t) {
    cranium::PostOptions p;
    p.index.set_time(t);
    return p;
  }
  std::vector<SimpleBehavior> behaviors() const {
    std::vector<SimpleBehavior> out;
    for (const SimpleBehavior& b : bench.payloads<SimpleBehavior>()) {
      if (b.kind == SimpleBehaviorKind::avoid_obstacle) out.push_back(b);
    }
    return out;
  }
};

TEST_F(AvoidanceReflexTest, CloseObstacleBeingApproachedMakesAnAvoidanceStampedWithItsScan) {
  bench.post(body_at({}, 1000, 0.3));
  scan(990, obstacle_at(0.2, 10));
  bench.cycle_at(1000);
  const auto items = bench.items<SimpleBehavior>();
  ASSERT_EQ(items.size(), 1u);
  const SimpleBehavior& b = items[0]->as<SimpleBehavior>();
  EXPECT_EQ(b.kind, SimpleBehaviorKind::avoid_obstacle);
  EXPECT_EQ(b.priority, BehaviorPriority::avoidance);
  EXPECT_DOUBLE_EQ(b.turn_rad, -deg_to_rad(50));  // obstacle on the left: turn right
  EXPECT_EQ(b.stimulus_ms, 990);                  // the reading that showed the threat
  EXPECT_DOUBLE_EQ(items[0]->salience, 1.0);
  EXPECT_DOUBLE_EQ(*items[0]->index.get(cranium::Dimension("heading")), -deg_to_rad(50));
  EXPECT_EQ(frame_of(items[0]->index), "robot");
  // made from the obstacle percept and the body state, in this workspace
  ASSERT_EQ(items[0]->provenance.size(), 2u);
  EXPECT_TRUE(bench.find(items[0]->provenance[0])->is<ObstacleComplexPercept>());
  EXPECT_TRUE(bench.find(items[0]->provenance[1])->is<BodyState>());
}

TEST_F(AvoidanceReflexTest, ObstacleOnTheRightMakesItTurnLeft) {
  bench.post(body_at({}, 1000, 0.3));
  scan(1000, obstacle_at(0.15, -15));
  bench.cycle_at(1000);
  ASSERT_EQ(behaviors().size(), 1u);
  EXPECT_DOUBLE_EQ(behaviors()[0].turn_rad, deg_to_rad(50));
}

TEST_F(AvoidanceReflexTest, CloseObstacleNotApproachedMakesNone) {
  bench.post(body_at({}, 1000, 0.3));
  scan(1000, obstacle_at(0.15, 90));  // alongside, not ahead
  bench.cycle_at(1000);
  bench.post(body_at({}, 1900, 0.0));
  scan(1900, obstacle_at(0.15, 0));  // ahead, but standing still
  bench.cycle_at(1900);
  bench.post(body_at({}, 2800, -0.2));
  scan(2800, obstacle_at(0.15, 0));  // ahead, backing away from it
  bench.cycle_at(2800);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(AvoidanceReflexTest, ApproachedObstacleFarAwayMakesNone) {
  bench.post(body_at({}, 1000, 0.4));
  scan(1000, obstacle_at(0.8, 0));  // would be hit in 2 s: not yet close
  bench.cycle_at(1000);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(AvoidanceReflexTest, ImpactTooFarInTheFutureMakesNone) {
  bench.post(body_at({}, 1000, 0.1));
  scan(1000, obstacle_at(0.25, 0));  // 2.5 s at 0.1 m/s
  bench.cycle_at(1000);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(AvoidanceReflexTest, StandingStillUnderAGoToItJudgesTheDriveAboutToStart) {
  bench.post(body_at({}, 1000, 0.0));
  bench.post(go_to(OdometryPoint(3.0, 0.0), 0.4));
  scan(1000, obstacle_at(0.2, 0));
  bench.cycle_at(1000);
  EXPECT_EQ(behaviors().size(), 1u);
}

TEST_F(AvoidanceReflexTest, AnEchoDroppedFromTheNewestScanDoesNotHideTheObstacle) {
  // the obstacle was seen 200 ms ago from 6 cm further back; the newest scan missed it
  bench.post(body_at({0.06, 0.0, 0.0}, 1200, 0.3));
  scan(1000, obstacle_at(0.26, 0));
  ObstacleComplexPercept elsewhere = obstacle_at(1.5, 60);
  scan(1200, elsewhere);
  bench.cycle_at(1200);
  ASSERT_EQ(behaviors().size(), 1u);
  EXPECT_EQ(behaviors()[0].stimulus_ms, 1000);
}

TEST_F(AvoidanceReflexTest, AtMostOneAvoidancePerRefractoryPeriod) {
  for (cranium::TimeMs t = 1000; t <= 2000; t += 100) {
    bench.post(body_at({}, t, 0.3));
    scan(t, obstacle_at(0.15, 10));
    bench.cycle_at(t);
  }
  const auto items = bench.items<SimpleBehavior>();
  ASSERT_EQ(items.size(), 2u);  // at 1000 and at 1800
  EXPECT_EQ(items[0]->created_ms, 1000);
  EXPECT_EQ(items[1]->created_ms, 1800);
}

TEST_F(AvoidanceReflexTest, StaleObstaclePerceptsDoNotCount) {
  bench.post(body_at({}, 1000, 0.3));
  scan(1000, obstacle_at(0.15, 10));
  bench.cycle_at(1000);
  ASSERT_EQ(behaviors().size(), 1u);
  AvoidanceReflexConfig config;
  const cranium::TimeMs later = 1000 + config.refractory_ms + 800;  // the close one is 1.6 s old by now
  bench.post(body_at({}, later, 0.3));
  scan(later, obstacle_at(0.9, 10));  // fresh and far
  bench.cycle_at(later);
  EXPECT_EQ(behaviors().size(), 1u);
}

// Failure mode A (issue 15): beside a wall, a go_to turns the robot in place to face its next
// waypoint; a body corner sweeps towards the wall.
struct TurnInPlaceBesideAWall : AvoidanceReflexTest {
  // a wall point on the left, 0.12 m off the body's side, just in front of the centre: the
  // front-left corner (0.33 m from the centre) would reach it after a turn of about 40 degrees
  static ObstacleComplexPercept wall_point(double x = 0.07) {
    ObstacleComplexPercept o;
    o.points = {RobotPoint(x, 0.32)};
    return o;
  }
  // the robot turns at w (left: > 0) under a go_to whose waypoint is at `bearing_deg`
  void turning_towards(double bearing_deg, double w = 1.0) {
    bench.post(body_at({}, 1000, 0.0, w));
    bench.post(go_to(OdometryPoint(0.5 * unit(deg_to_rad(bearing_deg))), 0.45));
  }
};

TEST_F(TurnInPlaceBesideAWall, ATurnThatEndsBeforeACornerReachesTheWallMakesNone) {
  // 20 degrees left to go: the rotation stops at the waypoint's bearing, short of the wall
  turning_towards(20);
  scan(1000, wall_point());
  bench.cycle_at(1000);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(TurnInPlaceBesideAWall, ATurnThatWouldSweepACornerIntoTheWallBacksOffInsteadOfTurningBack) {
  turning_towards(90);
  scan(1000, wall_point());
  bench.cycle_at(1000);
  const auto items = bench.items<SimpleBehavior>();
  ASSERT_EQ(behaviors().size(), 1u);
  const SimpleBehavior b = behaviors()[0];
  EXPECT_EQ(b.priority, BehaviorPriority::avoidance);
  EXPECT_DOUBLE_EQ(b.turn_rad, 0.0);  // no turn back: the go_to's turn resumes afterwards
  AvoidanceReflexConfig config;
  EXPECT_GT(b.back_off_m, 0.0);       // reverses: the point is ahead of the centre
  EXPECT_LE(b.back_off_m, config.max_back_off_m);
  EXPECT_DOUBLE_EQ(b.speed, config.back_off_speed);
  // from where it backed off, the whole turn to the waypoint keeps the corners off the wall
  const RobotPoint seen_there(0.07 + b.back_off_m, 0.32);
  const BodyMotion turn{0.0, 0.0, deg_to_rad(90), 1.0};
  EXPECT_FALSE(predict_impact(config.footprint, std::vector{seen_there}, turn, 2.0).impact_point);
  EXPECT_GT(footprint_distance(config.footprint, seen_there), config.turn_clearance_m);
  // its CI-index: backed off, heading unchanged
  const cranium::ItemView& item = items.back();
  EXPECT_NEAR(item->index.primary()->x, -b.back_off_m, 1e-12);
  EXPECT_DOUBLE_EQ(*item->index.get(cranium::Dimension("heading")), 0.0);
}

TEST_F(TurnInPlaceBesideAWall, APointBehindTheCentreMakesItBackOffForwards) {
  turning_towards(-90, -1.0);
  scan(1000, wall_point(-0.07));  // turning right, the rear-left corner sweeps into it
  bench.cycle_at(1000);
  ASSERT_EQ(behaviors().size(), 1u);
  EXPECT_LT(behaviors()[0].back_off_m, 0.0);  // forwards
  EXPECT_DOUBLE_EQ(behaviors()[0].turn_rad, 0.0);
}

TEST_F(TurnInPlaceBesideAWall, WithNoRoomToBackOffItTurnsAwayAsWhenDriving) {
  turning_towards(90);
  ObstacleComplexPercept o = wall_point();
  o.points.push_back(RobotPoint(-0.36, 0.0));  // 10 cm behind the rear bumper: no room to reverse
  scan(1000, o);
  bench.cycle_at(1000);
  ASSERT_EQ(behaviors().size(), 1u);
  EXPECT_DOUBLE_EQ(behaviors()[0].back_off_m, 0.0);
  EXPECT_DOUBLE_EQ(behaviors()[0].turn_rad, -deg_to_rad(50));  // the wall is on the left
}

TEST(AvoidanceReflex, RejectsABadConfig) {
  AvoidanceReflexConfig c;
  c.horizon_s = 0.0;
  EXPECT_THROW(AvoidanceReflex{c}, std::invalid_argument);
  c = {};
  c.footprint.front_m = -1.0;
  EXPECT_THROW(AvoidanceReflex{c}, std::invalid_argument);
  c = {};
  c.back_off_speed = 0.0;
  EXPECT_THROW(AvoidanceReflex{c}, std::invalid_argument);
  c = {};
  c.max_back_off_m = kInf;
  EXPECT_THROW(AvoidanceReflex{c}, std::invalid_argument);
}

}  // namespace
}  // namespace cera::test
