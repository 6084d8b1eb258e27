#pragma once
// A world: the compiled MuJoCo model of a scene holding the Pioneer 3DX. It is immutable once
// built; each Simulation makes its own mjData from it, so one World can serve many episodes
// (also on several threads at once). A World must outlive the Simulations made from it.
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <mujoco/mjmodel.h>

#include "robots/ground_truth.hpp"
#include "robots/map_world.hpp"
#include "robots/pose.hpp"

namespace robots {

namespace detail {
struct RobotModel;
struct MapPhysics;
}

// How a Simulation of an MJCF world steps the static geoms of its world body (walls, furniture).
enum class StaticGeoms {
  // Only those near the robot are in the stepped model's world body (physics_model()): MuJoCo
  // pairs every world-body geom with every body at each step, and the far ones never touch.
  // The contacts, their order and so the trajectory are the same, bit for bit, as with every
  // geom; the sonar still casts against all of them. (Worlds whose only moving body is the
  // robot, and whose world body has at least two such geoms after its others.)
  windowed,
  // Every geom stepped as the file has it (for comparisons).
  all,
};

class World {
 public:
  // An MJCF file that includes the robot (models/mjcf/worlds/*.xml). Throws
  // std::runtime_error "<file>: <MuJoCo's message, with its line>" if it does not load, or
  // if the robot's named parts (pioneer, sonar0..7, bumper_*, wheels, motors) are missing.
  static World from_mjcf(const std::filesystem::path& path, StaticGeoms static_geoms = StaticGeoms::windowed);
  // MJCF text; relative include paths resolve against the working directory, so use absolute
  // ones (e.g. World::models_dir() / "pioneer3dx.xml"). `name` is used in messages.
  static World from_mjcf_string(std::string_view xml, std::string name,
                                StaticGeoms static_geoms = StaticGeoms::windowed);
  // A floor plan in the ROS map_server format, converted to walls in memory (map_world.hpp).
  static World from_map_yaml(const std::filesystem::path& yaml_path,
                             const MapWorldOptions& options = {});
  // A floor plan already in memory (a generated building); map.yaml_path names the world.
  static World from_occupancy_map(const OccupancyMap& map, const MapWorldOptions& options = {});

  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  ~World();

  // Every part of the world: what rendering, ground truth and start-pose checks use.
  const mjModel* model() const noexcept;
  // What a Simulation steps: model() itself, or for a floor plan the robot and the scene with
  // wall slots instead of the walls (the walls near the robot are copied in as it moves), or
  // for an MJCF world with StaticGeoms::windowed its window (same geoms, the world body's
  // static ones as slots).
  const mjModel* physics_model() const noexcept;
  const std::string& name() const noexcept;
  // The MJCF text of a world built in memory (maps, strings); empty for files.
  const std::string& mjcf() const noexcept;
  // Warnings MuJoCo gave while compiling the model (none for the worlds in models/mjcf).
  const std::vector<std::string>& load_warnings() const noexcept;

  // <custom><numeric name="start_pose" data="x y theta"/> if the world has one; otherwise the
  // free point farthest from any wall in the largest free region of the ground-truth grid.
  Pose2D default_start() const noexcept;

  // Throws std::runtime_error "<world>: start pose (x, y) overlaps '<geom>'" if the robot's
  // footprint (a circle around all its wall-colliding geoms) would overlap a group-1 geom.
  void check_start_pose(Pose2D start) const;
  double robot_footprint_radius() const noexcept;

  // Ground truth with the spare obstacles parked (ground_truth.hpp).
  GroundTruthGrid ground_truth(Pose2D start, double cell_size = 0.1) const;

  // The robot's parts as found in the model (the same in physics_model(); for the library's
  // own use).
  const detail::RobotModel& robot() const noexcept;
  // A floor plan's walls outside the physics model, and its slots; an MJCF world's window on
  // its world body; null for other worlds.
  const detail::MapPhysics* map_physics() const noexcept;

  // models/mjcf of the source tree this library was built from.
  static std::filesystem::path models_dir();

 private:
  struct Impl;
  explicit World(std::unique_ptr<Impl> impl);
  // start_pose_source: where a custom start_pose came from, for messages ("<file>[:<line>]")
  static World from_loaded(mjModel* model, std::string name, std::string mjcf,
                           const std::string& start_pose_source);
  // The physics model and wall index of a World made from `map`.
  void add_map_physics(const OccupancyMap& map, const MapWorldOptions& options);
  // An MJCF world's window (StaticGeoms::windowed), when it has static geoms to leave out.
  void add_window_physics();
  std::unique_ptr<Impl> impl_;
};

}  // namespace robots
