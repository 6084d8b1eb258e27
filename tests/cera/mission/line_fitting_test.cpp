#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "cranium/random.hpp"
#include "mission/line_fitting.hpp"

namespace cera::mission {
namespace {

// Echo points every `step` metres from a to b, with a little deterministic jitter across.
void add_wall(std::vector<EchoPoint>& out, const Vec2& a, const Vec2& b, double step, cranium::ItemId source,
              cranium::Random& rng) {
  const Vec2 d = (b - a).normalized();
  const Vec2 n{-d.y(), d.x()};
  const int count = static_cast<int>(std::floor((b - a).norm() / step + 1e-9));
  for (int i = 0; i <= count; ++i) out.push_back({a + d * (i * step) + n * rng.uniform(-0.01, 0.01), source});
}

// Walls of falling length, at angles all over the half turn, each from its own source: the fit
// finds every one, strongest (longest) first. Each proposal after the first has to find the
// peak of the votes left once the earlier walls' spots took theirs back, so a stale peak
// (a row maximum kept after its cell lost votes) shows as a missing or repeated wall.
TEST(LineFitting, FindsEveryWallStrongestFirst) {
  cranium::Random rng = cranium::Random(5).stream("walls");
  struct Wall {
    Vec2 a, b;
  };
  const std::vector<Wall> walls = {
      {{-4.0, 3.0}, {4.5, 3.0}},    // 8.5 m
      {{-3.5, -3.2}, {-3.5, 2.5}},  // 5.7 m, at 90 degrees to the first
      {{0.0, -3.0}, {4.0, 0.5}},    // ~5.3 m, diagonal
      {{1.0, 1.5}, {4.5, 1.5}},     // 3.5 m, parallel to the first
      {{-2.5, -2.5}, {-0.2, -0.5}}, // ~3.0 m
      {{2.0, -1.0}, {3.2, 1.0}},    // ~2.3 m
      {{-2.0, 0.0}, {-0.5, 0.0}},   // 1.5 m, parallel to the fourth
  };
  std::vector<EchoPoint> points;
  for (std::size_t w = 0; w < walls.size(); ++w) add_wall(points, walls[w].a, walls[w].b, 0.05, 100 + w, rng);
  const LineFitParams params;
  const std::vector<FittedSegment> found = fit_segments(points, params, {0.3, 0.2});
  ASSERT_EQ(found.size(), walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) {
    SCOPED_TRACE(w);
    ASSERT_EQ(found[w].sources, std::vector<cranium::ItemId>{100 + w});
    const double length = (walls[w].b - walls[w].a).norm();
    EXPECT_NEAR((found[w].b - found[w].a).norm(), length, 0.1);
    const Vec2 dir = (walls[w].b - walls[w].a) / length;
    const Vec2 normal{-dir.y(), dir.x()};
    EXPECT_NEAR(std::abs(normal.dot(found[w].a - walls[w].a)), 0.0, 0.03);
    EXPECT_NEAR(std::abs(normal.dot(found[w].b - walls[w].a)), 0.0, 0.03);
  }
}

// The same points in any order give the same segments (the vote and its take-backs are sums).
TEST(LineFitting, SegmentsDoNotDependOnThePointOrder) {
  cranium::Random rng = cranium::Random(9).stream("walls");
  std::vector<EchoPoint> points;
  add_wall(points, {-3.0, 2.0}, {3.0, 2.0}, 0.05, 1, rng);
  add_wall(points, {2.5, -2.0}, {2.5, 1.5}, 0.05, 2, rng);
  add_wall(points, {-2.0, -1.0}, {1.0, -2.0}, 0.05, 3, rng);
  const LineFitParams params;
  const std::vector<FittedSegment> forward = fit_segments(points, params, {0.0, 0.0});
  std::vector<EchoPoint> reversed(points.rbegin(), points.rend());
  const std::vector<FittedSegment> backward = fit_segments(reversed, params, {0.0, 0.0});
  ASSERT_EQ(forward.size(), 3u);
  ASSERT_EQ(backward.size(), forward.size());
  for (std::size_t i = 0; i < forward.size(); ++i) {
    EXPECT_EQ(backward[i].sources, forward[i].sources);
    EXPECT_EQ(backward[i].support, forward[i].support);
  }
}

}  // namespace
}  // namespace cera::mission
