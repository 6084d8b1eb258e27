#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct SonarPreprocessorTest : ::testing::Test {
  Bench bench;
  std::vector<SonarTransducer> ring = pioneer_sonars();
  void SetUp() override {
    bench.accept<RawSonarEcho>("sonar_service")
        .accept<RawOdometry>("odometry_service")
        .add(std::make_unique<ProprioceptionModule>())
        .add(std::make_unique<SonarPreprocessor>(ring))
        .build();
  }
};

TEST_F(SonarPreprocessorTest, EchoIsJIndexedAtTheEchoPointWithTheConeEdges) {
  bench.post(echo(1, 2.0, 480, 7));
  bench.cycle_at(500);
  const auto items = bench.items<SonarSinglePercept>();
  ASSERT_EQ(items.size(), 1u);
  const SonarSinglePercept& p = items[0]->as<SonarSinglePercept>();
  EXPECT_TRUE(p.echo);
  EXPECT_DOUBLE_EQ(p.range_m, 2.0);
  EXPECT_EQ(p.transducer, 1);
  EXPECT_EQ(p.scan, 7u);
  EXPECT_TRUE(near(p.sensor_position, {0.114, 0.119}));
  EXPECT_DOUBLE_EQ(p.sensor_heading, deg_to_rad(50));
  EXPECT_DOUBLE_EQ(p.cone_half_angle, deg_to_rad(15));

  // j = sensor + range * unit(heading); left and right at heading +/- half angle, same range
  const Vec2 sensor{0.114, 0.119};
  ASSERT_EQ(items[0]->index.referents().size(), 3u);
  EXPECT_TRUE(near(referent(*items[0], 0),
                   sensor + 2.0 * Vec2(std::cos(deg_to_rad(50)), std::sin(deg_to_rad(50)))));
  EXPECT_TRUE(near(referent(*items[0], 1),
                   sensor + 2.0 * Vec2(std::cos(deg_to_rad(65)), std::sin(deg_to_rad(65)))));
  EXPECT_TRUE(near(referent(*items[0], 2),
                   sensor + 2.0 * Vec2(std::cos(deg_to_rad(35)), std::sin(deg_to_rad(35)))));
  EXPECT_EQ(items[0]->index.time(), 480);
  EXPECT_EQ(items[0]->index.get(cranium::Dimension("range")), 2.0);
}

TEST_F(SonarPreprocessorTest, NoEchoIsAPerceptOnTheAxisAtMaxRange) {
  bench.post(echo(3, kInf, 100, 1));
  bench.cycle_at(100);
  const auto items = bench.items<SonarSinglePercept>();
  ASSERT_EQ(items.size(), 1u);
  const SonarSinglePercept& p = items[0]->as<SonarSinglePercept>();
  EXPECT_FALSE(p.echo);
  EXPECT_TRUE(std::isinf(p.range_m));
  EXPECT_TRUE(near(referent(*items[0], 0), Vec2(0.166, 0.027) + 5.0 * unit(deg_to_rad(10))));
  EXPECT_TRUE(near(referent(*items[0], 1), Vec2(0.166, 0.027) + 5.0 * unit(deg_to_rad(25))));
  EXPECT_EQ(items[0]->index.get(cranium::Dimension("range")), 5.0);
}

TEST_F(SonarPreprocessorTest, ReadingUnderMinRangeIsNoEcho) {
  bench.post(echo(0, 0.05, 100, 1));
  bench.cycle_at(100);
  const SonarSinglePercept p = bench.payloads<SonarSinglePercept>().at(0);
  EXPECT_FALSE(p.echo);
  EXPECT_TRUE(std::isinf(p.range_m));
}

TEST_F(SonarPreprocessorTest, SensedFromIsTheOdometryPoseNearestTheSensingTime) {
  Unicycle base;
  base.pose = {1.0, 2.0, 0.5};
  bench.post(base.odometry(100));
  bench.cycle_at(100);
  base.pose = {1.2, 2.1, 0.6};
  bench.post(base.odometry(200));
  bench.cycle_at(200);
  bench.post(echo(2, 1.0, 110, 1));  // an old reading: sensed near the first pose
  bench.post(echo(4, 1.0, 260, 2));  // a new one: the latest pose
  bench.cycle_at(260);
  const auto percepts = bench.payloads<SonarSinglePercept>();
  ASSERT_EQ(percepts.size(), 2u);
  EXPECT_DOUBLE_EQ(percepts[0].sensed_from.x, 1.0);
  EXPECT_DOUBLE_EQ(percepts[0].sensed_from.theta, 0.5);
  EXPECT_DOUBLE_EQ(percepts[1].sensed_from.x, 1.2);
  EXPECT_DOUBLE_EQ(percepts[1].sensed_from.theta, 0.6);
}

TEST_F(SonarPreprocessorTest, OutOfRangeTransducerIsAClearError) {
  bench.post(echo(8, 1.0, 100, 1));
  const std::string error = error_of([&] { bench.cycle_at(100); });
  EXPECT_TRUE(contains(error, "sonar_preprocessor")) << error;
  EXPECT_TRUE(contains(error, "transducer 8")) << error;
  EXPECT_TRUE(contains(error, "expected 0..7")) << error;
}

TEST_F(SonarPreprocessorTest, NegativeOrNanRangeIsAClearError) {
  bench.post(echo(1, -0.5, 100, 1));
  std::string error = error_of([&] { bench.cycle_at(100); });
  EXPECT_TRUE(contains(error, "expected a range >= 0 or +infinity")) << error;
  bench.post(echo(1, std::nan(""), 200, 2));
  error = error_of([&] { bench.cycle_at(200); });
  EXPECT_TRUE(contains(error, "expected a range >= 0 or +infinity")) << error;
}

TEST(SonarPreprocessorConfig, RejectsBadTransducers) {
  EXPECT_TRUE(contains(error_of([] { SonarPreprocessor p({}); }), "at least one"));
  std::vector<SonarTransducer> ring = pioneer_sonars();
  ring[2].min_range = 6.0;
  EXPECT_TRUE(contains(error_of([&] { SonarPreprocessor p(ring); }), "sonar transducer 2"));
}

}  // namespace
}  // namespace cera::test
