#include "cera/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <memory>
#include <limits>
#include <stdexcept>
#include <vector>

namespace cera {
namespace {

TEST(OccupancyGrid, CellIndexingRoundTripsThroughCellCentres) {
  const OccupancyGrid grid(Vec2{-2.0, 1.0}, 40, 30, 0.1);
  for (GridCell c : {GridCell{0, 0}, GridCell{39, 29}, GridCell{17, 3}}) {
    const std::optional<GridCell> back = grid.cell_at(grid.center_of(c));
    ASSERT_TRUE(back);
    EXPECT_EQ(*back, c);
  }
  EXPECT_EQ(grid.cell_at({-2.0, 1.0}), (GridCell{0, 0}));           // the lower-left corner is inside
  EXPECT_EQ(grid.cell_at({-1.95, 1.26}), (GridCell{0, 2}));
  EXPECT_NEAR(grid.center_of({3, 4}).x(), -1.65, 1e-12);
  EXPECT_NEAR(grid.center_of({3, 4}).y(), 1.45, 1e-12);
}

TEST(OccupancyGrid, PointsOffTheGridHaveNoCell) {
  const OccupancyGrid grid(Vec2{0, 0}, 10, 10, 0.5);
  EXPECT_FALSE(grid.cell_at({5.0, 1.0}));  // the upper edge is outside: [origin, origin + size)
  EXPECT_FALSE(grid.cell_at({-0.01, 1.0}));
  EXPECT_FALSE(grid.cell_at({1.0, 1e300}));
  EXPECT_FALSE(grid.cell_at({std::nan(""), 1.0}));
  EXPECT_FALSE(grid.contains({10, 0}));
  EXPECT_FALSE(grid.contains({0, -1}));
}

TEST(OccupancyGrid, ACropKeepsTheCellsWhereTheyWereWithTheirEvidenceAndThresholds) {
  OccupancyGrid g(Vec2{-2.0, -1.0}, 40, 20, 0.1);
  g.set_thresholds(0.3, 0.7, 5.0f);
  g.add_evidence({12, 7}, -2.0f);
  g.add_evidence({30, 15}, 4.0f);
  const OccupancyGrid c = g.crop({10, 5}, {50, 15});  // clipped at the right edge
  EXPECT_EQ(c.width(), 30);
  EXPECT_EQ(c.height(), 11);
  EXPECT_EQ(c.resolution(), 0.1);
  for (const GridCell cell : {GridCell{12, 7}, GridCell{30, 15}, GridCell{20, 10}}) {
    const std::optional<GridCell> in_crop = c.cell_at(g.center_of(cell));
    ASSERT_TRUE(in_crop);
    EXPECT_EQ(c.log_odds(*in_crop), g.log_odds(cell));
    EXPECT_EQ(c.is_free(*in_crop), g.is_free(cell));
    EXPECT_EQ(c.is_occupied(*in_crop), g.is_occupied(cell));
  }
  EXPECT_FALSE(c.cell_at(g.center_of({5, 5})));
  EXPECT_EQ(c.free_cell_count(), 1u);
  EXPECT_THROW(g.crop({45, 0}, {60, 5}), std::invalid_argument);  // nothing of the grid left
}

// The capped clearance is the whole grid's squared clearance, capped.
std::vector<std::uint8_t> capped(const std::vector<double>& whole) {
  std::vector<std::uint8_t> out;
  for (const double d : whole) out.push_back(d < 255.0 ? static_cast<std::uint8_t>(d) : std::uint8_t{255});
  return out;
}

TEST(OccupancyGrid, AKeptClearanceFollowsTheEvidence) {
  OccupancyGrid grid(Vec2{0, 0}, 60, 10, 0.1);
  grid.add_evidence({5, 5}, 5.0f);  // occupied
  grid.add_evidence({12, 2}, -2.0f);  // free
  const std::vector<double> fresh = grid.squared_clearance();
  EXPECT_EQ(fresh[5 * 60 + 5], 0.0);
  EXPECT_EQ(fresh[5 * 60 + 8], 9.0);
  EXPECT_EQ(fresh[2 * 60 + 9], 9.0 + 16.0);
  EXPECT_EQ(fresh[5 * 60 + 55], 50.0 * 50.0);
  EXPECT_EQ(grid.evidence_bounds(), (GridBox{{5, 2}, {12, 5}}));
  EXPECT_EQ(*grid.capped_clearance(), capped(fresh));
  EXPECT_EQ((*grid.capped_clearance())[5 * 60 + 55], 255);

  grid.keep_clearance();
  EXPECT_EQ(*grid.capped_clearance(), capped(fresh));
  EXPECT_EQ(grid.capped_clearance(), grid.capped_clearance());  // kept: the same transform
  const OccupancyGrid copy = grid;
  const std::shared_ptr<const std::vector<std::uint8_t>> shared = copy.capped_clearance();

  grid.add_evidence({8, 5}, 5.0f);   // a new obstacle
  grid.add_evidence({5, 5}, -9.0f);  // and the old one gone
  EXPECT_EQ(*grid.capped_clearance(), capped(grid.squared_clearance()));  // not yet kept: fresh
  grid.keep_clearance();
  const std::vector<double> after = grid.squared_clearance();
  EXPECT_EQ(after[5 * 60 + 8], 0.0);
  EXPECT_EQ(*grid.capped_clearance(), capped(after));
  EXPECT_EQ(*shared, capped(fresh));  // the copy (a published snapshot) kept its own
  EXPECT_EQ(*copy.capped_clearance(), capped(fresh));
  EXPECT_EQ(traversable_cells(grid, 0.15, true)[5 * 60 + 9], 0);  // next to the new obstacle

  grid.set_thresholds(0.35, 0.999, 8.0f);  // 5.0 log-odds is no longer "occupied"
  EXPECT_EQ((*grid.capped_clearance())[5 * 60 + 8], 255);
  grid.keep_clearance();
  EXPECT_EQ(*grid.capped_clearance(), capped(grid.squared_clearance()));
}

TEST(OccupancyGrid, EvidenceBoundsHoldEveryCellWithEvidenceAndFollowACrop) {
  OccupancyGrid grid(Vec2{0, 0}, 30, 20, 0.1);
  EXPECT_TRUE(grid.evidence_bounds().empty());
  EXPECT_EQ(*grid.capped_clearance(), std::vector<std::uint8_t>(600, 255));
  EXPECT_TRUE(find_frontiers(grid, 1).empty());
  EXPECT_EQ(grid.free_cell_count(), 0u);
  grid.add_evidence({4, 7}, -3.0f);
  grid.add_evidence({20, 3}, 3.0f);
  grid.add_evidence({20, 3}, -3.0f);  // back to 0: still inside the bounds
  EXPECT_EQ(grid.evidence_bounds(), (GridBox{{4, 3}, {20, 7}}));
  EXPECT_EQ(grid.free_cell_count(), 1u);
  const OccupancyGrid part = grid.crop({10, 0}, {29, 19});
  EXPECT_EQ(part.evidence_bounds(), (GridBox{{0, 3}, {10, 7}}));  // columns 10..20 of the grid
  EXPECT_EQ(part.free_cell_count(), 0u);
  EXPECT_TRUE(grid.crop({22, 0}, {29, 19}).evidence_bounds().empty());
  const OccupancyGrid left = grid.crop({2, 5}, {8, 9});
  EXPECT_EQ(left.evidence_bounds(), (GridBox{{2, 0}, {6, 2}}));
  EXPECT_TRUE(left.is_free({2, 2}));
  EXPECT_EQ(left.free_cell_count(), 1u);
}

TEST(OccupancyGrid, RejectsBadDimensions) {
  EXPECT_THROW(OccupancyGrid(Vec2{0, 0}, 0, 10, 0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Vec2{0, 0}, 10, -1, 0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Vec2{0, 0}, 10, 10, 0.0), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Vec2{0, 0}, 10, 10, std::nan("")), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Vec2{std::numeric_limits<double>::infinity(), 0}, 10, 10, 0.1), std::invalid_argument);
  EXPECT_THROW(OccupancyGrid(Vec2{0, 0}, 1 << 20, 1 << 20, 0.1), std::invalid_argument);
}

TEST(OccupancyGrid, StartsUnknownEverywhere) {
  const OccupancyGrid grid(Vec2{0, 0}, 5, 4, 0.1);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 5; ++x) {
      EXPECT_TRUE(grid.is_unknown({x, y}));
      EXPECT_DOUBLE_EQ(grid.probability({x, y}), 0.5);
    }
  }
  EXPECT_EQ(grid.free_cell_count(), 0u);
}

TEST(OccupancyGrid, EvidenceAccumulatesAndIsClamped) {
  OccupancyGrid grid(Vec2{0, 0}, 4, 4, 0.1);
  grid.add_evidence({1, 1}, 0.5f);
  grid.add_evidence({1, 1}, 0.25f);
  EXPECT_FLOAT_EQ(grid.log_odds({1, 1}), 0.75f);
  for (int i = 0; i < 20; ++i) grid.add_evidence({1, 1}, 1.0f);
  EXPECT_FLOAT_EQ(grid.log_odds({1, 1}), 6.0f);  // the default clamp
  grid.add_evidence({2, 2}, -100.0f);
  EXPECT_FLOAT_EQ(grid.log_odds({2, 2}), -6.0f);
  EXPECT_NEAR(grid.probability({1, 1}), 1.0 / (1.0 + std::exp(-6.0)), 1e-6);
  EXPECT_NEAR(grid.probability({2, 2}), 1.0 / (1.0 + std::exp(6.0)), 1e-6);
}

TEST(OccupancyGrid, ThresholdsClassifyCells) {
  OccupancyGrid grid(Vec2{0, 0}, 4, 1, 0.1);
  // Default thresholds 0.35 / 0.65: log-odds -+0.619.
  grid.add_evidence({0, 0}, -0.5f);
  grid.add_evidence({1, 0}, -0.7f);
  grid.add_evidence({2, 0}, 0.5f);
  grid.add_evidence({3, 0}, 0.7f);
  EXPECT_TRUE(grid.is_unknown({0, 0}));
  EXPECT_TRUE(grid.is_free({1, 0}));
  EXPECT_TRUE(grid.is_unknown({2, 0}));
  EXPECT_TRUE(grid.is_occupied({3, 0}));
  EXPECT_EQ(grid.free_cell_count(), 1u);

  grid.set_thresholds(0.4, 0.6, 6.0f);  // log-odds -+0.405: the unknown ones become known
  EXPECT_TRUE(grid.is_free({0, 0}));
  EXPECT_TRUE(grid.is_occupied({2, 0}));
  EXPECT_EQ(grid.free_cell_count(), 2u);
}

TEST(OccupancyGrid, KnownFreeAreaIsFreeCellsTimesCellArea) {
  OccupancyGrid grid(Vec2{0, 0}, 10, 10, 0.2);
  for (int x = 0; x < 7; ++x) grid.add_evidence({x, 3}, -3.0f);
  grid.add_evidence({0, 0}, 3.0f);
  EXPECT_EQ(grid.free_cell_count(), 7u);
  EXPECT_NEAR(grid.known_free_area_m2(), 7 * 0.04, 1e-12);
}

TEST(OccupancyGrid, SetThresholdsRejectsUnknownOutsideTheBandOrAnUnreachableClamp) {
  OccupancyGrid grid(Vec2{0, 0}, 2, 2, 0.1);
  EXPECT_THROW(grid.set_thresholds(0.5, 0.7, 6.0f), std::invalid_argument);
  EXPECT_THROW(grid.set_thresholds(0.3, 0.5, 6.0f), std::invalid_argument);
  EXPECT_THROW(grid.set_thresholds(0.7, 0.3, 6.0f), std::invalid_argument);
  EXPECT_THROW(grid.set_thresholds(0.0, 0.7, 6.0f), std::invalid_argument);
  EXPECT_THROW(grid.set_thresholds(0.3, 1.0, 6.0f), std::invalid_argument);
  EXPECT_THROW(grid.set_thresholds(0.1, 0.9, 1.0f), std::invalid_argument);  // logit(0.9) = 2.2 > clamp
  EXPECT_THROW(grid.set_thresholds(0.3, 0.7, std::nanf("")), std::invalid_argument);
}

TEST(OccupancyGrid, ALowerClampAppliesToExistingEvidence) {
  OccupancyGrid grid(Vec2{0, 0}, 2, 2, 0.1);
  grid.add_evidence({0, 0}, 6.0f);
  grid.add_evidence({1, 1}, -6.0f);
  grid.set_thresholds(0.35, 0.65, 2.0f);
  EXPECT_FLOAT_EQ(grid.log_odds({0, 0}), 2.0f);
  EXPECT_FLOAT_EQ(grid.log_odds({1, 1}), -2.0f);
  grid.add_evidence({0, 0}, 1.0f);
  EXPECT_FLOAT_EQ(grid.log_odds({0, 0}), 2.0f);
}

TEST(OccupancyGrid, EvidenceOutsideTheGridOrNotFiniteIsRejected) {
  OccupancyGrid grid(Vec2{0, 0}, 3, 3, 0.1);
  EXPECT_THROW(grid.add_evidence({3, 0}, 1.0f), std::out_of_range);
  EXPECT_THROW(grid.add_evidence({0, -1}, 1.0f), std::out_of_range);
  EXPECT_THROW(grid.add_evidence({1, 1}, std::nanf("")), std::invalid_argument);
  EXPECT_THROW(grid.add_evidence({1, 1}, std::numeric_limits<float>::infinity()), std::invalid_argument);
  EXPECT_FLOAT_EQ(grid.log_odds({1, 1}), 0.0f);
}

TEST(OccupancyGrid, CopiesAreIndependent) {
  OccupancyGrid grid(Vec2{0, 0}, 3, 3, 0.1);
  const OccupancyGrid copy = grid;
  grid.add_evidence({1, 1}, 2.0f);
  EXPECT_FLOAT_EQ(copy.log_odds({1, 1}), 0.0f);
  EXPECT_EQ(copy.raw().size(), 9u);
}

}  // namespace
}  // namespace cera
