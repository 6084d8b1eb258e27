#pragma once
// A floor plan's physics at a cost independent of its size. MuJoCo's step visits every geom of
// its model (kinematics, the broadphase's sort, ray casts), so a World made from a floor plan
// steps a physics model without the plan's walls: the robot, the scene and a fixed number of
// wall slots. Before each position stage, a Simulation's WallPool copies the walls near the
// robot (StaticWalls::near) into the slots of its own copy of that model; the slots left over
// collide with nothing. The World's full model, with every wall, serves rendering, ground truth
// and start-pose checks.
#include <cstddef>
#include <vector>

#include <mujoco/mjmodel.h>

#include "mujoco_ptr.hpp"
#include "static_walls.hpp"

namespace robots::detail {

// What a World made from a floor plan keeps for its Simulations; or, for an MJCF world, its
// window on the world body's static geoms (World::add_window_physics).
struct MapPhysics {
  ModelPtr model;          // robot, scene, obstacles, and `slots` wall slots (geoms, consecutive)
  StaticWalls walls;       // the plan's walls, as in the full model
  int first_slot = -1;     // geom id of slot 0
  int slots = 0;           // at least as many as walls come within `reach` of any point
  double reach = 0.0;      // metres from the robot's origin: its footprint and a margin
  // An MJCF world's window: `model` is the full model with the world body's last geoms (the
  // walls, from first_slot on) as slots, one for each; the world body holds its other geoms
  // and the filled slots only (its geom count follows the walls near), so that MuJoCo's
  // collision pass, which pairs every world-body geom with every body, tests the walls near
  // and meets the same contacts in the same order. The sonar casts against the full model.
  bool world_body_window = false;
};

// How far the robot may move in one step without leaving its walls' reach (1.2 m/s for 2 ms
// is 2.4 mm; a push would have to reach 100 m/s).
inline constexpr double kWallReachMargin = 0.2;

class WallPool {
 public:
  // `model`: the Simulation's own copy of physics.model; `full`: the world's model (the walls'
  // contact settings).
  WallPool(mjModel* model, const MapPhysics& physics, const mjModel* full);

  // The walls within reach of (x, y) into the slots (in wall order), the other slots off.
  // Throws std::logic_error if more walls are near than there are slots.
  void update(double x, double y);

 private:
  void fill(int slot, std::size_t wall);
  void clear(int slot);

  mjModel* m_;
  const MapPhysics& physics_;
  const mjModel* full_;
  std::vector<std::size_t> held_;
  std::vector<std::size_t> near_;
  bool started_ = false;
};

}  // namespace robots::detail
