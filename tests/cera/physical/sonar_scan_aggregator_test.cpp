#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct SonarScanAggregatorTest : ::testing::Test {
  Bench bench;
  std::vector<SonarTransducer> ring = pioneer_sonars();
  void SetUp() override {
    bench.accept<RawSonarEcho>("sonar_service")
        .accept<BodyState>("proprioception")
        .add(std::make_unique<SonarPreprocessor>(ring))
        .add(std::make_unique<SonarScanAggregator>(8))
        .build();
  }
  Vec2 point(int t, double range) const {
    return Vec2(ring[t].x, ring[t].y) + range * unit(ring[t].heading);
  }
};

TEST_F(SonarScanAggregatorTest, CompleteScanIsOnePerceptWithReadingsSortedByTransducer) {
  const double ranges[8] = {kInf, 2.0, 1.5, 0.9, 1.1, kInf, 3.0, kInf};
  for (int t = 7; t >= 0; --t) bench.post(echo(t, ranges[t], 300, 4));
  bench.post(body_at({0.5, 0.0, 0.1}, 300));
  bench.cycle_at(300);
  bench.cycle_at(310);  // the body state is there; the scan is already made

  const auto items = bench.items<SonarScanPercept>();
  ASSERT_EQ(items.size(), 1u);
  const SonarScanPercept& scan = items[0]->as<SonarScanPercept>();
  EXPECT_EQ(scan.scan, 4u);
  ASSERT_EQ(scan.readings.size(), 8u);
  for (int t = 0; t < 8; ++t) {
    EXPECT_EQ(scan.readings[t].transducer, t);
    EXPECT_EQ(scan.readings[t].echo, std::isfinite(ranges[t]));
  }
  EXPECT_DOUBLE_EQ(scan.readings[2].range_m, 1.5);
  EXPECT_EQ(items[0]->provenance.size(), 8u);
  // CJ: the nearest echo (transducer 3), the echoes of largest (1) and smallest (6) bearing
  EXPECT_TRUE(near(referent(*items[0], 0), point(3, 0.9)));
  EXPECT_TRUE(near(referent(*items[0], 1), point(1, 2.0)));
  EXPECT_TRUE(near(referent(*items[0], 2), point(6, 3.0)));
  EXPECT_EQ(items[0]->index.time(), 300);
}

TEST_F(SonarScanAggregatorTest, LaterScanPostsTheEarlierPartialOne) {
  for (int t = 0; t < 5; ++t) bench.post(echo(t, 1.0, 100, 1));
  bench.cycle_at(100);
  EXPECT_TRUE(bench.items<SonarScanPercept>().empty());  // still waiting for 5, 6, 7

  bench.post(echo(0, 1.2, 200, 2));
  bench.cycle_at(200);
  auto scans = bench.payloads<SonarScanPercept>();
  ASSERT_EQ(scans.size(), 1u);
  EXPECT_EQ(scans[0].scan, 1u);
  EXPECT_EQ(scans[0].readings.size(), 5u);

  for (int t = 1; t < 8; ++t) bench.post(echo(t, 1.2, 200, 2));
  bench.cycle_at(210);
  scans = bench.payloads<SonarScanPercept>();
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[1].scan, 2u);
  EXPECT_EQ(scans[1].readings.size(), 8u);
}

TEST_F(SonarScanAggregatorTest, ReadingOfAScanAlreadyPostedIsDropped) {
  for (int t = 0; t < 8; ++t) bench.post(echo(t, 1.0, 100, 1));
  bench.cycle_at(100);
  bench.post(echo(3, 0.7, 100, 1));  // a duplicate arriving late
  bench.cycle_at(150);
  ASSERT_EQ(bench.payloads<SonarScanPercept>().size(), 1u);
  for (int t = 0; t < 8; ++t) bench.post(echo(t, 1.0, 200, 2));
  bench.cycle_at(200);
  const auto scans = bench.payloads<SonarScanPercept>();
  ASSERT_EQ(scans.size(), 2u);
  EXPECT_EQ(scans[1].readings.size(), 8u);
}

TEST_F(SonarScanAggregatorTest, ScanWithoutEchoesPointsAheadAtMaxRange) {
  for (int t = 0; t < 8; ++t) bench.post(echo(t, kInf, 100, 1));
  bench.cycle_at(100);
  const auto items = bench.items<SonarScanPercept>();
  ASSERT_EQ(items.size(), 1u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_TRUE(near(referent(*items[0], i), {5.0, 0.0}));
}

TEST_F(SonarScanAggregatorTest, OutOfRangeTransducerIsAClearError) {
  Bench small;
  small.accept<SonarSinglePercept>().add(std::make_unique<SonarScanAggregator>(4)).build();
  SonarSinglePercept p;
  p.transducer = 5;
  small.post(p);
  const std::string error = error_of([&] { small.cycle_at(10); });
  EXPECT_TRUE(contains(error, "transducer 5")) << error;
  EXPECT_TRUE(contains(error, "expected 0..3")) << error;
}

TEST(SonarScanAggregatorConfig, NeedsAtLeastOneTransducer) {
  EXPECT_TRUE(contains(error_of([] { SonarScanAggregator a(0); }), "expected >= 1"));
}

}  // namespace
}  // namespace cera::test
