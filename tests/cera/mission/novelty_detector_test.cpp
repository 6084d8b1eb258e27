#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "cera/mission_layer.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using cranium::type_of;
using test::blank_rows;
using test::draw_grid;
using test::MissionBench;
using test::put;

// Maps drawn as walls everywhere, with free rectangles carved in, and unknown rectangles
// beyond some of their ends. Cells are 0.1 m; rectangles are inclusive cell ranges.
struct Sketch {
  std::vector<std::string> rows;
  Sketch(int w, int h) : rows(blank_rows(w, h, '#')) {}
  Sketch& fill(int x0, int y0, int x1, int y1, char c) {
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) put(rows, x, y, c);
    }
    return *this;
  }
  OccupancyGrid grid() const { return draw_grid(rows); }
};

Vec2 centre(int ix, int iy) { return {0.1 * ix + 0.05, 0.1 * iy + 0.05}; }

// A plus of corridors (1.1 m wide) around cell (40, 40), each arm ending in unknown space:
// east 1.5 m, north 2.0 m, west 2.5 m, south 3.0 m from the centre. (Arms this long keep the
// diagonal scans inside the walls.)
OccupancyGrid plus_map() {
  Sketch s(90, 90);
  s.fill(35, 35, 55, 45, '.').fill(56, 35, 65, 45, '?');  // east
  s.fill(35, 35, 45, 60, '.').fill(35, 61, 45, 70, '?');  // north
  s.fill(15, 35, 45, 45, '.').fill(5, 35, 14, 45, '?');   // west
  s.fill(35, 10, 45, 45, '.').fill(35, 0, 45, 9, '?');    // south
  return s.grid();
}

class NoveltyTest : public ::testing::Test {
 protected:
  explicit NoveltyTest(NoveltyDetectorConfig config = {}) : bench_({type_of<MapPercept>()}) {
    bench_.add(std::make_unique<NoveltyDetector>(config));
  }
  std::vector<cranium::ItemView> detect(const OccupancyGrid& grid, const Pose2& robot, cranium::TimeMs t = 500) {
    bench_.post(test::map_percept(grid, robot), test::at_index(robot.position(), t));
    bench_.run_at(t);
    return bench_.items<NoveltyPercept>();
  }
  MissionBench bench_;
};

TEST_F(NoveltyTest, AFreeCorridorRunningIntoUnknownSpaceIsNovel) {
  // A corridor (y 10..20) closed at the west, open to unknown space at the east (x >= 31).
  Sketch s(45, 30);
  s.fill(2, 10, 30, 20, '.').fill(31, 10, 44, 20, '?');
  const Pose2 robot{centre(5, 15).x(), centre(5, 15).y(), 0.0};
  const std::vector<cranium::ItemView> out = detect(s.grid(), robot);
  ASSERT_EQ(out.size(), 1u);  // the scan east and the frontier there are one place
  const NoveltyPercept& n = out[0]->as<NoveltyPercept>();
  EXPECT_NEAR(n.target.x(), centre(30, 15).x(), 1e-9);
  EXPECT_NEAR(n.target.y(), centre(30, 15).y(), 1e-9);
  EXPECT_NEAR(n.bearing, 0.0, 1e-9);
  EXPECT_NEAR(n.path_distance_m, 2.5, 1e-9);
  // The open unknown region behind the opening: 14 x 11 cells less the rows against its walls.
  EXPECT_EQ(n.unknown_cells, 14 * 9);
  EXPECT_DOUBLE_EQ(n.robot.x(), robot.x);
  // J: the primary j-referent is the novelty's place (odometry frame), now; made from the map.
  ASSERT_TRUE(out[0]->index.primary());
  EXPECT_DOUBLE_EQ(out[0]->index.primary()->x, n.target.x());
  EXPECT_DOUBLE_EQ(out[0]->index.primary()->y, n.target.y());
  EXPECT_EQ(out[0]->index.time(), 500);
  EXPECT_EQ(out[0]->signal, cranium::Signal::novelty);
  ASSERT_EQ(out[0]->provenance.size(), 1u);
  EXPECT_EQ(out[0]->provenance[0], bench_.items<MapPercept>()[0]->id);
}

TEST_F(NoveltyTest, UnknownSpaceRightBesideTheRobotIsNoPlaceToGo) {
  // The corridor of the previous test, with the robot 0.3 m from the opening: reaching it would
  // mean not moving at all. 0.6 m away, it is a target again.
  Sketch s(45, 30);
  s.fill(2, 10, 30, 20, '.').fill(31, 10, 44, 20, '?');
  EXPECT_TRUE(detect(s.grid(), {centre(27, 15).x(), centre(27, 15).y(), 0.0}, 500).empty());
  const std::vector<cranium::ItemView> out = detect(s.grid(), {centre(24, 15).x(), centre(24, 15).y(), 0.0}, 1000);
  ASSERT_FALSE(out.empty());
  for (const cranium::ItemView& v : out) EXPECT_NEAR(v->as<NoveltyPercept>().target.x(), centre(30, 0).x(), 1e-9);
}

TEST_F(NoveltyTest, AScanAt22Point5DegreesFindsAnOpeningInThatDirection) {
  // Figure 10: the robot in a walled disc (1.5 m) with an opening at 22.5 degrees into the unknown.
  Sketch s(60, 60);
  const Vec2 robot = centre(30, 30);
  const double gap = deg_to_rad(22.5);
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 60; ++x) {
      const Vec2 v = centre(x, y) - robot;
      const double r = v.norm();
      const bool in_gap = std::abs(wrap_angle(std::atan2(v.y(), v.x()) - gap)) <= deg_to_rad(15);
      if (r < 1.5 || (in_gap && r < 1.7)) s.fill(x, y, x, y, '.');
      else if (in_gap && r < 2.6) s.fill(x, y, x, y, '?');
    }
  }
  const std::vector<cranium::ItemView> out = detect(s.grid(), {robot.x(), robot.y(), 0.0});
  ASSERT_FALSE(out.empty());
  bool found = false;
  for (const cranium::ItemView& v : out) {
    const NoveltyPercept& n = v->as<NoveltyPercept>();
    // Everything novel lies in the opening...
    EXPECT_LE(std::abs(wrap_angle(n.bearing - gap)), deg_to_rad(15)) << rad_to_deg(n.bearing);
    // ...and the scan along 22.5 degrees points straight at it, at the edge of the known space.
    const Vec2 j = to_vec2(*v->index.primary()) - robot;
    if (std::abs(wrap_angle(std::atan2(j.y(), j.x()) - gap)) < deg_to_rad(3) && std::abs(j.norm() - 1.65) < 0.15) {
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST_F(NoveltyTest, FrontierPerceptsCarryPathDistancesAroundCorners) {
  // An L: east along y 10..20 to x 40, then north up x 30..40 to y 50, open to the unknown at the top.
  Sketch s(50, 60);
  s.fill(2, 10, 40, 20, '.').fill(30, 10, 40, 50, '.').fill(30, 51, 40, 58, '?');
  const OccupancyGrid grid = s.grid();
  const Vec2 robot = centre(5, 15);
  const std::vector<cranium::ItemView> out = detect(grid, {robot.x(), robot.y(), 0.0});
  ASSERT_EQ(out.size(), 1u);
  const NoveltyPercept& n = out[0]->as<NoveltyPercept>();
  EXPECT_NEAR(n.target.y(), centre(0, 50).y(), 1e-9);
  // The path distance is the one along the traversable cells (not the straight line).
  const std::vector<double> d = path_distances(grid, traversable_cells(grid, 0.3, false), {5, 15});
  const GridCell target = *grid.cell_at(n.target);
  EXPECT_NEAR(n.path_distance_m, d[static_cast<std::size_t>(target.iy) * grid.width() + target.ix], 1e-9);
  EXPECT_GT(n.path_distance_m, (n.target - robot).norm() + 0.5);
}

TEST_F(NoveltyTest, UnreachableFrontiersAreNotNoveltyWhileAReachableOneExists) {
  // The corridor of the first test, open to unknown space at the east; a pocket beyond its
  // north wall borders unknown too, but nothing leads there.
  Sketch s(45, 40);
  s.fill(2, 10, 30, 20, '.').fill(31, 10, 40, 20, '?').fill(5, 25, 15, 30, '.').fill(5, 31, 15, 38, '?');
  const std::vector<cranium::ItemView> out = detect(s.grid(), {centre(5, 15).x(), centre(5, 15).y(), 0.0});
  ASSERT_FALSE(out.empty());
  for (const cranium::ItemView& v : out) EXPECT_GT(v->as<NoveltyPercept>().target.x(), centre(25, 0).x());
}

TEST_F(NoveltyTest, WithNothingWithinReachTheNearestApproachToAFrontierIsNovel) {
  // The corridor closed at the east: the pocket's frontier is all there is. (In a sonar map a
  // doorway can look narrower than the robot; going as near as it can gives closer readings.)
  Sketch s(45, 40);
  s.fill(2, 10, 30, 20, '.').fill(5, 25, 15, 30, '.').fill(5, 31, 15, 38, '?');
  const OccupancyGrid grid = s.grid();
  const Vec2 robot = centre(25, 15);
  const std::vector<cranium::ItemView> out = detect(grid, {robot.x(), robot.y(), 0.0});
  ASSERT_EQ(out.size(), 1u);
  const NoveltyPercept& n = out[0]->as<NoveltyPercept>();
  EXPECT_EQ(grid.cell_at(n.target), (GridCell{15, 30}));  // the frontier cell nearest the robot
  // Along the corridor to the reachable cell nearest the target, (15, 17), then the straight gap.
  const std::vector<double> d = path_distances(grid, traversable_cells(grid, 0.3, false), {25, 15});
  EXPECT_NEAR(n.path_distance_m, d[17 * grid.width() + 15] + 1.3, 1e-9);
  // Where that way ends is no target when the robot already stands there.
  MissionBench beside({type_of<MapPercept>()});
  beside.add(std::make_unique<NoveltyDetector>());
  const Vec2 there = centre(15, 16);
  beside.post(test::map_percept(grid, {there.x(), there.y(), 0.0}), test::at_index(there, 500));
  beside.run_at(500);
  EXPECT_TRUE(beside.items<NoveltyPercept>().empty());
}

TEST_F(NoveltyTest, WithNoOpeningOfMinFrontierCellsAGapOfOneCellIsNovel) {
  // The corridor's east end shut by false obstacles (sonar cones smear a doorway's jambs across
  // it) but for one cell, with unknown space beyond; no scan from the robot runs through the gap.
  Sketch s(45, 40);
  s.fill(2, 10, 30, 20, '.').fill(31, 15, 31, 15, '.').fill(32, 12, 40, 18, '?');
  const OccupancyGrid grid = s.grid();
  const Vec2 robot = centre(5, 12);
  const std::vector<cranium::ItemView> out = detect(grid, {robot.x(), robot.y(), 0.0});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(grid.cell_at(out[0]->as<NoveltyPercept>().target), (GridCell{31, 15}));
  // shut all round: nothing
  Sketch shut(45, 40);
  shut.fill(2, 10, 30, 20, '.').fill(32, 12, 40, 18, '?');
  MissionBench other({type_of<MapPercept>()});
  other.add(std::make_unique<NoveltyDetector>());
  other.post(test::map_percept(shut.grid(), {robot.x(), robot.y(), 0.0}), test::at_index(robot, 500));
  other.run_at(500);
  EXPECT_TRUE(other.items<NoveltyPercept>().empty());
}

TEST_F(NoveltyTest, PerceptsArePostedCounterClockwiseFromTheHeading) {
  const Vec2 robot = centre(40, 40);
  const std::vector<cranium::ItemView> out = detect(plus_map(), {robot.x(), robot.y(), deg_to_rad(45)});
  ASSERT_EQ(out.size(), 4u);
  // Commit order: north (45 degrees on from the heading), west, south, east.
  const double expected[4] = {90, 180, -90, 0};
  for (int i = 0; i < 4; ++i) {
    const NoveltyPercept& n = out[i]->as<NoveltyPercept>();  // the bench lists oldest first
    EXPECT_NEAR(rad_to_deg(n.bearing), expected[i], 0.5) << i;
  }
}

TEST_F(NoveltyTest, NearerNoveltyIsMoreSalient) {
  const Vec2 robot = centre(40, 40);
  const std::vector<cranium::ItemView> out = detect(plus_map(), {robot.x(), robot.y(), 0.0});
  ASSERT_EQ(out.size(), 4u);
  const auto by_bearing = [&](double deg) {
    for (const cranium::ItemView& v : out) {
      if (std::abs(rad_to_deg(v->as<NoveltyPercept>().bearing) - deg) < 1.0) return v;
    }
    ADD_FAILURE() << "no novelty at " << deg;
    return out[0];
  };
  // Arms of 1.5, 2.0, 2.5 and 3.0 m: east, north, west, south.
  EXPECT_GT(by_bearing(0)->salience, by_bearing(90)->salience);
  EXPECT_GT(by_bearing(90)->salience, by_bearing(180)->salience);
  EXPECT_GT(by_bearing(180)->salience, by_bearing(-90)->salience);
  EXPECT_GE(by_bearing(-90)->salience, 0.5);
  EXPECT_LE(by_bearing(0)->salience, 1.0);
}

TEST(NoveltyDetector, RunsReproduceTheSamePercepts) {
  std::vector<std::vector<double>> runs;
  for (int run = 0; run < 2; ++run) {
    MissionBench bench({type_of<MapPercept>()});
    bench.add(std::make_unique<NoveltyDetector>());
    const Vec2 robot = centre(38, 41);
    bench.post(test::map_percept(plus_map(), {robot.x(), robot.y(), 1.0}), test::at_index(robot, 500));
    bench.run_at(500);
    std::vector<double> values;
    for (const NoveltyPercept& n : bench.payloads<NoveltyPercept>()) {
      values.insert(values.end(), {n.target.x(), n.target.y(), n.path_distance_m, double(n.unknown_cells)});
    }
    runs.push_back(values);
  }
  EXPECT_FALSE(runs[0].empty());
  EXPECT_EQ(runs[0], runs[1]);
}

class FewNoveltiesTest : public NoveltyTest {
 protected:
  FewNoveltiesTest() : NoveltyTest(config()) {}
  static NoveltyDetectorConfig config() {
    NoveltyDetectorConfig c;
    c.max_percepts = 2;
    return c;
  }
};

TEST_F(FewNoveltiesTest, AtMostMaxPerceptsAreKeptTheMostValuableOnes) {
  const Vec2 robot = centre(40, 40);
  const std::vector<cranium::ItemView> out = detect(plus_map(), {robot.x(), robot.y(), 0.0});
  ASSERT_EQ(out.size(), 2u);
  for (const cranium::ItemView& v : out) EXPECT_LT(v->as<NoveltyPercept>().path_distance_m, 2.1);  // east, north
}

TEST_F(NoveltyTest, ARobotOffTheMapFindsNothing) {
  const Vec2 robot = centre(40, 40);
  EXPECT_TRUE(detect(plus_map(), {-5.0, robot.y(), 0.0}).empty());
}

TEST(NoveltyDetector, RejectsBadConfig) {
  const auto with = [](auto change) {
    NoveltyDetectorConfig c;
    change(c);
    return c;
  };
  EXPECT_THROW(NoveltyDetector(with([](auto& c) { c.directions = -1; })), std::invalid_argument);
  EXPECT_THROW(NoveltyDetector(with([](auto& c) { c.scan_range_m = 0.0; })), std::invalid_argument);
  EXPECT_THROW(NoveltyDetector(with([](auto& c) { c.robot_radius_m = -0.3; })), std::invalid_argument);
  EXPECT_THROW(NoveltyDetector(with([](auto& c) { c.max_percepts = -2; })), std::invalid_argument);
}

}  // namespace
}  // namespace cera
