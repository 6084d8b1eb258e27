#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cera/mission_layer.hpp"
#include "cranium/random.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using cranium::type_of;
using test::MissionBench;

// Echo points every `step` metres from a to b, with a little deterministic jitter across.
std::vector<Vec2> points_along(const Vec2& a, const Vec2& b, double step, std::uint64_t seed = 1) {
  cranium::Random rng = cranium::Random(seed).stream("wall_points");
  const Vec2 d = (b - a).normalized();
  const Vec2 n{-d.y(), d.x()};
  std::vector<Vec2> out;
  const int count = static_cast<int>(std::floor((b - a).norm() / step + 1e-9));
  for (int i = 0; i <= count; ++i) out.push_back(a + d * (i * step) + n * rng.uniform(-0.015, 0.015));
  return out;
}

std::vector<Vec2> concat(std::vector<Vec2> a, const std::vector<Vec2>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

class WallCorridorTest : public ::testing::Test {
 protected:
  WallCorridorTest() : bench_({type_of<ObstacleComplexPercept>()}) {
    bench_.add(std::make_unique<WallCorridorDetector>());
  }
  // Echo points in the robot frame of `from`.
  void see(cranium::TimeMs t, const std::vector<Vec2>& points, const Pose2& from = {}) {
    std::vector<RobotPoint> echoes;
    for (const Vec2& p : points) echoes.emplace_back(p);
    bench_.post(test::obstacle(std::move(echoes), from), test::at_index({0, 0}, t));
    bench_.run_at(t);
  }
  MissionBench bench_;
};

void expect_near(const Vec2& a, const Vec2& b, double tol, const char* what) {
  EXPECT_NEAR(a.x(), b.x(), tol) << what;
  EXPECT_NEAR(a.y(), b.y(), tol) << what;
}

TEST_F(WallCorridorTest, CollinearEchoesMakeAWall) {
  see(100, points_along({-1.0, 1.0}, {1.0, 1.0}, 0.1));
  const std::vector<cranium::ItemView> walls = bench_.items<WallPercept>();
  ASSERT_EQ(walls.size(), 1u);
  const WallPercept& w = walls[0]->as<WallPercept>();
  // a is the right-hand end as the robot (at the origin) sees it, b the left-hand one.
  expect_near(w.a, {1.0, 1.0}, 0.03, "right end");
  expect_near(w.b, {-1.0, 1.0}, 0.03, "left end");
  EXPECT_GE(w.support, 6);
  EXPECT_LE(w.support, 21);
  // J: the midpoint, then the left and right ends.
  const auto refs = walls[0]->index.referents();
  ASSERT_EQ(refs.size(), 3u);
  expect_near(to_vec2(refs[0]), {0.0, 1.0}, 0.03, "midpoint");
  expect_near(to_vec2(refs[1]), w.b, 1e-12, "left referent");
  expect_near(to_vec2(refs[2]), w.a, 1e-12, "right referent");
  ASSERT_EQ(walls[0]->provenance.size(), 1u);
  EXPECT_EQ(walls[0]->provenance[0], bench_.items<ObstacleComplexPercept>()[0]->id);
}

TEST_F(WallCorridorTest, PointsSeenFromSeveralPosesJoinInTheOdometryFrame) {
  // The robot drives along x; each scan sees a piece of the wall at y = 1 (in its own frame).
  for (int k = 0; k < 4; ++k) {
    const Pose2 from{0.5 * k, 0.0, 0.0};
    std::vector<Vec2> local;
    for (const Vec2& p : points_along({0.5 * k - 0.25, 1.0}, {0.5 * k + 0.25, 1.0}, 0.1, k + 1)) {
      local.push_back(from.from_parent(p));
    }
    see(200 * (k + 1), local, from);  // one fit per scan (fit_period_ms apart)
  }
  const std::vector<WallPercept> walls = bench_.payloads<WallPercept>();
  ASSERT_FALSE(walls.empty());
  const WallPercept& w = walls.back();  // the latest, longest version
  EXPECT_NEAR(w.a.y(), 1.0, 0.03);
  EXPECT_NEAR(w.b.y(), 1.0, 0.03);
  EXPECT_NEAR(std::abs(w.a.x() - w.b.x()), 2.0, 0.05);
}

TEST_F(WallCorridorTest, TheSameWallIsNotPostedAgainUnlessItChanges) {
  const std::vector<Vec2> wall = points_along({-1.0, 1.0}, {1.0, 1.0}, 0.1);
  see(40, wall);
  see(240, wall);
  see(440, wall);
  EXPECT_EQ(bench_.items<WallPercept>().size(), 1u);
  see(640, points_along({1.0, 1.0}, {1.6, 1.0}, 0.1, 9));  // it grows by 0.6 m
  const std::vector<WallPercept> walls = bench_.payloads<WallPercept>();
  ASSERT_EQ(walls.size(), 2u);
  EXPECT_NEAR(walls[1].a.x(), 1.6, 0.05);
}

TEST_F(WallCorridorTest, LinesAreRefittedAtMostOncePerFitPeriodWithEveryEchoSinceTheLast) {
  ASSERT_EQ(WallCorridorConfig{}.fit_period_ms, 200);
  see(1000, points_along({-1.0, 1.0}, {0.0, 1.0}, 0.1));  // fitted: a 1 m wall
  ASSERT_EQ(bench_.items<WallPercept>().size(), 1u);
  see(1040, points_along({0.1, 1.0}, {1.0, 1.0}, 0.1, 2));  // gathered, not fitted yet
  EXPECT_EQ(bench_.items<WallPercept>().size(), 1u);
  see(1200, {});  // the next fit sees both halves: the whole 2 m wall
  const std::vector<WallPercept> walls = bench_.payloads<WallPercept>();
  ASSERT_EQ(walls.size(), 2u);
  EXPECT_NEAR((walls[1].b - walls[1].a).norm(), 2.0, 0.05);
}

TEST_F(WallCorridorTest, ScatteredPointsMakeNoWall) {
  cranium::Random rng = cranium::Random(42).stream("scatter");
  std::vector<Vec2> points;
  for (int i = 0; i < 60; ++i) points.push_back({rng.uniform(-2.0, 2.0), rng.uniform(0.5, 3.0)});
  see(40, points);
  EXPECT_TRUE(bench_.items<WallPercept>().empty());
}

TEST_F(WallCorridorTest, RepeatedEchoesFromAFewSpotsAreNotAWall) {
  // A robot standing still: three sonar spots, each echoed many times.
  std::vector<Vec2> points;
  for (int i = 0; i < 40; ++i) {
    for (const Vec2& p : {Vec2{1.0, -0.5}, Vec2{1.0, 0.0}, Vec2{1.0, 0.5}}) points.push_back(p);
  }
  see(40, points);
  EXPECT_TRUE(bench_.items<WallPercept>().empty());
}

TEST_F(WallCorridorTest, ADoorwaySplitsAWallInTwo) {
  see(40, concat(points_along({-2.5, 1.5}, {-0.5, 1.5}, 0.1), points_along({0.5, 1.5}, {2.5, 1.5}, 0.1, 2)));
  const std::vector<WallPercept> walls = bench_.payloads<WallPercept>();
  ASSERT_EQ(walls.size(), 2u);
  for (const WallPercept& w : walls) EXPECT_NEAR((w.b - w.a).norm(), 2.0, 0.05);
}

TEST_F(WallCorridorTest, ParallelWallsOnEitherSideMakeACorridor) {
  see(40, concat(points_along({-1.5, 0.8}, {1.5, 0.8}, 0.1), points_along({-1.2, -0.8}, {1.8, -0.8}, 0.1, 3)));
  EXPECT_EQ(bench_.items<WallPercept>().size(), 2u);
  const std::vector<cranium::ItemView> corridors = bench_.items<CorridorPercept>();
  ASSERT_EQ(corridors.size(), 1u);
  const CorridorPercept& c = corridors[0]->as<CorridorPercept>();
  EXPECT_NEAR(c.width_m, 1.6, 0.03);
  // The axis runs down the middle over the walls' common length; its far end lies ahead.
  expect_near(c.axis_a, {-1.2, 0.0}, 0.05, "near end");
  expect_near(c.axis_b, {1.5, 0.0}, 0.05, "far end");
  expect_near(to_vec2(*corridors[0]->index.primary()), c.axis_b, 1e-12, "J");
  // Seen again: not repeated.
  see(240, concat(points_along({-1.5, 0.8}, {1.5, 0.8}, 0.1), points_along({-1.2, -0.8}, {1.8, -0.8}, 0.1, 3)));
  EXPECT_EQ(bench_.items<CorridorPercept>().size(), 1u);
}

TEST_F(WallCorridorTest, TheFarEndOfACorridorIsTheOneAhead) {
  see(40, concat(points_along({-1.5, 0.8}, {1.5, 0.8}, 0.1), points_along({-1.5, -0.8}, {1.5, -0.8}, 0.1, 3)),
      Pose2{0.0, 0.0, kPi});  // facing -x
  const std::vector<CorridorPercept> corridors = bench_.payloads<CorridorPercept>();
  ASSERT_EQ(corridors.size(), 1u);
  EXPECT_LT(corridors[0].axis_b.x(), corridors[0].axis_a.x());
}

TEST_F(WallCorridorTest, WallsOnOneSideOrTooFarApartAreNoCorridor) {
  see(40, concat(points_along({-1.5, 0.8}, {1.5, 0.8}, 0.1), points_along({-1.5, 1.8}, {1.5, 1.8}, 0.1, 2)));
  EXPECT_EQ(bench_.items<WallPercept>().size(), 2u);
  EXPECT_TRUE(bench_.items<CorridorPercept>().empty());
  see(5000, concat(points_along({-1.5, 1.6}, {1.5, 1.6}, 0.1, 4), points_along({-1.5, -1.6}, {1.5, -1.6}, 0.1, 5)));
  EXPECT_TRUE(bench_.items<CorridorPercept>().empty());  // 3.2 m apart: wider than 3 m
}

TEST_F(WallCorridorTest, EchoesAreForgottenAfterTheMemorySpan) {
  const std::vector<Vec2> wall = points_along({-1.0, 1.0}, {1.0, 1.0}, 0.1);
  see(0, wall);
  see(1000, {{3.0, 3.0}});
  EXPECT_EQ(bench_.items<WallPercept>().size(), 1u);
  // Half the wall 3.5 s later is too little on its own: the old half is gone.
  see(3500, points_along({-1.0, 1.0}, {-0.6, 1.0}, 0.1));
  EXPECT_EQ(bench_.items<WallPercept>().size(), 1u);
  // The whole wall again, long after it was last seen, is news again.
  see(7000, wall);
  EXPECT_EQ(bench_.items<WallPercept>().size(), 2u);
}

TEST(WallCorridorDetector, RejectsBadConfig) {
  const auto with = [](auto change) {
    WallCorridorConfig c;
    change(c);
    return c;
  };
  EXPECT_THROW(WallCorridorDetector(with([](auto& c) { c.memory_ms = 0; })), std::invalid_argument);
  EXPECT_THROW(WallCorridorDetector(with([](auto& c) { c.fit_period_ms = -1; })), std::invalid_argument);
  EXPECT_THROW(WallCorridorDetector(with([](auto& c) { c.min_support = 1; })), std::invalid_argument);
  EXPECT_THROW(WallCorridorDetector(with([](auto& c) { c.min_length_m = 0.0; })), std::invalid_argument);
  EXPECT_THROW(WallCorridorDetector(with([](auto& c) { c.inlier_distance_m = -0.1; })), std::invalid_argument);
  EXPECT_THROW(WallCorridorDetector(with([](auto& c) { c.parallel_tolerance_deg = 95.0; })), std::invalid_argument);
}

}  // namespace
}  // namespace cera
