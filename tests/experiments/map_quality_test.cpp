// The robot's map judged against a finer ground truth (MapQualityMeter), and dead reckoning
// against the true pose (OdometryError).
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "map_evidence.hpp"
#include "experiments/metrics.hpp"

namespace experiments {
namespace {

using Cell = robots::GroundTruthGrid::Cell;

// A 2 m x 1 m world of 0.025 m truth cells from (0, 0): reachable free space for x < 1, a wall
// (occupied) for 1 <= x < 1.1, free space nobody can reach beyond it.
robots::GroundTruthGrid room_with_a_wall() {
  robots::GroundTruthGrid g;
  g.cell_size = 0.025;
  g.width = 80;
  g.height = 40;
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, Cell::free);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const double x = (ix + 0.5) * g.cell_size;
      Cell& c = g.cells[static_cast<std::size_t>(iy) * g.width + ix];
      if (x < 1.0) {
        c = Cell::reachable;
        ++g.reachable_count;
      } else if (x < 1.1) {
        c = Cell::occupied;
      }
    }
  }
  return g;
}


using testing::kFree;
using testing::kOccupied;
using testing::mark;

TEST(MapQualityMeter, AnUnknownMapHasNoErrorsAndNoAccuracy) {
  const MapQualityMeter meter(room_with_a_wall(), {0.0, 0.0, 0.0});
  const MapQuality q = meter.measure(testing::unknown_map(-5.0, 100));
  EXPECT_EQ(q.known_cells, 0u);
  EXPECT_EQ(q.false_free_m2, 0.0);
  EXPECT_EQ(q.false_occupied_m2, 0.0);
  EXPECT_FALSE(q.accuracy.has_value());
}

TEST(MapQualityMeter, FreeCellsInAWallOrBeyondItAreFalseFree) {
  const MapQualityMeter meter(room_with_a_wall(), {0.0, 0.0, 0.0});
  cera::OccupancyGrid map = testing::unknown_map(-5.0, 100);
  mark(map, 0.0, 1.0, 0.0, 1.0, kFree);  // the room: 100 right cells
  EXPECT_DOUBLE_EQ(*meter.measure(map).accuracy, 1.0);
  mark(map, 1.0, 1.1, 0.0, 1.0, kFree);  // the wall: 10 cells
  mark(map, 1.1, 1.5, 0.0, 1.0, kFree);  // behind it, unreachable: 40 cells
  mark(map, 2.5, 2.7, 0.0, 1.0, kFree);  // off the ground truth: 20 cells
  const MapQuality q = meter.measure(map);
  EXPECT_EQ(q.known_cells, 170u);
  EXPECT_NEAR(q.false_free_m2, 0.70, 1e-9);
  EXPECT_EQ(q.false_occupied_m2, 0.0);
  EXPECT_NEAR(*q.accuracy, 100.0 / 170.0, 1e-12);
}

TEST(MapQualityMeter, OccupiedCellsCountAsRightWithinOneCellOfAnObstacle) {
  const MapQualityMeter meter(room_with_a_wall(), {0.0, 0.0, 0.0});
  cera::OccupancyGrid map = testing::unknown_map(-5.0, 100);
  mark(map, 1.0, 1.1, 0.0, 1.0, kOccupied);  // on the wall
  mark(map, 0.9, 1.0, 0.0, 1.0, kOccupied);  // its face's arc, a cell in front of it
  EXPECT_DOUBLE_EQ(*meter.measure(map).accuracy, 1.0);
  mark(map, 0.3, 0.5, 0.0, 1.0, kOccupied);  // in the middle of the room: 20 cells
  const MapQuality q = meter.measure(map);
  EXPECT_NEAR(q.false_occupied_m2, 0.20, 1e-9);
  EXPECT_EQ(q.false_free_m2, 0.0);
  EXPECT_NEAR(*q.accuracy, 20.0 / 40.0, 1e-12);
}

TEST(MapQualityMeter, TheMapIsAnchoredAtTheStartPoseAndGivesEachCellsVerdict) {
  // The robot started at world (0.5, 0.5) facing +x rotated by 90 degrees: odometry x points
  // along world +y. The wall at world x in [1, 1.1) is odometry y in (-0.6, -0.5].
  const MapQualityMeter meter(room_with_a_wall(), {0.5, 0.5, std::numbers::pi / 2});
  cera::OccupancyGrid map = testing::unknown_map(-5.0, 100);
  mark(map, -0.3, 0.3, -0.4, 0.4, kFree);     // world x in (0.1, 0.9): the room
  mark(map, -0.3, 0.3, -0.6, -0.5, kFree);    // world x in [1.0, 1.1): the wall
  std::vector<MapCellVerdict> verdicts;
  const MapQuality q = meter.measure(map, &verdicts);
  ASSERT_EQ(verdicts.size(), 100u * 100u);
  EXPECT_NEAR(q.false_free_m2, 0.06, 1e-9);
  const auto verdict_at = [&](double x, double y) {
    const cera::GridCell c = *map.cell_at({x, y});
    return verdicts[static_cast<std::size_t>(c.iy) * map.width() + c.ix];
  };
  EXPECT_EQ(verdict_at(0.05, 0.05), MapCellVerdict::right_free);
  EXPECT_EQ(verdict_at(0.05, -0.55), MapCellVerdict::false_free);
  EXPECT_EQ(verdict_at(2.05, 2.05), MapCellVerdict::unknown);
}

TEST(OdometryError, IsTheDistanceFromWhereOdometryPutsTheRobotInTheWorldToWhereItIs) {
  OdometryError e({1.0, 2.0, std::numbers::pi / 2});  // the odometry frame's x is the world's +y
  e.observe({0.0, 0.0, 0.0}, {1.0, 2.0, 0.0});
  EXPECT_NEAR(e.final_m(), 0.0, 1e-12);
  e.observe({1.0, 0.0, 0.0}, {1.0, 3.0, 0.0});        // 1 m forward: right
  EXPECT_NEAR(e.final_m(), 0.0, 1e-12);
  e.observe({1.0, 0.0, 0.0}, {1.3, 3.4, 0.0});        // 0.3, 0.4 off
  EXPECT_NEAR(e.final_m(), 0.5, 1e-12);
  e.observe({2.0, 0.0, 0.0}, {1.1, 4.0, 0.0});
  EXPECT_NEAR(e.final_m(), 0.1, 1e-12);
  EXPECT_NEAR(e.max_m(), 0.5, 1e-12);
}

}  // namespace
}  // namespace experiments
