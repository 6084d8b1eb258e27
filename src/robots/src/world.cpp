#include "robots/world.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <optional>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "geom_footprint.hpp"
#include "mujoco_handlers.hpp"
#include "mujoco_ptr.hpp"
#include "robot_model.hpp"
#include "robots/errors.hpp"
#include "robots/input_file.hpp"
#include "wall_pool.hpp"

namespace robots {
namespace {

using detail::DataPtr;
using detail::ModelPtr;

struct Loaded {
  mjModel* model = nullptr;
  std::vector<std::string> warnings;
};

// mj_loadXML under the loader lock, its message (and any MuJoCo error) as one line naming `name`.
Loaded load_xml(const char* file, const mjVFS* vfs, const std::string& name) {
  install_mujoco_handlers();
  std::lock_guard lock(detail::mujoco_loader_mutex());
  char message[2048] = "";
  Loaded loaded;
  try {
    loaded.model = mj_loadXML(file, vfs, message, sizeof message);
  } catch (const MujocoError& e) {
    throw std::runtime_error(name + ": " + e.what());
  }
  loaded.warnings = detail::take_thread_warnings();
  if (!loaded.model) throw std::runtime_error(name + ": " + detail::one_line(message));
  // on success the buffer holds the compiler's warning, if any
  if (message[0]) loaded.warnings.push_back(detail::one_line(message));
  return loaded;
}

// Loads MJCF text from memory: a one-file virtual file system.
Loaded load_xml_text(std::string_view xml, const std::string& file_name, const std::string& name) {
  detail::VfsPtr vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), file_name.c_str(), static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error(name + ": cannot make the in-memory MJCF file");
  }
  const int index = mj_findFileVFS(vfs.get(), file_name.c_str());
  std::memcpy(vfs->filedata[index], xml.data(), xml.size());
  return load_xml(file_name.c_str(), vfs.get(), name);
}

// A file name for the virtual file system: letters, digits, '_', '-', '.', ending in .xml.
std::string vfs_file_name(const std::string& name) {
  std::string file;
  for (char c : name) file += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' ? c : '_';
  if (file.empty()) file = "world";
  if (file.size() > 200) file = file.substr(file.size() - 200);
  return file + ".mjcf.xml";
}

// The free point farthest from any wall, in the largest free region (4-connected).
Pose2D most_open_point(const GroundTruthGrid& grid) {
  using Cell = GroundTruthGrid::Cell;
  const int w = grid.width, h = grid.height;
  auto index = [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; };

  // label free regions
  std::vector<int> region(grid.cells.size(), -1);
  int best_region = -1;
  std::size_t best_size = 0;
  for (int y = 0, label = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (grid.at(x, y) == Cell::occupied || region[index(x, y)] >= 0) continue;
      std::size_t size = 0;
      std::vector<std::pair<int, int>> stack{{x, y}};
      region[index(x, y)] = label;
      while (!stack.empty()) {
        const auto [cx, cy] = stack.back();
        stack.pop_back();
        ++size;
        const std::pair<int, int> next[4] = {{cx + 1, cy}, {cx - 1, cy}, {cx, cy + 1}, {cx, cy - 1}};
        for (const auto& [nx, ny] : next) {
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          if (grid.at(nx, ny) == Cell::occupied || region[index(nx, ny)] >= 0) continue;
          region[index(nx, ny)] = label;
          stack.emplace_back(nx, ny);
        }
      }
      if (size > best_size) {
        best_size = size;
        best_region = label;
      }
      ++label;
    }
  }

  // chamfer distance (3-4) to the nearest occupied cell, two passes
  const int far = 1 << 29;
  std::vector<int> dist(grid.cells.size(), far);
  for (std::size_t i = 0; i < dist.size(); ++i) {
    if (grid.cells[i] == Cell::occupied) dist[i] = 0;
  }
  auto relax = [&](int x, int y, int nx, int ny, int cost) {
    if (nx < 0 || ny < 0 || nx >= w || ny >= h) return;
    dist[index(x, y)] = std::min(dist[index(x, y)], dist[index(nx, ny)] + cost);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      relax(x, y, x - 1, y, 3);
      relax(x, y, x, y - 1, 3);
      relax(x, y, x - 1, y - 1, 4);
      relax(x, y, x + 1, y - 1, 4);
    }
  }
  for (int y = h - 1; y >= 0; --y) {
    for (int x = w - 1; x >= 0; --x) {
      relax(x, y, x + 1, y, 3);
      relax(x, y, x, y + 1, 3);
      relax(x, y, x + 1, y + 1, 4);
      relax(x, y, x - 1, y + 1, 4);
    }
  }
  int best = -1;
  Pose2D pose;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (region[index(x, y)] != best_region || dist[index(x, y)] <= best) continue;
      best = dist[index(x, y)];
      pose = Pose2D{grid.origin_x + (x + 0.5) * grid.cell_size, grid.origin_y + (y + 0.5) * grid.cell_size, 0.0};
    }
  }
  return pose;
}

// Data at the model's reference configuration, positions computed.
DataPtr reference_data(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  if (!d) throw std::runtime_error("cannot allocate mjData");
  mj_kinematics(m, d.get());
  return d;
}

// Why the robot cannot start at `start`, if it cannot: its footprint circle would overlap a
// wall or obstacle.
std::optional<std::string> start_pose_problem(const mjModel* m, const detail::RobotModel& robot,
                                              Pose2D start) {
  if (!std::isfinite(start.x) || !std::isfinite(start.y) || !std::isfinite(start.theta)) {
    return "must be finite";
  }
  const DataPtr d = reference_data(m);
  for (const auto& f : detail::wall_footprints(m, d.get(), detail::blocking_zlow, detail::blocking_zhigh)) {
    if (detail::distance_to(f, start.x, start.y) < robot.footprint_radius) {
      const char* geom = mj_id2name(m, mjOBJ_GEOM, f.geom);
      char text[400];
      std::snprintf(text, sizeof text,
                    "(x %.3f, y %.3f) is inside a wall: within %.3f m (the robot's radius) of geom '%s'",
                    start.x, start.y, robot.footprint_radius, geom ? geom : "unnamed");
      return std::string(text);
    }
  }
  return std::nullopt;
}

}  // namespace

struct World::Impl {
  ModelPtr model;
  std::unique_ptr<detail::MapPhysics> map_physics;
  std::string name;
  std::string mjcf;
  std::vector<std::string> load_warnings;
  detail::RobotModel robot;
  Pose2D start;
};

World::World(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;
World::~World() = default;

World World::from_mjcf(const std::filesystem::path& path, StaticGeoms static_geoms) {
  const std::string name = path.string();
  try {
    check_input_file(path, kMaxMjcfBytes);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(name + ": " + e.what() + " (expected an MJCF file)");
  }
  Loaded loaded = load_xml(name.c_str(), nullptr, name);
  World world = from_loaded(loaded.model, name, "", name);
  world.impl_->load_warnings = std::move(loaded.warnings);
  if (static_geoms == StaticGeoms::windowed) world.add_window_physics();
  return world;
}

World World::from_mjcf_string(std::string_view xml, std::string name, StaticGeoms static_geoms) {
  Loaded loaded = load_xml_text(xml, vfs_file_name(name), name);
  World world = from_loaded(loaded.model, name, std::string(xml), name);
  world.impl_->load_warnings = std::move(loaded.warnings);
  if (static_geoms == StaticGeoms::windowed) world.add_window_physics();
  return world;
}

World World::from_map_yaml(const std::filesystem::path& yaml_path, const MapWorldOptions& options) {
  return from_occupancy_map(read_occupancy_map(yaml_path), options);
}

World World::from_occupancy_map(const OccupancyMap& map, const MapWorldOptions& options) {
  const std::string xml = map_world_mjcf(map, options);
  const std::string name = map.yaml_path.string();
  Loaded loaded = load_xml_text(xml, vfs_file_name(map.yaml_path.stem().string()), name);
  const std::string start_source = map.start_pose_line > 0 ? name + ":" + std::to_string(map.start_pose_line) : name;
  World world = from_loaded(loaded.model, name, xml, start_source);
  world.impl_->load_warnings = std::move(loaded.warnings);
  world.add_map_physics(map, options);
  return world;
}

void World::add_map_physics(const OccupancyMap& map, const MapWorldOptions& options) {
  const mjModel* full = impl_->model.get();
  auto physics = std::make_unique<detail::MapPhysics>();
  const DataPtr d = reference_data(full);
  physics->walls = detail::StaticWalls(full, d.get(), mj_name2id(full, mjOBJ_BODY, "map_walls"));
  physics->reach = impl_->robot.footprint_radius + detail::kWallReachMargin;
  physics->slots = static_cast<int>(std::max<std::size_t>(1, physics->walls.most_near(physics->reach)));
  Loaded loaded = load_xml_text(map_physics_mjcf(map, physics->slots, options),
                                vfs_file_name(map.yaml_path.stem().string() + "_physics"), impl_->name);
  physics->model.reset(loaded.model);
  physics->first_slot = mj_name2id(loaded.model, mjOBJ_GEOM, "map_wall_slot_0");
  // a Simulation uses the robot's ids in either model
  const detail::RobotModel other = detail::find_robot(loaded.model, impl_->name);
  const detail::RobotModel& robot = impl_->robot;
  bool same = other.root_body == robot.root_body && other.root_qpos == robot.root_qpos &&
              other.root_qvel == robot.root_qvel && other.left_motor == robot.left_motor &&
              other.right_motor == robot.right_motor && other.left_encoder == robot.left_encoder &&
              other.right_encoder == robot.right_encoder && other.bumper_sites == robot.bumper_sites &&
              other.bumper_touch == robot.bumper_touch && other.obstacle_body == robot.obstacle_body &&
              other.obstacle_mocap == robot.obstacle_mocap && loaded.model->nq == full->nq &&
              loaded.model->nv == full->nv && loaded.model->nmocap == full->nmocap;
  for (int i = 0; i < sonar_count; ++i) same = same && other.sonars[i].site == robot.sonars[i].site;
  if (!same) throw std::logic_error(impl_->name + ": the physics model's robot differs from the world's");
  impl_->map_physics = std::move(physics);
}

void World::add_window_physics() {
  const mjModel* full = impl_->model.get();
  const detail::RobotModel& robot = impl_->robot;
  // only the robot may move: any other body could meet a wall the window leaves out (the
  // spare obstacles are mocap bodies, welded to the world as the walls are: MuJoCo never
  // pairs their geoms with the world body's)
  for (int b = 1; b < full->nbody; ++b) {
    if (full->body_weldid[b] != 0 && full->body_rootid[b] != robot.root_body) return;
  }
  // the windowed geoms: the world body's last ones, each a primitive shape that collides, so
  // that the geoms kept (the floor first) keep their places before them
  const int begin = full->body_geomadr[0], end = begin + full->body_geomnum[0];
  const auto windowed = [&](int g) {
    const int t = full->geom_type[g];
    return t != mjGEOM_PLANE && t != mjGEOM_HFIELD && t != mjGEOM_MESH &&
           (full->geom_contype[g] != 0 || full->geom_conaffinity[g] != 0);
  };
  int first = end;
  while (first > begin && windowed(first - 1)) --first;
  const int count = end - first;
  if (count < 2) return;
  auto physics = std::make_unique<detail::MapPhysics>();
  const DataPtr d = reference_data(full);
  physics->walls = detail::StaticWalls(full, d.get(), first, count, 1.0);
  physics->reach = robot.footprint_radius + detail::kWallReachMargin;
  physics->first_slot = first;
  physics->slots = count;
  physics->world_body_window = true;
  physics->model.reset(mj_copyModel(nullptr, full));
  if (!physics->model) throw std::runtime_error(impl_->name + ": cannot copy the model");
  impl_->map_physics = std::move(physics);
}

World World::from_loaded(mjModel* model, std::string name, std::string mjcf,
                         const std::string& start_pose_source) {
  auto impl = std::make_unique<Impl>();
  impl->model.reset(model);
  impl->name = std::move(name);
  impl->mjcf = std::move(mjcf);
  impl->robot = detail::find_robot(model, impl->name);
  World world(std::move(impl));

  const int numeric = mj_name2id(model, mjOBJ_NUMERIC, "start_pose");
  if (numeric >= 0) {
    if (model->numeric_size[numeric] != 3) {
      throw std::runtime_error(start_pose_source + ": start_pose must have 3 values (x y theta), not " +
                               std::to_string(model->numeric_size[numeric]));
    }
    const mjtNum* v = model->numeric_data + model->numeric_adr[numeric];
    world.impl_->start = Pose2D{v[0], v[1], v[2]};
    // name where the pose came from (for maps: the YAML line)
    if (auto problem = start_pose_problem(model, world.impl_->robot, world.impl_->start)) {
      throw std::runtime_error(start_pose_source + ": start_pose " + *problem);
    }
  } else {
    world.impl_->start = most_open_point(world.ground_truth(Pose2D{}));
  }
  return world;
}

const mjModel* World::model() const noexcept { return impl_->model.get(); }
const mjModel* World::physics_model() const noexcept {
  return impl_->map_physics ? impl_->map_physics->model.get() : impl_->model.get();
}
const detail::MapPhysics* World::map_physics() const noexcept { return impl_->map_physics.get(); }
const std::string& World::name() const noexcept { return impl_->name; }
const std::string& World::mjcf() const noexcept { return impl_->mjcf; }
const std::vector<std::string>& World::load_warnings() const noexcept { return impl_->load_warnings; }
Pose2D World::default_start() const noexcept { return impl_->start; }
double World::robot_footprint_radius() const noexcept { return impl_->robot.footprint_radius; }
const detail::RobotModel& World::robot() const noexcept { return impl_->robot; }

void World::check_start_pose(Pose2D start) const {
  if (auto problem = start_pose_problem(model(), impl_->robot, start)) {
    throw std::runtime_error(impl_->name + ": start pose " + *problem);
  }
}

GroundTruthGrid World::ground_truth(Pose2D start, double cell_size) const {
  const DataPtr d = reference_data(model());
  return ground_truth_grid(model(), d.get(), start, cell_size);
}

std::filesystem::path World::models_dir() { return ROBOTS_MODELS_DIR; }

}  // namespace robots
