// Coverage against ground truth: reachable cells only, the robot's known-free cells only, and
// the robot's map taken into the world frame through the start pose.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "map_evidence.hpp"
#include "experiments/metrics.hpp"

namespace experiments {
namespace {

using Cell = robots::GroundTruthGrid::Cell;

// A 1 m x 0.5 m ground truth at (x0, y0): 10 x 5 cells of 0.1 m, all reachable but `except`.
robots::GroundTruthGrid truth_at(double x0, double y0) {
  robots::GroundTruthGrid g;
  g.origin_x = x0;
  g.origin_y = y0;
  g.cell_size = 0.1;
  g.width = 10;
  g.height = 5;
  g.cells.assign(50, Cell::reachable);
  g.reachable_count = 50;
  return g;
}


using testing::kFree;
using testing::kOccupied;
using testing::mark;

TEST(CoverageMeter, AMapKnownFreeEverywhereCoversAllTheReachableArea) {
  const CoverageMeter meter(truth_at(0.0, 0.0), {0.0, 0.0, 0.0});
  EXPECT_EQ(meter.reachable_cells(), 50u);
  EXPECT_NEAR(meter.reachable_area_m2(), 0.5, 1e-12);
  cera::OccupancyGrid map = testing::unknown_map(-10.0, 200);
  EXPECT_EQ(meter.measure(map), 0.0);
  mark(map, -10, 10, -10, 10, kFree);
  EXPECT_EQ(meter.measure(map), 1.0);
}

TEST(CoverageMeter, OnlyReachableCellsCount) {
  robots::GroundTruthGrid truth = truth_at(0.0, 0.0);
  for (int ix = 0; ix < 10; ++ix) truth.cells[static_cast<std::size_t>(4 * 10 + ix)] = Cell::free;      // top row: unreachable
  for (int ix = 0; ix < 10; ++ix) truth.cells[static_cast<std::size_t>(3 * 10 + ix)] = Cell::occupied;  // a wall below it
  truth.reachable_count = 30;
  const CoverageMeter meter(truth, {0.0, 0.0, 0.0});
  EXPECT_EQ(meter.reachable_cells(), 30u);
  cera::OccupancyGrid map = testing::unknown_map(-10.0, 200);
  mark(map, 0.0, 1.0, 0.3, 0.5, kFree);  // the wall row and the unreachable row, as the map believes
  EXPECT_EQ(meter.measure(map), 0.0);
  mark(map, 0.0, 0.5, 0.0, 0.3, kFree);  // half of the reachable rows
  EXPECT_DOUBLE_EQ(meter.measure(map), 0.5);
}

TEST(CoverageMeter, UnknownAndOccupiedCellsOfTheMapDoNotCount) {
  const CoverageMeter meter(truth_at(0.0, 0.0), {0.0, 0.0, 0.0});
  cera::OccupancyGrid map = testing::unknown_map(-10.0, 200);
  mark(map, 0.0, 0.2, 0.0, 0.5, kOccupied);       // 10 cells occupied
  mark(map, 0.2, 0.4, 0.0, 0.5, -0.1f);           // 10 cells with too little evidence: unknown
  mark(map, 0.4, 0.6, 0.0, 0.5, kFree);           // 10 cells free
  EXPECT_DOUBLE_EQ(meter.measure(map), 0.2);
}

TEST(CoverageMeter, TheMapIsAnchoredAtTheStartPose) {
  // the reachable area is world x in [2, 3], y in [1, 1.5]; the robot starts at (2, 1) facing +y,
  // so in its odometry frame that area is x in [0, 0.5], y in [-1, 0]
  const robots::GroundTruthGrid truth = truth_at(2.0, 1.0);
  cera::OccupancyGrid map = testing::unknown_map(-10.0, 200);
  mark(map, 0.0, 0.5, -1.0, 0.0, kFree);
  EXPECT_DOUBLE_EQ(CoverageMeter(truth, {2.0, 1.0, std::numbers::pi / 2}).measure(map), 1.0);
  EXPECT_DOUBLE_EQ(CoverageMeter(truth, {2.0, 1.0, 0.0}).measure(map), 0.0);
  EXPECT_DOUBLE_EQ(CoverageMeter(truth, {0.0, 0.0, 0.0}).measure(map), 0.0);
}

TEST(CoverageMeter, CellsOutsideTheRobotsMapAreNotCovered) {
  const CoverageMeter meter(truth_at(9.5, 0.0), {0.0, 0.0, 0.0});  // x in [9.5, 10.5]; the map ends at 10
  cera::OccupancyGrid map = testing::unknown_map(-10.0, 200);
  mark(map, -10, 10, -10, 10, kFree);
  EXPECT_DOUBLE_EQ(meter.measure(map), 0.5);
}

TEST(CoverageMeter, NothingReachableIsZeroCoverage) {
  robots::GroundTruthGrid truth = truth_at(0.0, 0.0);
  truth.cells.assign(50, Cell::occupied);
  truth.reachable_count = 0;
  const CoverageMeter meter(truth, {0.0, 0.0, 0.0});
  cera::OccupancyGrid map = testing::unknown_map(-10.0, 200);
  mark(map, -10, 10, -10, 10, kFree);
  EXPECT_EQ(meter.measure(map), 0.0);
  EXPECT_EQ(meter.reachable_area_m2(), 0.0);
}

TEST(TimeToCoverage, IsTheFirstSampleAtOrAboveTheFraction) {
  const std::vector<CoverageSample> samples{{0, 0.0}, {1, 0.3}, {2, 0.5}, {3, 0.45}, {4, 0.8}, {5, 0.9}};
  EXPECT_EQ(time_to_coverage(samples, 0.5), 2.0);
  EXPECT_EQ(time_to_coverage(samples, 0.8), 4.0);
  EXPECT_EQ(time_to_coverage(samples, 0.0), 0.0);
  EXPECT_FALSE(time_to_coverage(samples, 0.95).has_value());
  EXPECT_FALSE(time_to_coverage({}, 0.5).has_value());
}

}  // namespace
}  // namespace experiments
