#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct ObstacleAggregatorTest : ::testing::Test {
  Bench bench;
  std::vector<SonarTransducer> ring = pioneer_sonars();
  void SetUp() override {
    bench.accept<SonarScanPercept>("sonar_scan_aggregator")
        .add(std::make_unique<ObstacleAggregator>(ObstacleAggregatorConfig{0.4}))
        .build();
  }
  SonarScanPercept scan_of(const std::vector<double>& ranges) const {
    SonarScanPercept s;
    s.scan = 9;
    s.sensed_from = {3.0, 1.0, 0.2};
    for (int t = 0; t < static_cast<int>(ranges.size()); ++t) {
      const SonarTransducer& x = ring[static_cast<std::size_t>(t)];
      s.readings.push_back({t,
                            ranges[static_cast<std::size_t>(t)],
                            std::isfinite(ranges[static_cast<std::size_t>(t)]),
                            {x.x, x.y},
                            x.heading,
                            x.cone_half_angle,
                            x.max_range});
    }
    return s;
  }
  Vec2 point(int t, double range) const {
    return Vec2(ring[t].x, ring[t].y) + range * unit(ring[t].heading);
  }
  void post_scan(const std::vector<double>& ranges) {
    cranium::PostOptions o;
    o.index.set_time(777);
    bench.post(scan_of(ranges), o);
    bench.cycle_at(800);
  }
};

TEST_F(ObstacleAggregatorTest, NeighbouringCloseEchoesAreOneObstacle) {
  // something 0.8 m ahead seen by transducers 2, 3, 4 (echo points 0.28-0.32 m apart)
  post_scan({kInf, kInf, 0.75, 0.64, 0.66, kInf, kInf, kInf});
  const auto items = bench.items<ObstacleComplexPercept>();
  ASSERT_EQ(items.size(), 1u);
  const ObstacleComplexPercept& o = items[0]->as<ObstacleComplexPercept>();
  EXPECT_EQ(o.transducers, (std::vector<int>{2, 3, 4}));
  ASSERT_EQ(o.points.size(), 3u);
  EXPECT_TRUE(near(o.points[0], point(2, 0.75)));
  EXPECT_TRUE(near(o.points[2], point(4, 0.66)));
  EXPECT_DOUBLE_EQ(o.sensed_from.x, 3.0);
  // CJ: j = the nearest point (transducer 3's), left / right = the points of extreme bearing
  const Vec2 expected_nearest = point(3, 0.64);
  EXPECT_TRUE(near(referent(*items[0], 0), expected_nearest));
  EXPECT_DOUBLE_EQ(o.nearest_m, expected_nearest.norm());
  EXPECT_TRUE(near(referent(*items[0], 1), o.points[0]));
  EXPECT_TRUE(near(referent(*items[0], 2), o.points[2]));
  EXPECT_EQ(items[0]->index.time(), 777);
  EXPECT_EQ(items[0]->provenance,
            std::vector<cranium::ItemId>{bench.items<SonarScanPercept>().at(0)->id});
}

TEST_F(ObstacleAggregatorTest, EchoesFarApartAreTwoObstacles) {
  post_scan({kInf, kInf, kInf, 1.0, 3.0, kInf, kInf, kInf});
  const auto o = bench.payloads<ObstacleComplexPercept>();
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0].transducers, std::vector<int>{3});
  EXPECT_EQ(o[1].transducers, std::vector<int>{4});
}

TEST_F(ObstacleAggregatorTest, MissingEchoInBetweenSplitsTheObstacle) {
  post_scan({kInf, kInf, 0.3, kInf, 0.3, kInf, kInf, kInf});
  const auto o = bench.payloads<ObstacleComplexPercept>();
  ASSERT_EQ(o.size(), 2u);
  EXPECT_EQ(o[0].transducers, std::vector<int>{2});
  EXPECT_EQ(o[1].transducers, std::vector<int>{4});
}

TEST_F(ObstacleAggregatorTest, NoEchoNoObstacle) {
  post_scan(std::vector<double>(8, kInf));
  EXPECT_TRUE(bench.items<ObstacleComplexPercept>().empty());
}

TEST(ObstacleAggregatorConfig, RejectsANonPositiveJoinDistance) {
  EXPECT_TRUE(contains(error_of([] { ObstacleAggregator a({0.0}); }), "join_distance_m"));
}

}  // namespace
}  // namespace cera::test
