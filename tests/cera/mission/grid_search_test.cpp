#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>

#include "cera/occupancy_grid.hpp"
#include "cranium/random.hpp"
#include "grid_reference.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using test::blank_rows;
using test::draw_grid;
using test::put;

constexpr double kSqrt2 = 1.41421356237309504880;

std::size_t at(const OccupancyGrid& g, GridCell c) { return static_cast<std::size_t>(c.iy) * g.width() + c.ix; }

double path_length(const OccupancyGrid& g, const std::vector<GridCell>& path) {
  double len = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) len += (g.center_of(path[i]) - g.center_of(path[i - 1])).norm();
  return len;
}

// Each step goes to an 8-neighbour over traversable cells, never between two blocked ones.
void expect_valid_path(const OccupancyGrid& g, const std::vector<std::uint8_t>& mask, const std::vector<GridCell>& path) {
  for (std::size_t i = 0; i < path.size(); ++i) {
    ASSERT_TRUE(mask[at(g, path[i])]) << "path cell " << i << " is not traversable";
    if (i == 0) continue;
    const int dx = path[i].ix - path[i - 1].ix, dy = path[i].iy - path[i - 1].iy;
    ASSERT_LE(std::abs(dx), 1);
    ASSERT_LE(std::abs(dy), 1);
    ASSERT_FALSE(dx == 0 && dy == 0);
    if (dx != 0 && dy != 0) {
      EXPECT_TRUE(mask[at(g, {path[i - 1].ix + dx, path[i - 1].iy})]) << "corner cut at step " << i;
      EXPECT_TRUE(mask[at(g, {path[i - 1].ix, path[i - 1].iy + dy})]) << "corner cut at step " << i;
    }
  }
}

TEST(TraversableCells, MatchABruteForceDiskTestOnARandomMap) {
  // The distance transform must agree exactly with the obvious (slow) definition.
  cranium::Random rng = cranium::Random(7).stream("grid_search_test");
  std::vector<std::string> rows = blank_rows(53, 41, '.');
  for (int i = 0; i < 60; ++i) put(rows, static_cast<int>(rng.below(53)), static_cast<int>(rng.below(41)), '#');
  for (int i = 0; i < 40; ++i) put(rows, static_cast<int>(rng.below(53)), static_cast<int>(rng.below(41)), '?');
  const OccupancyGrid g = draw_grid(rows);
  for (double radius : {0.0, 0.1, 0.25, 0.3, 0.45}) {
    for (bool unknown_ok : {false, true}) {
      const std::vector<std::uint8_t> mask = traversable_cells(g, radius, unknown_ok);
      for (int y = 0; y < g.height(); ++y) {
        for (int x = 0; x < g.width(); ++x) {
          bool clear = g.is_free({x, y}) || (unknown_ok && g.is_unknown({x, y}));
          for (int oy = 0; oy < g.height() && clear; ++oy) {
            for (int ox = 0; ox < g.width() && clear; ++ox) {
              if (g.is_occupied({ox, oy}) && (g.center_of({ox, oy}) - g.center_of({x, y})).norm() <= radius + 1e-9) {
                clear = false;
              }
            }
          }
          ASSERT_EQ(mask[at(g, {x, y})] != 0, clear) << "cell " << x << "," << y << " radius " << radius;
        }
      }
    }
  }
}

// The squared clearance itself, value for value, against the definition: random obstacles
// with whole rows and columns left clear, on grids wider than tall, taller than wide and one
// cell thin.
TEST(SquaredClearance, IsTheExactSquaredDistanceToTheNearestOccupiedCell) {
  cranium::Random rng = cranium::Random(11).stream("squared_clearance_test");
  for (const auto& [w, h] : {std::pair{37, 23}, std::pair{19, 44}, std::pair{1, 30}, std::pair{30, 1}}) {
    std::vector<std::string> rows = blank_rows(w, h, '.');
    put(rows, 0, 0, '#');
    for (int i = 0; i < (w * h) / 25 + 1; ++i) {
      const int x = static_cast<int>(rng.below(static_cast<std::uint64_t>(w)));
      const int y = static_cast<int>(rng.below(static_cast<std::uint64_t>(h)));
      if (x % 4 != 1 && y % 5 != 2) put(rows, x, y, rng.below(3) == 0 ? '?' : '#');  // clear lines stay clear
    }
    const OccupancyGrid g = draw_grid(rows);
    const std::vector<double> d2 = g.squared_clearance();
    ASSERT_EQ(d2.size(), static_cast<std::size_t>(w) * h);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        double nearest = std::numeric_limits<double>::infinity();
        for (int oy = 0; oy < h; ++oy) {
          for (int ox = 0; ox < w; ++ox) {
            if (g.is_occupied({ox, oy})) nearest = std::min(nearest, double((ox - x) * (ox - x) + (oy - y) * (oy - y)));
          }
        }
        ASSERT_EQ(d2[at(g, {x, y})], nearest) << w << "x" << h << " cell " << x << "," << y;
      }
    }
  }
}

// A strip two million cells long: products of the transform's fractions pass 64 bits.
TEST(SquaredClearance, IsExactOnAStripTooLongForSixtyFourBitProducts) {
  const int w = 1 << 21;
  OccupancyGrid g(Vec2{0, 0}, w, 1, 0.1);
  const int obstacles[] = {3, 1000000, w - 2};
  for (const int x : obstacles) g.add_evidence({x, 0}, 5.0f);
  const std::vector<double> d2 = g.squared_clearance();
  ASSERT_EQ(d2.size(), static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const int p : obstacles) nearest = std::min(nearest, double(x - p) * double(x - p));
    ASSERT_EQ(d2[static_cast<std::size_t>(x)], nearest) << "cell " << x;
  }
}

TEST(SquaredClearance, IsFartherThanTheGridEverywhereWithoutObstacles) {
  std::vector<std::string> rows = blank_rows(12, 7, '.');
  put(rows, 3, 3, '?');
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<double> d2 = g.squared_clearance();
  ASSERT_EQ(d2.size(), 84u);
  for (const double d : d2) EXPECT_GT(d, 12.0 * 12.0 + 7.0 * 7.0);
  const std::vector<std::uint8_t> mask = traversable_cells(g, 2.0, false);  // wider than the grid
  EXPECT_EQ(std::count(mask.begin(), mask.end(), 1), 83);  // every known-free cell
}

TEST(TraversableCells, InflateAnObstacleByTheRadius) {
  std::vector<std::string> rows = blank_rows(21, 21, '.');
  put(rows, 10, 10, '#');
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<std::uint8_t> mask = traversable_cells(g, 0.28, false);
  EXPECT_FALSE(mask[at(g, {10, 10})]);
  EXPECT_FALSE(mask[at(g, {12, 10})]);  // 0.2 m away
  EXPECT_FALSE(mask[at(g, {12, 11})]);  // 0.224 m away
  EXPECT_TRUE(mask[at(g, {12, 12})]);   // 0.283 m away
  EXPECT_TRUE(mask[at(g, {13, 10})]);   // 0.3 m away
  EXPECT_FALSE(traversable_cells(g, 0.3, false)[at(g, {13, 10})]);  // exactly at the radius: not farther
  EXPECT_TRUE(mask[at(g, {0, 0})]);
}

TEST(TraversableCells, UnknownCellsCountOnlyWhenAllowed) {
  std::vector<std::string> rows = blank_rows(5, 1, '?');
  put(rows, 0, 0, '.');
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<std::uint8_t> strict = traversable_cells(g, 0.0, false);
  const std::vector<std::uint8_t> lenient = traversable_cells(g, 0.0, true);
  EXPECT_EQ(std::count(strict.begin(), strict.end(), 1), 1);
  EXPECT_EQ(std::count(lenient.begin(), lenient.end(), 1), 5);
}

TEST(TraversableCells, RejectBadRadius) {
  const OccupancyGrid g(Vec2{0, 0}, 3, 3, 0.1);
  EXPECT_THROW(traversable_cells(g, -0.1, false), std::invalid_argument);
  EXPECT_THROW(traversable_cells(g, std::nan(""), false), std::invalid_argument);
}

TEST(PathDistances, AreOctileDistancesOnAnOpenGrid) {
  const OccupancyGrid g = draw_grid(blank_rows(30, 20, '.'));
  const std::vector<std::uint8_t> mask = traversable_cells(g, 0.0, false);
  const GridCell start{4, 7};
  const std::vector<double> d = path_distances(g, mask, start);
  for (int y = 0; y < g.height(); ++y) {
    for (int x = 0; x < g.width(); ++x) {
      const int dx = std::abs(x - start.ix), dy = std::abs(y - start.iy);
      const double octile = 0.1 * (std::max(dx, dy) + (kSqrt2 - 1.0) * std::min(dx, dy));
      ASSERT_NEAR(d[at(g, {x, y})], octile, 1e-9) << x << "," << y;
    }
  }
}

TEST(PathDistances, GoAroundWallsAndLeaveUnreachableCellsInfinite) {
  // A wall from the bottom up to y = 7, and a closed box at the right.
  std::vector<std::string> rows = blank_rows(20, 10, '.');
  for (int y = 0; y <= 7; ++y) put(rows, 5, y, '#');
  for (int i = 14; i <= 18; ++i) {
    put(rows, i, 2, '#');
    put(rows, i, 6, '#');
  }
  for (int y = 2; y <= 6; ++y) {
    put(rows, 14, y, '#');
    put(rows, 18, y, '#');
  }
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<std::uint8_t> mask = traversable_cells(g, 0.0, false);
  const std::vector<double> d = path_distances(g, mask, {2, 0});
  // Over the wall's top: up 8 rows (diagonals where they help) and back down.
  EXPECT_GT(d[at(g, {8, 0})], 1.5);
  // Each side: 7 straight steps and 2 diagonal ones (no diagonal past the wall's top corner).
  EXPECT_NEAR(d[at(g, {8, 0})], 0.1 * (14 + 4 * kSqrt2), 1e-9);
  EXPECT_TRUE(std::isinf(d[at(g, {16, 4})]));  // inside the box
  EXPECT_TRUE(std::isinf(d[at(g, {5, 3})]));   // the wall itself
  EXPECT_DOUBLE_EQ(d[at(g, {2, 0})], 0.0);
}

TEST(PathDistances, DoNotCutCornersBetweenBlockedCells) {
  std::vector<std::string> rows = blank_rows(3, 3, '.');
  put(rows, 1, 0, '#');
  put(rows, 0, 1, '#');
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<std::uint8_t> mask = traversable_cells(g, 0.0, false);
  const std::vector<double> d = path_distances(g, mask, {0, 0});
  EXPECT_TRUE(std::isinf(d[at(g, {1, 1})]));  // the only way is between the two blocked cells
}

TEST(PathDistances, FromABlockedStartReachNothing) {
  std::vector<std::string> rows = blank_rows(4, 4, '.');
  put(rows, 1, 1, '#');
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<double> d = path_distances(g, traversable_cells(g, 0.0, false), {1, 1});
  EXPECT_TRUE(std::all_of(d.begin(), d.end(), [](double v) { return std::isinf(v); }));
}

TEST(PathDistances, RejectAMaskOfTheWrongSizeOrAStartOffTheGrid) {
  const OccupancyGrid g = draw_grid(blank_rows(4, 4, '.'));
  EXPECT_THROW(path_distances(g, std::vector<std::uint8_t>(15, 1), {0, 0}), std::invalid_argument);
  EXPECT_THROW(path_distances(g, traversable_cells(g, 0.0, false), {4, 0}), std::out_of_range);
}

TEST(PlanPath, GoesAroundAWallWithAnOptimalPath) {
  std::vector<std::string> rows = blank_rows(40, 30, '.');
  for (int y = 0; y <= 22; ++y) put(rows, 20, y, '#');
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<std::uint8_t> mask = traversable_cells(g, 0.28, false);
  const GridCell start{8, 5}, goal{32, 5};
  const std::vector<GridCell> path = plan_path(g, mask, start, goal);
  ASSERT_FALSE(path.empty());
  EXPECT_EQ(path.front(), start);
  EXPECT_EQ(path.back(), goal);
  expect_valid_path(g, mask, path);
  // It passes above the wall's end, with the inflation margin.
  int top = 0;
  for (GridCell c : path) top = std::max(top, c.iy);
  EXPECT_GE(top, 23 + 2);
  // A* is optimal: its length equals the path distance.
  const std::vector<double> d = path_distances(g, mask, start);
  EXPECT_NEAR(path_length(g, path), d[at(g, goal)], 1e-9);
}

TEST(PlanPath, PassesThroughAOneMetreDoorway) {
  // Two rooms split by a wall at x = 25 with a 1.0 m (10 cell) doorway.
  std::vector<std::string> rows = blank_rows(50, 40, '.');
  for (int y = 0; y < 40; ++y) {
    if (y < 15 || y >= 25) put(rows, 25, y, '#');
  }
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<std::uint8_t> mask = traversable_cells(g, 0.28, false);
  const std::vector<GridCell> path = plan_path(g, mask, {5, 35}, {45, 5});
  ASSERT_FALSE(path.empty());
  expect_valid_path(g, mask, path);
  bool through_door = false;
  for (GridCell c : path) through_door |= c.ix == 25 && c.iy >= 15 && c.iy < 25;
  EXPECT_TRUE(through_door);
}

TEST(PlanPath, FindsNoPathThroughAGapNarrowerThanTheRobot) {
  std::vector<std::string> rows = blank_rows(50, 40, '.');
  for (int y = 0; y < 40; ++y) {
    if (y < 18 || y >= 22) put(rows, 25, y, '#');  // a 0.4 m gap
  }
  const OccupancyGrid g = draw_grid(rows);
  EXPECT_TRUE(plan_path(g, traversable_cells(g, 0.28, false), {5, 20}, {45, 20}).empty());
  // A thin robot fits.
  EXPECT_FALSE(plan_path(g, traversable_cells(g, 0.1, false), {5, 20}, {45, 20}).empty());
}

TEST(PlanPath, DoesNotSlipDiagonallyBetweenBlockedCells) {
  std::vector<std::string> rows = blank_rows(6, 6, '#');
  put(rows, 0, 0, '.');
  put(rows, 1, 1, '.');  // diagonal neighbours only
  const OccupancyGrid g = draw_grid(rows);
  EXPECT_TRUE(plan_path(g, traversable_cells(g, 0.0, false), {0, 0}, {1, 1}).empty());
}

TEST(PlanPath, HandlesTrivialAndBadRequests) {
  std::vector<std::string> rows = blank_rows(5, 5, '.');
  put(rows, 4, 4, '#');
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<std::uint8_t> mask = traversable_cells(g, 0.0, false);
  EXPECT_EQ(plan_path(g, mask, {2, 2}, {2, 2}), (std::vector<GridCell>{{2, 2}}));
  EXPECT_TRUE(plan_path(g, mask, {0, 0}, {4, 4}).empty());  // the goal is blocked
  EXPECT_THROW(plan_path(g, mask, {0, 0}, {5, 0}), std::out_of_range);
  EXPECT_THROW(plan_path(g, mask, {-1, 0}, {1, 1}), std::out_of_range);
  EXPECT_THROW(plan_path(g, std::vector<std::uint8_t>(3, 1), {0, 0}, {1, 1}), std::invalid_argument);
}

TEST(FindFrontiers, AreFreeCellsBesideUnknownGroupedEightConnected) {
  std::vector<std::string> rows = blank_rows(20, 12, '?');
  for (int y = 2; y <= 5; ++y) {
    for (int x = 2; x <= 6; ++x) put(rows, x, y, '.');  // a free box: its ring is a frontier
  }
  for (int x = 12; x <= 17; ++x) put(rows, x, 9, '.');    // a free strip
  for (int x = 12; x <= 17; ++x) put(rows, x, 10, '#');
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<Frontier> frontiers = find_frontiers(g, 1);
  ASSERT_EQ(frontiers.size(), 2u);
  // Row-major order of their first cells: the box (row 2) before the strip (row 9).
  EXPECT_EQ(frontiers[0].cells.size(), 14u);  // the box's border: 5 * 4 - 3 * 2
  EXPECT_EQ(frontiers[0].cells.front(), (GridCell{2, 2}));
  EXPECT_NEAR(frontiers[0].centroid.x(), g.center_of({4, 0}).x(), 1e-9);
  EXPECT_NEAR(frontiers[0].centroid.y(), 0.5 * (g.center_of({0, 2}).y() + g.center_of({0, 5}).y()), 1e-9);
  EXPECT_EQ(frontiers[1].cells.size(), 6u);
  for (const Frontier& f : frontiers) {
    for (GridCell c : f.cells) EXPECT_TRUE(g.is_free(c));
  }
  // The minimum size drops the strip.
  EXPECT_EQ(find_frontiers(g, 7).size(), 1u);
}

TEST(FindFrontiers, IgnoreTheGridEdgeAndEnclosedSpace) {
  std::vector<std::string> rows = blank_rows(8, 8, '.');  // all known: no frontier
  EXPECT_TRUE(find_frontiers(draw_grid(rows), 1).empty());
  put(rows, 3, 3, '?');
  const std::vector<Frontier> one = find_frontiers(draw_grid(rows), 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].cells.size(), 4u);  // the unknown cell's 4-neighbours
}

// Open unknown space behind a frontier: unknown cells clear of every occupied cell, reached
// 4-connected from the frontier, within the given radius and budget.
TEST(OpenUnknownCells, CountTheUnknownSpaceBehindAFrontierButNotSliversAlongWalls) {
  const std::vector<std::string> rows = {
      "??????????",  // y = 5
      "??????????",  // y = 4
      "..........",  // y = 3: a free strip, open unknown space above it
      "##########",  // y = 2
      "??????????",  // y = 1: a sliver below the wall, every cell beside an occupied one
      "..........",  // y = 0: another free strip
  };
  const OccupancyGrid g = draw_grid(rows);
  const std::vector<Frontier> frontiers = find_frontiers(g, 1);
  ASSERT_EQ(frontiers.size(), 2u);  // row-major: the lower strip first
  std::vector<std::uint8_t> marks;
  EXPECT_EQ(open_unknown_cells(g, frontiers[0].cells, 1000, marks), 0u);   // the sliver
  EXPECT_EQ(open_unknown_cells(g, frontiers[1].cells, 1000, marks), 20u);  // rows 4 and 5
  EXPECT_EQ(open_unknown_cells(g, frontiers[1].cells, 7, marks), 7u);      // the budget
  // within 0.15 m of the centre of cell (0, 4): cells (0, 4), (1, 4), (0, 5), (1, 5)
  EXPECT_EQ(open_unknown_cells(g, frontiers[1].cells, 1000, marks, g.center_of({0, 4}), 0.15), 4u);
  for (std::uint8_t m : marks) EXPECT_EQ(m, 0);  // left as found
  std::vector<std::uint8_t> wrong(3, 0);
  EXPECT_THROW(open_unknown_cells(g, frontiers[1].cells, 1000, wrong), std::invalid_argument);
}

// Every search against its whole-grid definition on one grid: the known clearance, traversable
// cells at the planners' radii, frontiers, and path distances from each of a few start cells.
void expect_whole_grid_results(const OccupancyGrid& g, const std::vector<GridCell>& starts, const std::string& where) {
  const std::vector<double> whole = g.squared_clearance();
  test::expect_capped_clearance(g, whole, where);
  // 1.3 m: beyond the no-obstacle clearance of the smallest crops; 1.7 m: beyond the cap
  for (double radius : {0.0, 0.1, 0.28, 0.3, 0.38, 0.75, 1.3, 1.7}) {
    for (bool unknown_ok : {false, true}) {
      ASSERT_EQ(traversable_cells(g, radius, unknown_ok), test::whole_grid_traversable(g, whole, radius, unknown_ok))
          << where << " radius " << radius << (unknown_ok ? ", unknown traversable" : "");
    }
  }
  for (std::size_t min_cells : {1u, 4u}) {
    test::expect_same_frontiers(find_frontiers(g, min_cells), test::whole_grid_frontiers(g, min_cells),
                                where + " min_cells " + std::to_string(min_cells));
  }
  const std::vector<std::uint8_t> mask = traversable_cells(g, 0.28, false);
  for (GridCell start : starts) {
    for (double offset : {0.0, 0.037}) {
      ASSERT_EQ(path_distances(g, mask, start, offset), test::whole_grid_path_distances(g, mask, start, offset))
          << where << " from " << start.ix << "," << start.iy << " offset " << offset;
    }
  }
}

// Grids whose evidence covers only part of them, as the robot's map does: evidence in a random
// box (some of it back to exactly 0), free space with random obstacles and unknown patches,
// and crops that cut the evidence or leave margins around it.
TEST(GridSearches, EqualTheirWholeGridDefinitionsOnRandomPartlyKnownGrids) {
  cranium::Random rng = cranium::Random(5).stream("grid_searches_windowed");
  const auto below = [&](int n) { return static_cast<int>(rng.below(static_cast<std::uint64_t>(n))); };
  for (int trial = 0; trial < 40; ++trial) {
    const int w = 8 + below(40), h = 8 + below(40);
    OccupancyGrid g(Vec2{-1.0, 2.0}, w, h, 0.1);
    const GridBox known{{below(w / 2), below(h / 2)}, {w / 2 + below(w - w / 2), h / 2 + below(h - h / 2)}};
    for (int y = known.lo.iy; y <= known.hi.iy; ++y) {
      for (int x = known.lo.ix; x <= known.hi.ix; ++x) {
        const int kind = below(20);
        if (kind < 14) g.add_evidence({x, y}, -3.0f);       // free
        else if (kind < 16) g.add_evidence({x, y}, 3.0f);   // occupied
        else if (kind < 17) g.add_evidence({x, y}, 0.2f);   // unknown, with some evidence
      }
    }
    for (int i = 0; i < 3; ++i) {  // evidence that went back to exactly 0
      const GridCell c{known.lo.ix + below(known.width()), known.lo.iy + below(known.height())};
      g.add_evidence(c, -g.log_odds(c));
    }
    std::vector<GridCell> starts;
    for (int i = 0; i < 3; ++i) starts.push_back({known.lo.ix + below(known.width()), known.lo.iy + below(known.height())});
    expect_whole_grid_results(g, starts, "trial " + std::to_string(trial));

    const GridCell lo{below(w) - 3, below(h) - 3};
    const GridCell hi{lo.ix + 3 + below(w), lo.iy + 3 + below(h)};
    if (std::max(lo.ix, 0) > std::min(hi.ix, w - 1) || std::max(lo.iy, 0) > std::min(hi.iy, h - 1)) continue;
    OccupancyGrid part = g.crop(lo, hi);
    expect_whole_grid_results(part, {{0, 0}, {part.width() / 2, part.height() / 2}},
                              "trial " + std::to_string(trial) + ", cropped");
    part.keep_clearance();
    expect_whole_grid_results(part, {{part.width() - 1, part.height() - 1}},
                              "trial " + std::to_string(trial) + ", cropped, kept");
  }
}

// The same on the maps the robot made in a real episode (the default scenario's office).
TEST(GridSearches, EqualTheirWholeGridDefinitionsOnEpisodeSnapshots) {
  for (const std::string& file : test::episode_snapshot_files()) {
    test::Snapshot s = test::load_snapshot(file);
    const std::optional<GridCell> robot = s.grid.cell_at(s.robot.position());
    ASSERT_TRUE(robot) << file;
    s.grid.keep_clearance();
    const GridBox& box = s.grid.evidence_bounds();
    expect_whole_grid_results(s.grid, {*robot, {(box.lo.ix + box.hi.ix) / 2, (box.lo.iy + box.hi.iy) / 2}}, file);
  }
}

// The kept clearance, updated at the cost of what changed, against a fresh whole-grid transform
// after each of many rounds of changes: obstacles appearing and vanishing in a small patch (the
// update redoes only around it), across the grid (it redoes everything), none at all; grids
// copied on the way (a published snapshot) keep theirs.
TEST(GridSearches, AKeptClearanceEqualsAFreshOneAfterEveryRoundOfChanges) {
  cranium::Random rng = cranium::Random(9).stream("kept_clearance_rounds");
  const auto below = [&](int n) { return static_cast<int>(rng.below(static_cast<std::uint64_t>(n))); };
  OccupancyGrid g(Vec2{0, 0}, 130, 110, 0.1);
  for (int y = 5; y < 100; ++y) {
    for (int x = 10; x < 120; ++x) g.add_evidence({x, y}, below(12) == 0 ? 3.0f : -3.0f);
  }
  g.keep_clearance();
  test::expect_capped_clearance(g, g.squared_clearance(), "start");
  for (int round = 0; round < 60; ++round) {
    const OccupancyGrid before = g;
    const std::vector<std::uint8_t> before_values = *before.capped_clearance();
    const int kind = below(6);
    const int changes = kind == 0 ? 0 : kind == 1 ? 40 : 12;
    const GridCell patch{below(126), below(106)};
    for (int i = 0; i < changes; ++i) {
      const GridCell c = kind == 1 ? GridCell{below(130), below(110)} : GridCell{patch.ix + below(5), patch.iy + below(5)};
      g.add_evidence(c, below(2) == 0 ? 6.0f : -6.0f);
    }
    g.keep_clearance();
    test::expect_capped_clearance(g, g.squared_clearance(), "round " + std::to_string(round));
    ASSERT_EQ(*before.capped_clearance(), before_values) << "round " << round << ": a copy changed";
    if (round % 10 == 0) {  // the crop a snapshot is: it carries its part
      const GridBox& b = g.evidence_bounds();
      const OccupancyGrid part = g.crop({b.lo.ix - 3, b.lo.iy - 3}, {b.hi.ix + 3, b.hi.iy + 2});
      test::expect_capped_clearance(part, part.squared_clearance(), "round " + std::to_string(round) + ", cropped");
    }
  }
}

// Each recorded snapshot of the episode, kept, then changed into the next one cell by cell (as
// the mapper's evidence changes it) and kept again.
TEST(GridSearches, AKeptClearanceFollowsTheEpisodeFromSnapshotToSnapshot) {
  const std::vector<std::string> files = test::episode_snapshot_files();
  test::Snapshot first = test::load_snapshot(files.front());
  OccupancyGrid g = first.grid;
  g.keep_clearance();
  for (std::size_t k = 1; k < files.size(); ++k) {
    const test::Snapshot next = test::load_snapshot(files[k]);
    ASSERT_EQ(next.grid.width(), g.width());
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) {
        const GridCell c{x, y};
        if (next.grid.log_odds(c) != g.log_odds(c)) g.add_evidence(c, next.grid.log_odds(c) - g.log_odds(c));
      }
    }
    g.keep_clearance();
    test::expect_capped_clearance(g, g.squared_clearance(), files[k]);
    ASSERT_EQ(traversable_cells(g, 0.3, false), traversable_cells(next.grid, 0.3, false)) << files[k];
  }
}

}  // namespace
}  // namespace cera
