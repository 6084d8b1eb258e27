#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "cera/mission_layer.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using cranium::type_of;
using test::MissionBench;
using test::sonar_reading;
using test::sonar_scan;


class NearestObstacleTest : public ::testing::Test {
 protected:
  NearestObstacleTest() : bench_({type_of<SonarScanPercept>()}) {
    bench_.add(std::make_unique<NearestObstacleDetector>());
  }
  void scan(cranium::TimeMs t, std::vector<SonarScanPercept::Reading> readings, const Pose2& from = {}) {
    bench_.post(sonar_scan(from, std::move(readings)), test::at_index({0, 0}, t));
    bench_.run_at(t);
  }
  MissionBench bench_;
};

TEST_F(NearestObstacleTest, ReportsTheEchoNearestTheBodyOutline) {
  // The side echo is nearer the robot's centre (0.44 m against 0.47 m), but the front one is
  // nearer its outline (0.20 m against 0.24 m): distance is from the footprint.
  const Pose2 from{3.0, 1.0, 0.5};
  scan(100, {sonar_reading(0, 0.3), sonar_reading(3, 0.3), sonar_reading(6, 1.5), sonar_reading(5, kInf)}, from);
  const std::vector<cranium::ItemView> out = bench_.items<NearestObstacle>();
  ASSERT_EQ(out.size(), 1u);
  const NearestObstacle& o = out[0]->as<NearestObstacle>();
  const Vec2 expected = Vec2{0.166, 0.027} + 0.3 * unit(deg_to_rad(10));
  EXPECT_NEAR(o.point.x(), expected.x(), 1e-12);
  EXPECT_NEAR(o.point.y(), expected.y(), 1e-12);
  EXPECT_NEAR(o.distance_m, expected.x() - 0.26, 1e-12);  // straight ahead of the front edge
  EXPECT_NEAR(o.bearing, std::atan2(expected.y(), expected.x()), 1e-12);
  EXPECT_DOUBLE_EQ(o.sensed_from.x, 3.0);
  // J: the point, in the odometry frame (the mission workspace's), at the scan's time; made from
  // the scan.
  const OdometryPoint j = referent_in<OdometryFrame>(out[0]->index);
  EXPECT_NEAR((j - from.to_odometry(RobotPoint(expected))).norm(), 0.0, 1e-12);
  EXPECT_EQ(out[0]->index.time(), 100);
  ASSERT_EQ(out[0]->provenance.size(), 1u);
  EXPECT_EQ(out[0]->provenance[0], bench_.items<SonarScanPercept>()[0]->id);
}

TEST_F(NearestObstacleTest, ASideEchoIsMeasuredFromTheSide) {
  scan(40, {sonar_reading(7, 0.5), sonar_reading(3, 1.2)});
  const NearestObstacle o = bench_.payloads<NearestObstacle>().at(0);
  EXPECT_NEAR(o.point.y(), -0.636, 1e-9);
  EXPECT_NEAR(o.distance_m, 0.636 - 0.2, 1e-9);
  EXPECT_NEAR(o.bearing, std::atan2(-0.636, 0.069), 1e-9);
}

TEST_F(NearestObstacleTest, EchoesFartherThanTwoMetresAndNoEchoesAreNotReported) {
  scan(40, {sonar_reading(3, 2.4), sonar_reading(4, kInf), sonar_reading(2, 4.9)});
  EXPECT_TRUE(bench_.items<NearestObstacle>().empty());
  scan(80, {});
  EXPECT_TRUE(bench_.items<NearestObstacle>().empty());
  scan(120, {sonar_reading(3, 2.05)});  // 1.93 m from the front edge
  EXPECT_EQ(bench_.items<NearestObstacle>().size(), 1u);
}

TEST_F(NearestObstacleTest, OnlyTheNewestScanCounts) {
  // Two scans arrive in one cycle: the older, nearer echo is history.
  bench_.post(sonar_scan({}, {sonar_reading(3, 0.4)}), test::at_index({0, 0}, 0));
  bench_.post(sonar_scan({}, {sonar_reading(3, 1.0)}), test::at_index({0, 0}, 40));
  bench_.run_at(40);
  const std::vector<NearestObstacle> out = bench_.payloads<NearestObstacle>();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].point.x(), 0.166 + 1.0 * std::cos(deg_to_rad(10)), 1e-9);
}

TEST(NearestObstacleDetector, RejectsAFootprintWithoutSize) {
  EXPECT_THROW(NearestObstacleDetector(RobotFootprint{0.0, 0.26, 0.2}), std::invalid_argument);
  EXPECT_THROW(NearestObstacleDetector(RobotFootprint{0.26, 0.26, std::nan("")}), std::invalid_argument);
}

}  // namespace
}  // namespace cera
