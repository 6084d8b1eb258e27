// A floor plan's Simulation steps a model without the plan's walls: the walls near the robot
// are copied into wall slots, and the sonar casts against the walls outside the model. Stepped
// side by side with the same world's full model (every wall a geom, stepped as it is, sonar by
// mj_ray), from the same state, it meets the same contacts, hears the same echoes and feels
// the same bumps.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <vector>

#include "cranium/random.hpp"
#include "robots/building_generator.hpp"
#include "robots_test_support.hpp"

namespace robots {
namespace {


// A contact as positions and depth, whichever geoms (slots or walls) made it.
using ContactKey = std::array<double, 7>;

std::vector<ContactKey> contacts(const mjData* d) {
  std::vector<ContactKey> out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    out.push_back({c.pos[0], c.pos[1], c.pos[2], c.dist, std::abs(c.frame[0]), std::abs(c.frame[1]), std::abs(c.frame[2])});
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The full model's state set to the pooled one's: the same joints, velocities and solver warm start.
void copy_state(const Simulation& from, Simulation& to) {
  const mjModel* m = from.model();
  mjData* d = to.mutable_data();
  std::copy_n(from.data()->qpos, m->nq, d->qpos);
  std::copy_n(from.data()->qvel, m->nv, d->qvel);
  std::copy_n(from.data()->qacc_warmstart, m->nv, d->qacc_warmstart);
  std::copy_n(from.data()->act, m->na, d->act);
}

// Contacts with a wall slot.
int wall_contacts(const Simulation& sim) {
  int n = 0;
  for (int i = 0; i < sim.data()->ncon; ++i) {
    for (const int g : {sim.data()->contact[i].geom1, sim.data()->contact[i].geom2}) {
      const char* name = mj_id2name(sim.model(), mjOBJ_GEOM, g);
      n += name && std::string(name).rfind("map_wall_slot_", 0) == 0;
    }
  }
  return n;
}

BuildingSpec spec(double width_m, double height_m, std::uint64_t seed, double speckle) {
  BuildingSpec s;
  s.width_m = width_m;
  s.height_m = height_m;
  s.seed = seed;
  s.speckle = speckle;
  return s;
}

// The same command to both at `step`: every 2 s, turn somewhere for 0.5 s, then drive straight
// on at `speed` into whatever is there.
void wander(long step, double speed, cranium::Random& random, Simulation& a, Simulation& b) {
  if (step % 250 != 0) return;
  const bool turn = step % 1000 == 0;
  cera::MotorCommand command;
  command.v = turn ? 0.0 : speed;
  command.w = turn ? random.uniform(-3.0, 3.0) : 0.0;
  command.issued_ms = a.time_ms();
  a.set_motor_command(command);
  b.set_motor_command(command);
}

// Drives both with the same random commands for `seconds`, resetting the full model's
// simulation to the pooled one's state before every step; returns the wall contacts compared.
int compare_side_by_side(const World& pooled_world, double seconds, std::uint64_t seed) {
  const World full_world = World::from_mjcf_string(pooled_world.mjcf(), "full");
  EXPECT_EQ(full_world.physics_model(), full_world.model());
  Simulation pooled(pooled_world, pooled_world.default_start());
  Simulation full(full_world, pooled_world.default_start());
  cranium::Random random(seed);
  int compared = 0;
  const auto steps = static_cast<long>(seconds / pooled.timestep());
  for (long step = 0; step < steps; ++step) {
    wander(step, 0.8, random, pooled, full);
    copy_state(pooled, full);
    pooled.sense();
    full.sense();
    if (pooled.health() != SimulationHealth::running) break;
    const auto a = contacts(pooled.data()), b = contacts(full.data());
    EXPECT_EQ(a.size(), b.size()) << "step " << step;
    for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
      for (int k = 0; k < 7; ++k) EXPECT_NEAR(a[i][k], b[i][k], 1e-9) << "step " << step << " contact " << i;
    }
    compared += wall_contacts(pooled);
    EXPECT_EQ(pooled.sonar_scanned(), full.sonar_scanned());
    if (pooled.sonar_scanned()) {
      for (int i = 0; i < sonar_count; ++i) {
        const double x = pooled.sonar_scan().range_m[i], y = full.sonar_scan().range_m[i];
        if (std::isinf(x) || std::isinf(y)) {
          EXPECT_EQ(x, y) << "step " << step << " sonar " << i;
        } else {
          EXPECT_NEAR(x, y, 1e-9) << "step " << step << " sonar " << i;
        }
      }
    }
    // the touch sensors under the bumper panels, the wheel encoders
    for (int i = 0; i < pooled.model()->nsensordata; ++i) {
      EXPECT_NEAR(pooled.data()->sensordata[i], full.data()->sensordata[i], 1e-5) << "step " << step << " sensor " << i;
    }
    EXPECT_EQ(pooled.bumper_pressed(), full.bumper_pressed()) << "step " << step;
    if (::testing::Test::HasFailure()) break;
    pooled.advance();
    full.advance();
  }
  return compared;
}

// An MJCF world's window on its world body: stepped beside the same file with every geom, from
// the same start and with the same commands (no state copied over), the trajectory, contacts,
// echoes and bumps are the same to the bit, through bumps into walls and furniture.
void expect_same_as_every_geom(const std::string& name, double seconds, std::uint64_t seed,
                               const std::vector<std::pair<int, Pose2D>>& obstacles = {}) {
  SCOPED_TRACE(name);
  const World windowed = World::from_mjcf(testing::world_file(name));
  const World all = World::from_mjcf(testing::world_file(name), StaticGeoms::all);
  ASSERT_NE(windowed.map_physics(), nullptr);
  EXPECT_EQ(all.map_physics(), nullptr);
  EXPECT_EQ(all.physics_model(), all.model());
  Simulation a(windowed, windowed.default_start(), {}, {}, seed), b(all, all.default_start(), {}, {}, seed);
  for (const char* body : {"obstacle0", "obstacle1", "obstacle2", "obstacle3"}) {
    EXPECT_EQ(windowed.model()->body_weldid[mj_name2id(windowed.model(), mjOBJ_BODY, body)], 0) << body;
  }
  cranium::Random random(seed);
  int wall_contact_steps = 0, most_world_geoms = 0;
  for (const auto& [index, pose] : obstacles) {
    a.place_obstacle(index, pose);
    b.place_obstacle(index, pose);
  }
  const auto steps = static_cast<long>(seconds / a.timestep());
  for (long step = 0; step < steps; ++step) {
    wander(step, 0.9, random, a, b);
    a.sense();
    b.sense();
    a.advance();
    b.advance();
    ASSERT_EQ(a.health(), SimulationHealth::running);
    ASSERT_EQ(b.health(), SimulationHealth::running);
    const mjData *da = a.data(), *db = b.data();
    ASSERT_EQ(da->ncon, db->ncon) << "step " << step;
    for (int i = 0; i < da->ncon; ++i) {
      ASSERT_EQ(std::memcmp(da->contact[i].pos, db->contact[i].pos, sizeof da->contact[i].pos), 0) << "step " << step;
      ASSERT_EQ(da->contact[i].dist, db->contact[i].dist) << "step " << step;
    }
    ASSERT_EQ(std::memcmp(da->qpos, db->qpos, sizeof(mjtNum) * a.model()->nq), 0) << "step " << step;
    ASSERT_EQ(std::memcmp(da->qvel, db->qvel, sizeof(mjtNum) * a.model()->nv), 0) << "step " << step;
    ASSERT_EQ(std::memcmp(da->sensordata, db->sensordata, sizeof(mjtNum) * a.model()->nsensordata), 0) << "step " << step;
    ASSERT_EQ(a.sonar_scan().range_m, b.sonar_scan().range_m) << "step " << step;
    ASSERT_EQ(a.bumper_pressed(), b.bumper_pressed()) << "step " << step;
    // contacts of the robot with the world body's walls and furniture
    const mjModel* m = all.model();
    const auto static_geom = [&](int g) { return m->geom_bodyid[g] == 0 && m->geom_type[g] != mjGEOM_PLANE; };
    bool robot_wall = false;
    for (int i = 0; i < db->ncon; ++i) robot_wall = robot_wall || static_geom(db->contact[i].geom1) || static_geom(db->contact[i].geom2);
    wall_contact_steps += robot_wall;
    most_world_geoms = std::max(most_world_geoms, a.model()->body_geomnum[0]);
  }
  // it did bump, and the window was a small part of the world body
  EXPECT_GT(wall_contact_steps, 100);
  EXPECT_LT(most_world_geoms, all.model()->body_geomnum[0] / 2);
}

TEST(WallPool, AnMjcfWorldsWindowStepsAsEveryGeomBitForBit) {
  // obstacle 1 pressed into the office's east wall (a mocap body is welded to the world, as
  // the walls are: MuJoCo never makes their contacts, so the window needs no room for them),
  // obstacle 2 in the corridor
  expect_same_as_every_geom("office", 60.0, 3, {{1, Pose2D{5.86, -2.0, 0.0}}, {2, Pose2D{2.0, 0.3, 0.5}}});
  expect_same_as_every_geom("maze", 30.0, 4);
}

TEST(WallPool, ASpeckledBuildingCollidesAndEchoesAsItsFullModel) {
  BuildingPlan plan = generate_building(spec(12, 10, 5, 0.02));
  plan.map.yaml_path = "speckled";
  const World world = World::from_occupancy_map(plan.map);
  const int compared = compare_side_by_side(world, 10.0, 11);
  EXPECT_GT(compared, 100);
}

TEST(WallPool, ARotatedFloorPlanCollidesAndEchoesAsItsFullModel) {
  // the plan turned about its origin, so that no wall is aligned with the world's axes
  BuildingPlan plan = generate_building(spec(10, 9, 6, 0.005));
  const double turn = 0.4, c = std::cos(turn), s = std::sin(turn);
  plan.map.origin.theta = turn;
  plan.map.start_pose = Pose2D{c * plan.start.x - s * plan.start.y, s * plan.start.x + c * plan.start.y, turn};
  plan.map.yaml_path = "turned";
  const World world = World::from_occupancy_map(plan.map);
  const int compared = compare_side_by_side(world, 10.0, 12);
  EXPECT_GT(compared, 100);
}

TEST(WallPool, TheStepCostsTheSameWallSlotsInAnyBuilding) {
  // the slots are as many as walls can be near the robot at once: the building's size does not count
  const BuildingSpec small = spec(12, 10, 1, 0.01), large = spec(40, 36, 1, 0.01);
  const auto slots = [](const BuildingSpec& s) {
    const World world = World::from_occupancy_map(generate_building(s).map);
    EXPECT_LT(world.physics_model()->ngeom, 200);
    return world.physics_model()->ngeom;
  };
  const int a = slots(small), b = slots(large);
  EXPECT_LT(std::abs(a - b), 40) << a << " " << b;
}

}  // namespace
}  // namespace robots
