// Floor plans become MuJoCo worlds: merged wall boxes that cover exactly the wall pixels, an
// outer wall where the map has none, and a robot that can drive in them.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "map_files.hpp"
#include "robots_test_support.hpp"

namespace robots {
namespace {

using testing::MapFiles;
using testing::shared_map;

bool starts_with(const char* name, const char* prefix) {
  return name && std::string(name).rfind(prefix, 0) == 0;
}

// How many map_wall boxes hold each pixel's centre (row-major).
std::vector<int> wall_cover(const World& world, const OccupancyMap& map) {
  const mjModel* m = world.model();
  std::vector<int> cover(map.cells.size(), 0);
  const double c = std::cos(map.origin.theta), s = std::sin(map.origin.theta);
  for (int g = 0; g < m->ngeom; ++g) {
    if (!starts_with(mj_id2name(m, mjOBJ_GEOM, g), "map_wall_")) continue;
    EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
    EXPECT_EQ(m->geom_group[g], 1);
    // the box in the map's own frame (x along columns, y up the rows)
    const double wx = m->geom_pos[3 * g] - map.origin.x, wy = m->geom_pos[3 * g + 1] - map.origin.y;
    const double lx = c * wx + s * wy, ly = -s * wx + c * wy;
    const double hx = m->geom_size[3 * g], hy = m->geom_size[3 * g + 1];
    const double res = map.resolution;
    for (int col = static_cast<int>(std::floor((lx - hx) / res)); col <= static_cast<int>((lx + hx) / res); ++col) {
      for (int up = static_cast<int>(std::floor((ly - hy) / res)); up <= static_cast<int>((ly + hy) / res); ++up) {
        const int row = map.height - 1 - up;
        if (col < 0 || row < 0 || col >= map.width || row >= map.height) continue;
        const double px = (col + 0.5) * res, py = (up + 0.5) * res;
        if (std::abs(px - lx) < hx && std::abs(py - ly) < hy) ++cover[static_cast<std::size_t>(row) * map.width + col];
      }
    }
  }
  return cover;
}

void expect_walls_cover_exactly_the_blocked_pixels(const World& world, const OccupancyMap& map) {
  const auto cover = wall_cover(world, map);
  int wrong = 0;
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      const int n = cover[static_cast<std::size_t>(row) * map.width + col];
      if (n != (map.blocked(row, col) ? 1 : 0)) {
        if (++wrong <= 5) ADD_FAILURE() << "pixel row " << row << " col " << col << ": " << n << " boxes";
      }
    }
  }
  EXPECT_EQ(wrong, 0);
}

int count_geoms(const World& world, const char* prefix) {
  int n = 0;
  for (int g = 0; g < world.model()->ngeom; ++g) n += starts_with(mj_id2name(world.model(), mjOBJ_GEOM, g), prefix);
  return n;
}

class SharedMap : public ::testing::TestWithParam<std::string> {};

TEST_P(SharedMap, WallsCoverExactlyTheWallPixels) {
  const OccupancyMap map = read_occupancy_map(shared_map(GetParam()));
  const World world = World::from_map_yaml(shared_map(GetParam()));
  expect_walls_cover_exactly_the_blocked_pixels(world, map);
  // merged: far fewer boxes than wall pixels
  const auto blocked = std::count_if(map.cells.begin(), map.cells.end(), [](MapCell c) { return c != MapCell::free; });
  EXPECT_LT(count_geoms(world, "map_wall_") * 3, blocked);
}

TEST_P(SharedMap, LoadsWithoutWarningsAndTheRobotDrives) {
  const World world = World::from_map_yaml(shared_map(GetParam()));
  EXPECT_TRUE(world.load_warnings().empty());
  const Pose2D start = world.default_start();
  Simulation sim(world, start);
  testing::drive(sim, 0.4, 0.0, 2.0);
  testing::drive(sim, 0.0, 1.5, 1.0);
  testing::drive(sim, 0.4, 0.0, 1.0);
  ASSERT_EQ(sim.health(), SimulationHealth::running) << sim.health_message();
  const Pose2D end = sim.ground_truth_pose();
  EXPECT_GT(std::hypot(end.x - start.x, end.y - start.y), 0.7);
  EXPECT_NEAR(testing::degrees(testing::wrap(end.theta - start.theta)), 86.0, 10.0);
}

INSTANTIATE_TEST_SUITE_P(Maps, SharedMap, ::testing::Values("cave", "simple_rooms"));

TEST(MapWorld, TheCaveGetsAnOuterWallAndTheRoomsKeepTheirOwn) {
  const World cave = World::from_map_yaml(shared_map("cave"));
  EXPECT_GT(count_geoms(cave, "map_outer_wall_"), 0);
  const World rooms = World::from_map_yaml(shared_map("simple_rooms"));
  EXPECT_EQ(count_geoms(rooms, "map_outer_wall_"), 0);
  // closed: nothing reachable touches the ground-truth grid's edge
  for (const World* world : {&cave, &rooms}) {
    const GroundTruthGrid grid = world->ground_truth(world->default_start());
    EXPECT_GT(grid.reachable_area(), 100.0);
    for (int x = 0; x < grid.width; ++x) {
      EXPECT_NE(grid.at(x, 0), GroundTruthGrid::Cell::reachable);
      EXPECT_NE(grid.at(x, grid.height - 1), GroundTruthGrid::Cell::reachable);
    }
  }
}

TEST(MapWorld, ThePhysicsModelHoldsWallSlotsInsteadOfTheWalls) {
  const World cave = World::from_map_yaml(shared_map("cave"));  // hundreds of boxes
  const mjModel* full = cave.model();
  const mjModel* physics = cave.physics_model();
  ASSERT_NE(physics, full);
  ASSERT_NE(cave.map_physics(), nullptr);
  // the walls are in one static body at the origin, so geom positions are world positions
  const int walls = mj_name2id(full, mjOBJ_BODY, "map_walls");
  ASSERT_GE(walls, 0);
  EXPECT_EQ(full->body_weldid[walls], 0);
  EXPECT_EQ(full->body_pos[3 * walls], 0.0);
  EXPECT_EQ(full->body_geomnum[walls], count_geoms(cave, "map_wall_") + count_geoms(cave, "map_outer_wall_"));
  // the physics model: the same robot and scene, a few slots and no wall
  int slots = 0, named_walls = 0;
  for (int g = 0; g < physics->ngeom; ++g) {
    slots += starts_with(mj_id2name(physics, mjOBJ_GEOM, g), "map_wall_slot_");
    named_walls += starts_with(mj_id2name(physics, mjOBJ_GEOM, g), "map_wall_") &&
                   !starts_with(mj_id2name(physics, mjOBJ_GEOM, g), "map_wall_slot_");
  }
  EXPECT_EQ(named_walls, 0);
  EXPECT_GE(slots, 1);
  EXPECT_LT(slots, full->body_geomnum[walls] / 4);
  EXPECT_EQ(physics->ngeom, full->ngeom - full->body_geomnum[walls] + slots);
  EXPECT_EQ(physics->nq, full->nq);
  EXPECT_EQ(physics->nmocap, full->nmocap);
  // an MJCF world is stepped with every geom it has, its walls and furniture as slots of its
  // world body (wall_pool_test.cpp), or as it is if asked
  const World office = World::from_mjcf(testing::world_file("office"));
  EXPECT_NE(office.map_physics(), nullptr);
  EXPECT_NE(office.physics_model(), office.model());
  EXPECT_EQ(office.physics_model()->ngeom, office.model()->ngeom);
  const World as_written = World::from_mjcf(testing::world_file("office"), StaticGeoms::all);
  EXPECT_EQ(as_written.physics_model(), as_written.model());
  EXPECT_EQ(as_written.map_physics(), nullptr);
}

class MapWorldFiles : public MapFiles {};

TEST_F(MapWorldFiles, SyntheticMapsConvertExactly) {
  write_pgm("plan.pgm", {"..........", ".##....?#.", ".##.....#.", "....###.#.", "#........."});
  for (const char* origin : {"[0.0, 0.0, 0.0]", "[-1.5, 2.0, 0.7]"}) {
    const auto yaml = write_yaml("plan.yaml", "plan.pgm", "", 0.25, origin);
    const OccupancyMap map = read_occupancy_map(yaml);
    const World world = World::from_map_yaml(yaml);
    expect_walls_cover_exactly_the_blocked_pixels(world, map);
    // the merged rectangles: the 2x2 block, the unknown+wall run and the column, the row, the corner
    EXPECT_EQ(count_geoms(world, "map_wall_"), static_cast<int>(merge_wall_pixels(map).size()));
    EXPECT_LE(count_geoms(world, "map_wall_"), 6);
  }
}

TEST_F(MapWorldFiles, OuterWallClosesAnOpenMap) {
  write_pgm("open.pgm", std::vector<std::string>(8, ".........."));  // 2.5 x 2 m, no walls
  const auto yaml = write_yaml("open.yaml", "open.pgm", "start_pose: [1.25, 1.0, 0.0]\n", 0.25);
  const World world = World::from_map_yaml(yaml);
  EXPECT_EQ(count_geoms(world, "map_outer_wall_"), 4);
  const GroundTruthGrid grid = world.ground_truth(world.default_start());
  EXPECT_LE(grid.reachable_area(), 2.5 * 2.0 + 1e-9);
  EXPECT_GE(grid.reachable_area(), 2.5 * 2.0 - 0.1 * 2 * (2.5 + 2.0));
}

TEST_F(MapWorldFiles, StartPoseInsideAWallNamesTheYamlLine) {
  write_pgm("plan.pgm", {"..........", "..........", "...####...", "..........", ".........."});
  const auto yaml = write_yaml("plan.yaml", "plan.pgm", "start_pose: [1.2, 0.25, 0.0]\n", 0.25);
  try {
    World::from_map_yaml(yaml);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(yaml.string() + ":7: start_pose (x 1.200, y 0.250) is inside a wall", 0), 0u) << what;
  }
}

TEST_F(MapWorldFiles, StartPoseFromTheYamlIsTheDefaultStart) {
  write_pgm("plan.pgm", std::vector<std::string>(12, "............"));
  const World world = World::from_map_yaml(write_yaml("plan.yaml", "plan.pgm", "start_pose: [1.5, 1.0, 0.5]\n", 0.25));
  EXPECT_DOUBLE_EQ(world.default_start().x, 1.5);
  EXPECT_DOUBLE_EQ(world.default_start().theta, 0.5);
}

TEST_F(MapWorldFiles, TheGeneratedMjcfIsKept) {
  write_pgm("plan.pgm", {"#..", "..."});
  const World world = World::from_map_yaml(write_yaml("plan.yaml", "plan.pgm"));
  EXPECT_NE(world.mjcf().find("<geom name=\"map_wall_0\" class=\"wall\""), std::string::npos);
  EXPECT_NE(world.mjcf().find("pioneer3dx.xml"), std::string::npos);
}

TEST_F(MapWorldFiles, AWrongModelsFolderIsANamedError) {
  write_pgm("plan.pgm", {"#..", "..."});
  MapWorldOptions options;
  options.models_dir = file("no_models_here");
  const auto yaml = write_yaml("plan.yaml", "plan.pgm");
  try {
    World::from_map_yaml(yaml, options);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(yaml.string() + ": ", 0), 0u) << what;
    EXPECT_NE(what.find("pioneer3dx.xml"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace robots
