#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cera/mission_layer.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using cranium::type_of;
using test::MissionBench;

class PossibleImpactTest : public ::testing::Test {
 protected:
  explicit PossibleImpactTest(PossibleImpactConfig config = {})
      : bench_({type_of<ObstacleComplexPercept>(), type_of<BodyState>(), type_of<SimpleBehavior>()}) {
    bench_.add(std::make_unique<PossibleImpactDetector>(RobotFootprint{}, config));
  }
  // A wall across the robot's path, `x` metres ahead (robot frame at the origin).
  static std::vector<RobotPoint> wall_ahead(double x) {
    std::vector<RobotPoint> points;
    for (int i = -3; i <= 3; ++i) points.push_back({x, 0.1 * i});
    return points;
  }
  std::vector<PossibleImpact> run(std::vector<RobotPoint> points, const BodyState& b, cranium::TimeMs t = 40) {
    bench_.post(b, test::at_index({0, 0}, t));
    bench_.post(test::obstacle(std::move(points)), test::at_index({0, 0}, t));
    bench_.run_at(t);
    return bench_.payloads<PossibleImpact>();
  }
  MissionBench bench_;
};

TEST_F(PossibleImpactTest, DrivingAtAWallPredictsWhenTheBumperTouchesIt) {
  const std::vector<PossibleImpact> out = run(wall_ahead(0.8), test::body({}, 0.45, 0.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(out[0].approaching);
  EXPECT_NEAR(out[0].time_to_impact_s, (0.8 - 0.26) / 0.45, 1e-3);
  EXPECT_NEAR(out[0].point.x(), 0.8, 1e-12);
  EXPECT_NEAR(out[0].distance_m, 0.54, 1e-12);
  const cranium::ItemView item = bench_.items<PossibleImpact>()[0];
  ASSERT_TRUE(item->index.primary());
  EXPECT_NEAR(item->index.primary()->x, 0.8, 1e-12);  // the robot at the origin: both frames agree
  EXPECT_EQ(frame_of(item->index), "odometry");
  EXPECT_EQ(item->provenance.size(), 1u);
}

TEST_F(PossibleImpactTest, AnImpactBeyondTheHorizonIsNoImpact) {
  // 1.0 m at 0.45 m/s: 1.64 s, beyond the 1.5 s horizon; and farther than 0.5 m.
  EXPECT_TRUE(run(wall_ahead(1.0), test::body({}, 0.45, 0.0)).empty());
}

TEST_F(PossibleImpactTest, BackingAwayFromANearWallReportsItWithoutApproaching) {
  const std::vector<PossibleImpact> out = run(wall_ahead(0.45), test::body({}, -0.3, 0.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_FALSE(out[0].approaching);
  EXPECT_TRUE(std::isinf(out[0].time_to_impact_s));
  EXPECT_NEAR(out[0].distance_m, 0.19, 1e-12);
}

TEST_F(PossibleImpactTest, TurningIntoAnObstacleApproachesItAndTurningAwayDoesNot) {
  // Ahead on the right, outside the straight path of the body (|y| > 0.2).
  const RobotPoint post{0.6, -0.35};
  const std::vector<PossibleImpact> away = run({post}, test::body({}, 0.45, +0.9), 40);
  ASSERT_EQ(away.size(), 1u);
  EXPECT_FALSE(away[0].approaching);  // near (0.37 m) but the left turn swings the body clear
  const std::vector<PossibleImpact> into = run({post}, test::body({}, 0.45, -0.9), 80);
  ASSERT_EQ(into.size(), 2u);
  EXPECT_TRUE(into[1].approaching);
  EXPECT_GT(into[1].time_to_impact_s, 0.5);
  EXPECT_LT(into[1].time_to_impact_s, 1.2);
  const std::vector<PossibleImpact> straight = run({post}, test::body({}, 0.45, 0.0), 120);
  EXPECT_FALSE(straight.back().approaching);  // straight on, the body passes beside it
}

TEST_F(PossibleImpactTest, FarObstaclesAreNotReported) {
  EXPECT_TRUE(run(wall_ahead(1.5), test::body({}, 0.0, 0.0)).empty());
  EXPECT_TRUE(run(wall_ahead(0.9), test::body({}, 0.0, 0.5), 80).empty());  // turning in place
}

TEST_F(PossibleImpactTest, StandingStillUnderAGoToPredictsTheDriveToItsTarget) {
  SimpleBehavior go;
  go.kind = SimpleBehaviorKind::go_to;
  go.target = {3.0, 0.0};
  go.speed = 0.45;
  bench_.post(go, test::at_index({3.0, 0.0}, 0));
  const std::vector<PossibleImpact> ahead = run(wall_ahead(0.8), test::body({}, 0.0, 0.0));
  ASSERT_EQ(ahead.size(), 1u);
  EXPECT_TRUE(ahead[0].approaching);
  EXPECT_NEAR(ahead[0].time_to_impact_s, 1.2, 1e-3);

  go.target = {0.0, 3.0};  // to the left: the robot will turn away from the wall first
  bench_.post(go, test::at_index({0.0, 3.0}, 60));
  EXPECT_EQ(run(wall_ahead(0.8), test::body({}, 0.0, 0.0), 80).size(), 1u);  // nothing new
}

TEST_F(PossibleImpactTest, PointsSensedEarlierMoveIntoTheCurrentBodyFrame) {
  // Sensed from the origin; the robot has since moved 0.2 m forward.
  const std::vector<PossibleImpact> out = run(wall_ahead(0.8), test::body({0.2, 0.0, 0.0}, 0.45, 0.0));
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].point.x(), 0.6, 1e-12);
  EXPECT_NEAR(out[0].time_to_impact_s, (0.6 - 0.26) / 0.45, 1e-3);
  EXPECT_DOUBLE_EQ(out[0].sensed_from.x, 0.2);
}

TEST(PossibleImpactDetector, RejectsABadHorizon) {
  EXPECT_THROW(PossibleImpactDetector(RobotFootprint{}, PossibleImpactConfig{0.0}), std::invalid_argument);
  EXPECT_THROW(PossibleImpactDetector(RobotFootprint{}, PossibleImpactConfig{std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace cera
