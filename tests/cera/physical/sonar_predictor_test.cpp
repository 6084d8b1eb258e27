#include "physical_fixture.hpp"

namespace cera::test {
namespace {

// A robot driving among walls: every 100 ms raw odometry and a full sonar scan go into a
// physical workspace holding the proprioception module, the sonar preprocessor and one
// sonar predictor per transducer. `distort` may replace a transducer's reading.
struct SonarPredictorTest : ::testing::Test {
  Bench bench;
  std::vector<SonarTransducer> ring = pioneer_sonars();
  Unicycle base;
  std::vector<Wall> walls;
  std::function<double(int transducer, double range, std::uint64_t scan)> distort =
      [](int, double range, std::uint64_t) { return range; };
  cranium::TimeMs t = 0;
  std::uint64_t scan = 0;

  void SetUp() override {
    bench.accept<RawOdometry>("odometry_service").accept<RawSonarEcho>("sonar_service");
    bench.add(std::make_unique<ProprioceptionModule>())
        .add(std::make_unique<SonarPreprocessor>(ring));
    for (int i = 0; i < 8; ++i) bench.add(std::make_unique<SonarPredictor>(ring[i], i));
    bench.build();
  }

  // One cycle: the base has driven at v for 100 ms, then odometry and a scan come in.
  void step(double v) {
    t += 100;
    ++scan;
    base.follow({v, 0.0, t, -1}, 0.1);
    bench.post(base.odometry(t));
    for (int i = 0; i < 8; ++i)
      bench.post(echo(i, distort(i, sonar_reading(base.pose, ring[i], walls), scan), t, scan));
    bench.cycle_at(t);
  }
  void steps(int n, double v) {
    for (int i = 0; i < n; ++i) step(v);
  }
  std::vector<MismatchPercept> mismatches() const { return bench.payloads<MismatchPercept>(); }
};

TEST_F(SonarPredictorTest, JumpInAReadingIsAMismatchAtTheMeasuredPoint) {
  walls = {{{2.0, -3.0}, {2.0, 3.0}}};
  const double wall = sonar_reading(base.pose, ring[3], walls);
  steps(5, 0.0);
  ASSERT_TRUE(mismatches().empty());
  // something appears 0.8 m in front of transducer 3 and stays
  distort = [](int i, double range, std::uint64_t) { return i == 3 ? 0.8 : range; };
  steps(20, 0.0);

  const auto items = bench.items<MismatchPercept>();
  ASSERT_EQ(items.size(), 1u);  // the new reading is the prediction from then on
  const MismatchPercept& m = items[0]->as<MismatchPercept>();
  EXPECT_EQ(m.transducer, 3);
  EXPECT_DOUBLE_EQ(m.measured_m, 0.8);
  EXPECT_NEAR(m.predicted_m, wall, 1e-9);  // its own earlier echoes of the wall
  EXPECT_EQ(items[0]->index.time(), 600);
  EXPECT_TRUE(near(referent(*items[0], 0), Vec2(0.166, 0.027) + 0.8 * unit(deg_to_rad(10))));
  // a signal: it starts highly active
  EXPECT_EQ(items[0]->signal, cranium::Signal::mismatch);
  EXPECT_DOUBLE_EQ(items[0]->salience, bench.ws().params().signal_salience);
  EXPECT_GT(items[0]->salience, bench.items<SonarSinglePercept>().back()->salience);
}

TEST_F(SonarPredictorTest, MissingEchoWhereOneIsExpectedIsAMismatchAtThePredictedPoint) {
  walls = {{{2.0, -3.0}, {2.0, 3.0}}};
  const double wall = sonar_reading(base.pose, ring[3], walls);
  steps(5, 0.0);
  distort = [](int i, double range, std::uint64_t s) { return i == 3 && s == 6 ? kInf : range; };
  step(0.0);
  const auto items = bench.items<MismatchPercept>();
  ASSERT_EQ(items.size(), 1u);
  const MismatchPercept& m = items[0]->as<MismatchPercept>();
  EXPECT_TRUE(std::isinf(m.measured_m));
  EXPECT_NEAR(m.predicted_m, wall, 1e-9);
  // J: where the echo was expected (the remembered echo point of transducer 3, on its axis)
  EXPECT_TRUE(near(referent(*items[0], 0), Vec2(0.166, 0.027) + wall * unit(deg_to_rad(10)), 1e-9));
}

TEST_F(SonarPredictorTest, SmoothApproachToAWallIsNoMismatch) {
  walls = {{{3.0, -3.0}, {3.0, 1.0}}, {{-1.0, 1.0}, {3.0, 1.0}}};  // ahead, and along the left
  steps(50, 0.4);  // 2 m closer, 0.83 m from the wall at the end
  EXPECT_LT(sonar_reading(base.pose, ring[3], walls), 1.0);
  EXPECT_TRUE(mismatches().empty())
      << mismatches().size() << " mismatches, the first on transducer "
      << mismatches().front().transducer;
}

TEST_F(SonarPredictorTest, TurningAConeOffAWallIsNotADropout) {
  // turning in place in front of a wall: each cone in turn looks too far from the wall's
  // normal to be answered (specular loss), which is not a missing echo
  walls = {{{2.0, -3.0}, {2.0, 3.0}}};
  for (int i = 0; i < 30; ++i) {
    t += 100;
    ++scan;
    base.follow({0.0, 0.5, t, -1}, 0.1);
    bench.post(base.odometry(t));
    for (int k = 0; k < 8; ++k)
      bench.post(echo(k, sonar_reading(base.pose, ring[k], walls), t, scan));
    bench.cycle_at(t);
  }
  EXPECT_TRUE(std::isinf(sonar_reading(base.pose, ring[3], walls)));  // transducer 3 has gone deaf
  EXPECT_TRUE(mismatches().empty()) << mismatches().size() << " mismatches";
}

TEST_F(SonarPredictorTest, StuckSonarWhileDrivingIsCaughtWithinAboutASecond) {
  walls = {{{1.8, -3.0}, {1.8, 3.0}}};
  const double stuck = sonar_reading(base.pose, ring[3], walls);
  distort = [stuck](int i, double range, std::uint64_t) { return i == 3 ? stuck : range; };
  steps(12, 0.4);  // 1.2 s of driving
  const auto items = bench.items<MismatchPercept>();
  ASSERT_FALSE(items.empty());
  const MismatchPercept& m = items[0]->as<MismatchPercept>();
  EXPECT_EQ(m.transducer, 3);
  EXPECT_DOUBLE_EQ(m.measured_m, stuck);
  EXPECT_LT(m.predicted_m, stuck - 0.35);
  EXPECT_GE(*items[0]->index.time(), 500) << "too early: the odometry has not moved the echoes yet";
  EXPECT_LE(*items[0]->index.time(), 1100)
      << "caught after " << *items[0]->index.time() << " ms of driving";
  for (const auto& item : items) EXPECT_EQ(item->as<MismatchPercept>().transducer, 3);
}

TEST_F(SonarPredictorTest, StuckSonarWhileBackingAwayIsCaughtByItsRepeatedReading) {
  // Backing away, each stuck echo predicts the next (own echoes are the nearest points in the
  // cone): only the exact repetition over the transducer's move along its axis tells.
  walls = {{{1.8, -3.0}, {1.8, 3.0}}};
  const double stuck = sonar_reading(base.pose, ring[3], walls);
  distort = [stuck](int i, double range, std::uint64_t) { return i == 3 ? stuck : range; };
  steps(25, -0.4);  // 2.5 s, 1 m back
  const auto items = bench.items<MismatchPercept>();
  ASSERT_FALSE(items.empty());
  const MismatchPercept& m = items[0]->as<MismatchPercept>();
  EXPECT_EQ(m.transducer, 3);
  EXPECT_DOUBLE_EQ(m.measured_m, stuck);
  EXPECT_GT(m.predicted_m, stuck + 0.7);  // the wall is that much farther now
  EXPECT_LE(*items[0]->index.time(), 2500);
  for (const auto& item : items) EXPECT_EQ(item->as<MismatchPercept>().transducer, 3);
}

TEST_F(SonarPredictorTest, BackingAwayFromAWallWithWorkingSonarsIsNoMismatch) {
  walls = {{{1.8, -3.0}, {1.8, 3.0}}, {{-3.0, 1.0}, {1.8, 1.0}}};  // ahead, and along the left
  steps(25, -0.4);
  EXPECT_TRUE(mismatches().empty()) << mismatches().size() << " mismatches, the first on transducer "
                                    << mismatches().front().transducer;
}

TEST_F(SonarPredictorTest, StuckSonarOnAStandingRobotCannotBeTold) {
  walls = {{{1.8, -3.0}, {1.8, 3.0}}};
  const double stuck = sonar_reading(base.pose, ring[3], walls);
  distort = [stuck](int i, double range, std::uint64_t) { return i == 3 ? stuck : range; };
  steps(20, 0.0);
  EXPECT_TRUE(mismatches().empty());
}

TEST_F(SonarPredictorTest, NoRememberedPointInTheConeIsNoPredictionAndNoMismatch) {
  steps(5, 0.3);  // open space: no echo, nothing remembered
  distort = [](int i, double range, std::uint64_t) { return i == 3 ? 1.0 : range; };
  step(0.3);  // a sudden echo, but nothing predicted it
  EXPECT_TRUE(mismatches().empty());
  // and the very first scan in front of a wall predicts nothing either
  Bench fresh;
  fresh.accept<RawSonarEcho>("sonar_service").accept<BodyState>("proprioception");
  fresh.add(std::make_unique<SonarPreprocessor>(ring))
      .add(std::make_unique<SonarPredictor>(ring[3], 3))
      .build();
  fresh.post(echo(3, 0.5, 100, 1));
  fresh.cycle_at(100);
  EXPECT_TRUE(fresh.items<MismatchPercept>().empty());
}

TEST_F(SonarPredictorTest, AtMostOneMismatchPerTransducerPer500Ms) {
  walls = {{{2.0, -3.0}, {2.0, 3.0}}};
  steps(5, 0.0);
  // flickering between the wall and something near: each flick back to the wall deviates
  distort = [](int i, double range, std::uint64_t s) { return i == 3 && s % 2 == 0 ? 0.8 : range; };
  steps(30, 0.0);
  const auto items = bench.items<MismatchPercept>();
  ASSERT_GE(items.size(), 4u);
  for (std::size_t k = 1; k < items.size(); ++k) {
    EXPECT_GE(*items[k]->index.time() - *items[k - 1]->index.time(), 500);
  }
  EXPECT_LE(items.size(), 6u);
}

TEST(SonarPredictorConfig, RejectsBadSettings) {
  const SonarTransducer t = pioneer_sonars()[0];
  EXPECT_TRUE(contains(error_of([&] { SonarPredictor p(t, -1); }), "expected >= 0"));
  EXPECT_TRUE(contains(error_of([&] {
                         SonarPredictor p(t, 0, {0, 0.35, 0.25});
                       }),
                       "memory_ms > 0"));
}

}  // namespace
}  // namespace cera::test
