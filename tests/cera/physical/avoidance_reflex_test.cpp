#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct AvoidanceReflexTest : ::testing::Test {
  Bench bench;
  void SetUp() override {
    bench.accept<NearestObstacle>("mission")
        .accept<PossibleImpact>("mission")
        .accept<BodyState>("proprioception")
        .add(std::make_unique<AvoidanceReflex>())
        .build();
  }
  static NearestObstacle nearest(double distance, double bearing_deg) {
    NearestObstacle n;
    n.bearing = deg_to_rad(bearing_deg);
    n.distance_m = distance;
    n.point = (distance + 0.25) * unit(n.bearing);
    return n;
  }
  static PossibleImpact impact(double distance, double bearing_deg, bool approaching, double tti) {
    PossibleImpact i;
    i.point = (distance + 0.25) * unit(deg_to_rad(bearing_deg));
    i.distance_m = distance;
    i.approaching = approaching;
    i.time_to_impact_s = tti;
    return i;
  }
  std::vector<SimpleBehavior> behaviors() const { return bench.payloads<SimpleBehavior>(); }
};

TEST_F(AvoidanceReflexTest, CloseObstacleBeingApproachedMakesAnAvoidance) {
  bench.post(body_at({}, 1000, 0.3));
  bench.post(nearest(0.25, 20));
  bench.post(impact(0.25, 20, true, 0.8));
  bench.cycle_at(1000);
  const auto items = bench.items<SimpleBehavior>();
  ASSERT_EQ(items.size(), 1u);
  const SimpleBehavior& b = items[0]->as<SimpleBehavior>();
  EXPECT_EQ(b.kind, SimpleBehaviorKind::avoid_obstacle);
  EXPECT_EQ(b.priority, BehaviorPriority::avoidance);
  EXPECT_DOUBLE_EQ(b.turn_rad, -deg_to_rad(50));  // obstacle on the left: turn right
  EXPECT_EQ(b.stimulus_ms, 1000);
  EXPECT_DOUBLE_EQ(items[0]->salience, 1.0);
  EXPECT_DOUBLE_EQ(*items[0]->index.get(cranium::Dimension("heading")), -deg_to_rad(50));
}

TEST_F(AvoidanceReflexTest, ObstacleOnTheRightMakesItTurnLeft) {
  bench.post(impact(0.2, -30, true, 0.5));
  bench.cycle_at(1000);
  ASSERT_EQ(behaviors().size(), 1u);
  EXPECT_DOUBLE_EQ(behaviors()[0].turn_rad, deg_to_rad(50));
}

TEST_F(AvoidanceReflexTest, CloseObstacleNotApproachedMakesNone) {
  bench.post(body_at({}, 1000, 0.3));
  bench.post(nearest(0.2, 90));              // alongside, not ahead
  bench.post(impact(0.2, 90, false, kInf));  // steering away
  bench.cycle_at(1000);
  bench.post(body_at({}, 1100, 0.0));
  bench.post(nearest(0.2, 0));  // ahead, but standing still
  bench.cycle_at(1100);
  bench.post(body_at({}, 1200, -0.2));
  bench.post(nearest(0.2, 0));  // ahead, backing away from it
  bench.cycle_at(1200);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(AvoidanceReflexTest, ApproachedObstacleFarAwayMakesNone) {
  bench.post(body_at({}, 1000, 0.4));
  bench.post(nearest(0.8, 0));
  bench.post(impact(0.8, 0, true, 2.0));
  bench.cycle_at(1000);
  bench.post(impact(0.8, 0, true, 0.5));  // soon, but not close
  bench.cycle_at(1100);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(AvoidanceReflexTest, ImpactTooFarInTheFutureMakesNone) {
  bench.post(impact(0.25, 0, true, 3.0));
  bench.cycle_at(1000);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(AvoidanceReflexTest, CloseObstacleAheadWhileDrivingForwardMakesAnAvoidance) {
  bench.post(body_at({}, 1000, 0.3));
  bench.cycle_at(1000);
  bench.post(nearest(0.25, -10));  // no impact estimate at all
  bench.cycle_at(1100);
  ASSERT_EQ(behaviors().size(), 1u);
  EXPECT_DOUBLE_EQ(behaviors()[0].turn_rad, deg_to_rad(50));
}

TEST_F(AvoidanceReflexTest, AnImpactEstimateOfNoApproachOverridesTheNearestObstacle) {
  bench.post(body_at({}, 1000, 0.3));
  bench.post(nearest(0.2, 10));              // close and nearly ahead ...
  bench.post(impact(0.2, 10, false, kInf));  // ... but the roll-out says the robot misses it
  bench.cycle_at(1000);
  bench.post(body_at({}, 1100, 0.3));
  bench.post(nearest(0.15, 50));  // a wall alongside, no impact estimate: not in the way
  bench.cycle_at(1100);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(AvoidanceReflexTest, AtMostOneAvoidancePerRefractoryPeriod) {
  bench.post(body_at({}, 1000, 0.3));
  for (cranium::TimeMs t = 1000; t <= 2000; t += 100) {
    bench.post(impact(0.2, 10, true, 0.5));
    bench.cycle_at(t);
  }
  const auto items = bench.items<SimpleBehavior>();
  ASSERT_EQ(items.size(), 2u);  // at 1000 and at 1800
  EXPECT_EQ(items[0]->created_ms, 1000);
  EXPECT_EQ(items[1]->created_ms, 1800);
}

TEST_F(AvoidanceReflexTest, StaleObstaclePerceptsDoNotCount) {
  bench.post(body_at({}, 1000, 0.3));
  bench.post(impact(0.2, 10, true, 0.5));
  bench.post(nearest(0.2, 10));
  AvoidanceReflexConfig config;
  // (the first cycle triggers; what matters is that 600 ms later the same percepts do not)
  bench.cycle_at(1000);
  ASSERT_EQ(behaviors().size(), 1u);
  bench.post(nearest(0.9, 10));  // fresh and far; the close ones are 1.6 s old by now
  bench.cycle_at(1000 + config.refractory_ms + 800);
  EXPECT_EQ(behaviors().size(), 1u);
}

}  // namespace
}  // namespace cera::test
