#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct ProprioceptionModuleTest : ::testing::Test {
  Bench bench;
  void SetUp() override {
    bench.accept<RawOdometry>("odometry_service")
        .add(std::make_unique<ProprioceptionModule>())
        .build();
  }
  static RawOdometry odometry(Pose2 pose, double v, double w, cranium::TimeMs t) {
    RawOdometry o;
    o.pose = pose;
    o.v = v;
    o.w = w;
    o.time_ms = t;
    return o;
  }
};

TEST_F(ProprioceptionModuleTest, BodyStateCarriesTheOdometryPoseSpeedsAndTime) {
  bench.post(odometry({1.5, -0.25, 0.3}, 0.4, -0.2, 95));
  bench.cycle_at(100);
  const auto items = bench.items<BodyState>();
  ASSERT_EQ(items.size(), 1u);
  const BodyState& b = items[0]->as<BodyState>();
  EXPECT_DOUBLE_EQ(b.pose.x, 1.5);
  EXPECT_DOUBLE_EQ(b.pose.y, -0.25);
  EXPECT_DOUBLE_EQ(b.pose.theta, 0.3);
  EXPECT_DOUBLE_EQ(b.v, 0.4);
  EXPECT_DOUBLE_EQ(b.w, -0.2);
  EXPECT_EQ(b.time_ms, 95);
  EXPECT_EQ(items[0]->index.time(), 95);  // J: sensing time, not commit time
  EXPECT_EQ(items[0]->provenance.size(), 1u);
}

TEST_F(ProprioceptionModuleTest, HeadingIsWrapped) {
  bench.post(odometry({0, 0, 4 * kPi + 0.1}, 0, 0, 10));
  bench.cycle_at(10);
  EXPECT_NEAR(bench.payloads<BodyState>().at(0).pose.theta, 0.1, 1e-12);
}

TEST_F(ProprioceptionModuleTest, BodyStatesAreMadeInOdometryTimeOrder) {
  bench.post(odometry({0.2, 0, 0}, 0, 0, 200));
  bench.post(odometry({0.1, 0, 0}, 0, 0, 100));
  bench.cycle_at(200);
  const auto bodies = bench.payloads<BodyState>();
  ASSERT_EQ(bodies.size(), 2u);
  EXPECT_EQ(bodies[0].time_ms, 100);
  EXPECT_EQ(bodies[1].time_ms, 200);
}

TEST_F(ProprioceptionModuleTest, NonFiniteOdometryIsRejectedWithAClearError) {
  bench.post(odometry({std::nan(""), 0, 0}, 0, 0, 10));
  const std::string error = error_of([&] { bench.cycle_at(10); });
  EXPECT_TRUE(contains(error, "proprioception")) << error;
  EXPECT_TRUE(contains(error, "non-finite")) << error;
}

}  // namespace
}  // namespace cera::test
