// Generated buildings, read back from their files as any floor plan is: the same seed gives the
// same bytes, every room and doorway is reachable by the robot's disc from the start, and
// speckle adds isolated occupied pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "map_files.hpp"
#include "robots/building_generator.hpp"
#include "robots/world.hpp"

namespace robots {
namespace {

using BuildingFiles = testing::MapFiles;

std::string bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

BuildingSpec spec(double w, double h, std::uint64_t seed, double speckle = 0.0) {
  BuildingSpec s;
  s.width_m = w;
  s.height_m = h;
  s.seed = seed;
  s.speckle = speckle;
  return s;
}

// Pixel (col, row of the image) -> world centre, and back.
struct Pixel {
  int col, row;
};
Pixel pixel_of(const OccupancyMap& map, double x, double y) {
  return {static_cast<int>(std::floor((x - map.origin.x) / map.resolution)),
          map.height - 1 - static_cast<int>(std::floor((y - map.origin.y) / map.resolution))};
}

// Where a disc of `radius` m can go from `start`, computed plainly: a pixel is open when no
// occupied pixel's square comes within the radius of its centre (checked against every
// occupied pixel nearby), and open pixels join their 4-neighbours.
std::vector<bool> reachable(const OccupancyMap& map, Pixel start, double radius) {
  const int w = map.width, h = map.height;
  const double r = radius / map.resolution;
  const int reach = static_cast<int>(std::ceil(r + 1.0));
  std::vector<bool> open(map.cells.size(), true);
  for (int row = 0; row < h; ++row) {
    for (int col = 0; col < w; ++col) {
      if (!map.blocked(row, col)) continue;
      for (int dr = -reach; dr <= reach; ++dr) {
        for (int dc = -reach; dc <= reach; ++dc) {
          const int rr = row + dr, cc = col + dc;
          if (rr < 0 || cc < 0 || rr >= h || cc >= w) continue;
          // nearest point of the occupied square to the centre of (rr, cc)
          const double gx = std::max(0.0, std::abs(dc) - 0.5), gy = std::max(0.0, std::abs(dr) - 0.5);
          if (gx * gx + gy * gy < r * r) open[static_cast<std::size_t>(rr) * w + cc] = false;
        }
      }
    }
  }
  std::vector<bool> seen(map.cells.size(), false);
  std::vector<Pixel> stack;
  const auto visit = [&](int col, int row) {
    if (col < 0 || row < 0 || col >= w || row >= h) return;
    const std::size_t i = static_cast<std::size_t>(row) * w + col;
    if (seen[i] || !open[i]) return;
    seen[i] = true;
    stack.push_back({col, row});
  };
  visit(start.col, start.row);
  while (!stack.empty()) {
    const Pixel p = stack.back();
    stack.pop_back();
    visit(p.col + 1, p.row);
    visit(p.col - 1, p.row);
    visit(p.col, p.row + 1);
    visit(p.col, p.row - 1);
  }
  return seen;
}

// Occupied pixels with no occupied pixel among their 8 neighbours.
int isolated_pixels(const OccupancyMap& map) {
  int count = 0;
  for (int row = 1; row + 1 < map.height; ++row) {
    for (int col = 1; col + 1 < map.width; ++col) {
      if (!map.blocked(row, col)) continue;
      bool alone = true;
      for (int dr = -1; dr <= 1; ++dr) {
        for (int dc = -1; dc <= 1; ++dc) alone = alone && ((dr == 0 && dc == 0) || !map.blocked(row + dr, col + dc));
      }
      count += alone;
    }
  }
  return count;
}

TEST_F(BuildingFiles, TheSameSeedGivesTheSameBytes) {
  const BuildingSpec s = spec(24, 18, 7, 0.01);
  write_building(generate_building(s), s, file("a/plan.yaml"));
  write_building(generate_building(s), s, file("b/plan.yaml"));
  EXPECT_EQ(bytes(file("a/plan.yaml")), bytes(file("b/plan.yaml")));
  EXPECT_EQ(bytes(file("a/plan.png")), bytes(file("b/plan.png")));
  EXPECT_EQ(bytes(file("a/plan.png")).rfind("\x89PNG\r\n\x1a\n", 0), 0u);

  const BuildingSpec other = spec(24, 18, 8, 0.01);
  write_building(generate_building(other), other, file("c/plan.yaml"));
  EXPECT_NE(bytes(file("a/plan.png")), bytes(file("c/plan.png")));
}

TEST_F(BuildingFiles, TheFilesHoldThePlanAndLoadAsAWorld) {
  const BuildingSpec s = spec(20, 15, 3, 0.005);
  const BuildingPlan plan = generate_building(s);
  write_building(plan, s, file("plan.yaml"));
  const OccupancyMap map = read_occupancy_map(file("plan.yaml"));
  EXPECT_EQ(map.width, 400);
  EXPECT_EQ(map.height, 300);
  EXPECT_EQ(map.resolution, kBuildingResolution);
  EXPECT_EQ(map.cells, plan.map.cells);
  ASSERT_TRUE(map.start_pose.has_value());
  EXPECT_NEAR(map.start_pose->x, plan.start.x, 1e-9);
  EXPECT_NEAR(map.start_pose->y, plan.start.y, 1e-9);
  EXPECT_EQ(bytes(file("plan.yaml")).rfind("# cera world generate --width-m 20 --height-m 15 --seed 3 --speckle 0.005\n", 0), 0u);

  const World world = World::from_map_yaml(file("plan.yaml"));
  EXPECT_NEAR(world.default_start().x, plan.start.x, 1e-9);
  // the plan leaves room for a disc at least as large as the Pioneer 3DX's footprint
  EXPECT_LE(world.robot_footprint_radius(), kBuildingRobotRadiusM);
  EXPECT_NO_THROW(world.check_start_pose(plan.start));
  EXPECT_GT(world.ground_truth(plan.start).reachable_area(), 0.5 * 20 * 15);
}

TEST_F(BuildingFiles, EveryRoomIsReachableThroughDoorwaysWiderThanTheRobot) {
  const std::vector<BuildingSpec> specs = {spec(8, 8, 1), spec(20, 15, 2), spec(14, 30, 3, 0.01),
                                           spec(30, 26, 4, 0.02), spec(26, 9, 5, 0.5)};
  for (const BuildingSpec& s : specs) {
    SCOPED_TRACE("seed " + std::to_string(s.seed));
    const BuildingPlan plan = generate_building(s);
    write_building(plan, s, file("plan.yaml"));
    const OccupancyMap map = read_occupancy_map(file("plan.yaml"));
    const std::vector<bool> reached = reachable(map, pixel_of(map, plan.start.x, plan.start.y), kBuildingRobotRadiusM);
    const auto at = [&](double x, double y) {
      const Pixel p = pixel_of(map, x, y);
      return reached[static_cast<std::size_t>(p.row) * map.width + p.col];
    };
    ASSERT_GE(plan.rooms.size(), 2u);
    EXPECT_GE(plan.doorways.size(), plan.rooms.size());
    for (const Doorway& d : plan.doorways) {
      EXPECT_GT(d.width_m, 2.0 * kBuildingRobotRadiusM);
      const double along_x = d.opening.x1 - d.opening.x0, along_y = d.opening.y1 - d.opening.y0;
      EXPECT_NEAR(std::max(along_x, along_y), d.width_m, 1e-9);
      EXPECT_TRUE(at((d.opening.x0 + d.opening.x1) / 2, (d.opening.y0 + d.opening.y1) / 2))
          << "doorway at " << d.opening.x0 << ", " << d.opening.y0;
    }
    for (const PlanRect& room : plan.rooms) {
      bool any = false;
      for (double y = room.y0 + 0.025; y < room.y1 && !any; y += kBuildingResolution) {
        for (double x = room.x0 + 0.025; x < room.x1 && !any; x += kBuildingResolution) any = at(x, y);
      }
      EXPECT_TRUE(any) << "room at " << room.x0 << ", " << room.y0;
    }
  }
}

TEST_F(BuildingFiles, SpeckleAddsIsolatedOccupiedPixelsAndRaggedWalls) {
  const OccupancyMap clean = generate_building(spec(20, 15, 9)).map;
  const OccupancyMap noisy = generate_building(spec(20, 15, 9, 0.01)).map;
  EXPECT_EQ(isolated_pixels(clean), 0);
  EXPECT_GT(isolated_pixels(noisy), 100);
  // ragged edges break the walls into many more boxes
  EXPECT_GT(merge_wall_pixels(noisy).size(), 3 * merge_wall_pixels(clean).size());
}

TEST(BuildingSpecs, BadSettingsAreRefusedNamingTheSetting) {
  const auto message = [](const BuildingSpec& s) {
    try {
      generate_building(s);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(message(spec(7.9, 10, 1)), "width_m: expected metres in [8, 200], got 7.9");
  EXPECT_EQ(message(spec(10, 200.5, 1)), "height_m: expected metres in [8, 200], got 200.5");
  EXPECT_EQ(message(spec(NAN, 10, 1)), "width_m: expected metres in [8, 200], got nan");
  EXPECT_EQ(message(spec(10, 10, 1, -0.1)), "speckle: expected a probability in [0, 1], got -0.1");
  EXPECT_EQ(message(spec(10, 10, 1, 1.5)), "speckle: expected a probability in [0, 1], got 1.5");
}

}  // namespace
}  // namespace robots
