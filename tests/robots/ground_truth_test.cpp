// Ground truth for the coverage metric: walls and obstacles rasterized into a grid, free
// cells reachable from the start.
#include <gtest/gtest.h>

#include <cmath>

#include "robots_test_support.hpp"

namespace robots {
namespace {

using Cell = GroundTruthGrid::Cell;
using testing::inline_world;
using testing::world_file;

TEST(GroundTruth, EmptyArenaReachableAreaIsItsInteriorWithinOneCellRing) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  const GroundTruthGrid grid = world.ground_truth(world.default_start());
  const double interior = 6.0 * 6.0, ring = 4 * 6.0 * grid.cell_size;
  EXPECT_LE(grid.reachable_area(), interior + 1e-9);
  EXPECT_GE(grid.reachable_area(), interior - ring);
  EXPECT_TRUE(grid.reachable(2.95, -2.95));
  EXPECT_FALSE(grid.reachable(3.05, 0.0));  // in the wall
  EXPECT_FALSE(grid.reachable(3.5, 0.0));   // outside
}

TEST(GroundTruth, GridIsAlignedToTheWorldAxesInWholeCells) {
  const World world = World::from_mjcf(world_file("office"));
  for (double cell : {0.1, 0.25}) {
    const GroundTruthGrid grid = world.ground_truth(world.default_start(), cell);
    EXPECT_NEAR(grid.origin_x / cell, std::round(grid.origin_x / cell), 1e-9);
    EXPECT_NEAR(grid.origin_y / cell, std::round(grid.origin_y / cell), 1e-9);
    EXPECT_EQ(grid.cells.size(), static_cast<std::size_t>(grid.width) * grid.height);
    EXPECT_LE(grid.origin_x, -6.1);  // spans the outer walls
    EXPECT_GE(grid.origin_x + grid.width * cell, 6.1);
  }
}

TEST(GroundTruth, AClosedRoomInsideIsNotReachable) {
  // a hollow box (as in the cave map) in an arena: its inside is free but out of reach
  const World world = inline_world(
      "<geom class=\"wall\" pos=\"0 3.05 0.25\" size=\"3.1 0.05 0.25\"/>"
      "<geom class=\"wall\" pos=\"0 -3.05 0.25\" size=\"3.1 0.05 0.25\"/>"
      "<geom class=\"wall\" pos=\"3.05 0 0.25\" size=\"0.05 3 0.25\"/>"
      "<geom class=\"wall\" pos=\"-3.05 0 0.25\" size=\"0.05 3 0.25\"/>"
      "<geom class=\"wall\" pos=\"1.5 2.0 0.25\" size=\"1 0.05 0.25\"/>"
      "<geom class=\"wall\" pos=\"1.5 0.0 0.25\" size=\"1 0.05 0.25\"/>"
      "<geom class=\"wall\" pos=\"0.5 1.0 0.25\" size=\"0.05 1 0.25\"/>"
      "<geom class=\"wall\" pos=\"2.5 1.0 0.25\" size=\"0.05 1 0.25\"/>");
  const GroundTruthGrid grid = world.ground_truth(Pose2D{-2.0, -2.0, 0.0});
  const auto inside = grid.cell_of(1.5, 1.0);
  ASSERT_TRUE(inside);
  EXPECT_EQ(grid.at(inside->first, inside->second), Cell::free);
  EXPECT_TRUE(grid.reachable(-2.0, 2.0));
  // the arena less the box (2 x 2 m outside, about 1.8 x 1.8 m inside unreachable)
  EXPECT_NEAR(grid.reachable_area(), 36.0 - 2.1 * 2.1, 0.1 * 4 * (6.0 + 2.1));
}

TEST(GroundTruth, APlacedObstacleTakesItsCells) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  Simulation sim(world, world.default_start());
  const double before = sim.ground_truth_grid().reachable_area();
  sim.place_obstacle(1, Pose2D{1.0, 1.0, 0.3});
  const GroundTruthGrid grid = sim.ground_truth_grid();
  EXPECT_FALSE(grid.reachable(1.0, 1.0));
  EXPECT_GT(before - grid.reachable_area(), 0.09 - 1e-9);  // at least its 0.3 x 0.3 m
  EXPECT_LT(before - grid.reachable_area(), 0.25 + 1e-9);  // a ring of cells at most
  // the world's own grid keeps the obstacles parked
  EXPECT_DOUBLE_EQ(world.ground_truth(world.default_start()).reachable_area(), before);
}

TEST(GroundTruth, CylindersAndTurnedBoxesAreRasterized) {
  const World world = World::from_mjcf(world_file("office"));
  const GroundTruthGrid grid = world.ground_truth(world.default_start());
  EXPECT_FALSE(grid.reachable(4.9, 3.3));   // the column (a cylinder)
  EXPECT_FALSE(grid.reachable(1.0, 3.4));   // the armchair (a box turned 30 degrees)
  EXPECT_TRUE(grid.reachable(4.9 + 0.35, 3.3));
  EXPECT_TRUE(grid.reachable(1.0, 3.4 + 0.55));
}

TEST(GroundTruth, AStartInsideAWallReachesNothing) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  EXPECT_EQ(world.ground_truth(Pose2D{3.05, 0.0, 0.0}).reachable_count, 0u);
}

TEST(GroundTruth, BadCellSizeIsRejected) {
  const World world = World::from_mjcf(world_file("empty_arena"));
  EXPECT_THROW(world.ground_truth(Pose2D{}, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace robots
