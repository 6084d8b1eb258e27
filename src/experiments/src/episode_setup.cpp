#include "episode_setup.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "building_settings.hpp"
#include "robots/errors.hpp"
#include "robots/noise.hpp"
#include "robots/robot_config.hpp"
#include "robots/simulation.hpp"
#include "scenario_values.hpp"
#include "start_pose.hpp"

namespace experiments::detail {

namespace {

[[noreturn]] void bad(const Scenario& s, std::string_view path, const std::string& what) {
  throw ScenarioError(s.where(path) + ": " + what);
}

std::string generated_name(const robots::BuildingSpec& b) {
  return "generated building (seed " + std::to_string(b.seed) + ", " + format_number(b.width_m) + " m x " +
         format_number(b.height_m) + " m, speckle " + format_number(b.speckle) + ")";
}

// The path of the setting a generator message ("speckle: ...") names, where it has an origin.
std::string building_path(const Scenario& s, std::string_view message) {
  for (const BuildingSetting& b : building_settings()) {
    const std::string path = "world.generate." + b.attribute;
    if (message.starts_with(b.attribute + ":") && s.origins.contains(path)) return path;
  }
  return s.origins.contains("world.generate") ? "world.generate" : "world";
}

robots::World generate_world(const Scenario& s, std::optional<robots::BuildingPlan>& plan) {
  try {
    plan = robots::generate_building(s.building);
  } catch (const std::invalid_argument& e) {
    bad(s, building_path(s, e.what()), std::string("world.generate.") + e.what());
  }
  plan->map.yaml_path = generated_name(s.building);
  try {
    return robots::World::from_occupancy_map(plan->map);
  } catch (const std::exception& e) {
    bad(s, "world.generate", std::string("world.generate: ") + e.what());
  }
}

robots::World load_world(const Scenario& s, std::optional<robots::BuildingPlan>& plan) {
  if (s.world_format == WorldFormat::generated) return generate_world(s, plan);
  const char* path = s.world_format == WorldFormat::mjcf ? "world.mjcf" : "world.map";
  if (s.world_file.empty()) bad(s, "world", "the scenario names no world (world.mjcf or world.map)");
  try {
    return s.world_format == WorldFormat::mjcf ? robots::World::from_mjcf(s.world_file)
                                                : robots::World::from_map_yaml(s.world_file);
  } catch (const std::exception& e) {
    bad(s, path, std::string(path) + ": " + e.what());
  }
}

constexpr double kGroundTruthCellM = 0.1;
constexpr double kFineGroundTruthCellM = 0.025;  // a quarter of the robot's map cells

// True when `truth` holds a room the robot fits in: a free cell enclosed by walls (not connected,
// 4-neighbours through cells that are not occupied, to the grid's border, which lies outside
// every wall) with no occupied cell within `clearance` cells. Only asked when a start is outside.
bool has_room(const robots::GroundTruthGrid& truth, int clearance) {
  using Cell = robots::GroundTruthGrid::Cell;
  const int w = truth.width, h = truth.height;
  std::vector<char> outside(static_cast<std::size_t>(w) * h, 0);
  std::vector<std::pair<int, int>> todo;
  const auto visit = [&](int ix, int iy) {
    const std::size_t i = static_cast<std::size_t>(iy) * w + ix;
    if (ix < 0 || iy < 0 || ix >= w || iy >= h || outside[i] || truth.cells[i] == Cell::occupied) return;
    outside[i] = 1;
    todo.emplace_back(ix, iy);
  };
  for (int ix = 0; ix < w; ++ix) visit(ix, 0), visit(ix, h - 1);
  for (int iy = 0; iy < h; ++iy) visit(0, iy), visit(w - 1, iy);
  while (!todo.empty()) {
    const auto [ix, iy] = todo.back();
    todo.pop_back();
    visit(ix + 1, iy), visit(ix - 1, iy), visit(ix, iy + 1), visit(ix, iy - 1);
  }
  const auto clear = [&](int ix, int iy) {
    for (int y = std::max(0, iy - clearance); y <= std::min(h - 1, iy + clearance); ++y) {
      for (int x = std::max(0, ix - clearance); x <= std::min(w - 1, ix + clearance); ++x) {
        if (truth.at(x, y) == Cell::occupied) return false;
      }
    }
    return true;
  };
  for (int iy = 0; iy < h; ++iy) {
    for (int ix = 0; ix < w; ++ix) {
      const std::size_t i = static_cast<std::size_t>(iy) * w + ix;
      if (!outside[i] && truth.cells[i] != Cell::occupied && clear(ix, iy)) return true;
    }
  }
  return false;
}

std::string rounded(double v) { return format_number(std::round(v * 1000.0) / 1000.0); }

// The free space reachable from the start, which must be enclosed: a start pose outside the
// walls would run an "exploration" of the open plane around the building, whose coverage means
// nothing. Reachable cells on the grid's border (the grid spans the walls plus one cell) show it.
// `start_given`: the scenario's own start, else the world's default.
robots::GroundTruthGrid enclosed_free_space(const Scenario& s, const robots::World& world, bool start_given) {
  robots::GroundTruthGrid truth = world.ground_truth(*s.start, kGroundTruthCellM);
  const auto reachable = [&](int ix, int iy) { return truth.at(ix, iy) == robots::GroundTruthGrid::Cell::reachable; };
  bool open = false;
  for (int ix = 0; ix < truth.width; ++ix) open = open || reachable(ix, 0) || reachable(ix, truth.height - 1);
  for (int iy = 0; iy < truth.height; ++iy) open = open || reachable(0, iy) || reachable(truth.width - 1, iy);
  if (!open) return truth;
  const std::string world_path = s.world_format == WorldFormat::mjcf ? "world.mjcf" : "world.map";
  const int clearance = static_cast<int>(std::floor(world.robot_footprint_radius() / truth.cell_size));
  if (!has_room(truth, clearance)) {
    bad(s, "world", world_path + ": the world has no free space enclosed by walls (" +
                        (s.world_format == WorldFormat::map_yaml
                             ? "the floor plan is all walls or unknown pixels, or has no room the robot fits in"
                             : "its MJCF has no walls (geoms of group 1) around a room") +
                        "; expected a building whose rooms are closed by walls)");
  }
  const std::string at = "(" + rounded(s.start->x) + ", " + rounded(s.start->y) + ")";
  if (!start_given) {
    bad(s, "world", world_path + ": the world's default start " + at +
                        " is not inside its walls: the free space around it reaches the world's edge (give the "
                        "scenario a <start x=\"...\" y=\"...\"/> in one of its rooms)");
  }
  bad(s, "start", "start: " + at + " is not inside the world's walls: the free space around it reaches the world's edge "
                               "(expected a start pose in an enclosed room)");
}

// Where a setting that does not fit the world is blamed: its own line, or the world's when it was
// left at its default (the world is then what does not fit).
std::string_view setting_or_world(const Scenario& s, std::string_view path) {
  return s.origins.contains(std::string(path)) ? path : "world";
}
std::string default_note(const Scenario& s, std::string_view path) {
  return s.origins.contains(std::string(path)) ? "" : " (its default; set " + std::string(path) + " to fit the world)";
}

// Sensor times are whole milliseconds: the physics step must be too, and the sonar's period a
// multiple of it (robots::Simulation refuses both; checked here, before the episode's folder is
// touched, with the setting's line).
void check_timing(const Scenario& s, const robots::World& world) {
  const double timestep_ms = world.model()->opt.timestep * 1000.0;
  const long long step = std::llround(timestep_ms);
  if (timestep_ms < 1.0 - 1e-9 || std::abs(timestep_ms - static_cast<double>(step)) > 1e-9) {
    bad(s, "world", "world: expected a world whose physics timestep is a whole number of milliseconds, got " +
                        format_number(timestep_ms) + " ms (<option timestep> in its MJCF)");
  }
  if (s.robot.sonar.period_ms % step != 0) {
    bad(s, setting_or_world(s, "robot.sonar.period_ms"),
        "robot.sonar.period_ms: expected a multiple of the world's physics timestep (" + std::to_string(step) +
            " ms), got " + std::to_string(s.robot.sonar.period_ms) + default_note(s, "robot.sonar.period_ms"));
  }
}

int steps_per_cycle(const Scenario& s, const robots::World& world) {
  const double timestep_ms = world.model()->opt.timestep * 1000.0;
  const double steps = static_cast<double>(s.cycle_period_ms) / timestep_ms;
  if (std::abs(steps - std::round(steps)) > 1e-9 || std::round(steps) < 1) {
    bad(s, setting_or_world(s, "run.cycle_period_ms"),
        "run.cycle_period_ms: expected a multiple of the world's physics timestep (" + format_number(timestep_ms) +
            " ms), got " + std::to_string(s.cycle_period_ms) + default_note(s, "run.cycle_period_ms"));
  }
  return static_cast<int>(std::round(steps));
}

void check_read(const Scenario& s, const std::vector<std::string>& unread, const std::string& path_of_first) {
  if (unread.empty()) return;
  const std::string& name = unread.front();
  bad(s, path_of_first.empty() ? "model.params." + name : path_of_first,
      "model.params." + name + ": cognitive model '" + s.model + "' has no parameter '" + name + "'");
}

const cera::ModelInfo& find_model(const Scenario& s, const cera::ModelRegistry& models) {
  const cera::ModelInfo* info = models.find(s.model);
  if (!info) {
    std::string known;
    for (const cera::ModelInfo* m : models.list()) known += (known.empty() ? "" : ", ") + m->name;
    bad(s, "model.name", "model.name: unknown cognitive model '" + s.model + "' (known: " + known + ")");
  }
  return *info;
}

BuiltModel build_checked(const Scenario& s, const cera::ModelInfo& info, const std::map<std::string, double>& params,
                         std::string_view where, const std::string& path_of_unread) {
  BuiltModel built;
  try {
    built = detail::build_model(info, params, model_random(s.seed));
  } catch (const std::invalid_argument& e) {
    bad(s, where, "model.params: " + std::string(e.what()));
  }
  if (!built.model) bad(s, "model.name", "model.name: the factory of '" + s.model + "' built no model");
  check_read(s, built.unread, path_of_unread);
  return built;
}

// The model, and every parameter its scripted changes name, checked by building it.
std::unique_ptr<cera::CognitiveModel> build_model(Scenario& s, const cera::ModelRegistry& models,
                                                  ScriptedModel*& scripted) {
  const cera::ModelInfo& info = find_model(s, models);
  BuiltModel built = build_checked(s, info, s.model_params, "model.params", "");
  std::vector<ScriptedEvent> changes;
  std::map<std::string, double> changed = s.model_params;
  for (const ScriptedEvent& e : s.events) {
    if (!changes_model(e)) continue;
    changed[model_param_name(e)] = parse_number(e.value, NumberRange::any());
    Scenario at_event = s;
    at_event.origins["event"] = e.origin;
    build_checked(at_event, info, changed, "event", "event");
    changes.push_back(e);
  }
  s.model_params = built.used;  // the defaults it read too, for the resolved scenario
  if (changes.empty()) return std::move(built.model);
  auto model = std::make_unique<ScriptedModel>(info, s.model_params, s.seed, std::move(changes), std::move(built.model));
  scripted = model.get();
  return model;
}

// What the file alone could not check of its events and expectations.
void check_lists(const Scenario& s, const robots::World& world) {
  int obstacles = -1;  // counted when an event needs it
  for (const ScriptedEvent& e : s.events) {
    if (e.action != EventAction::drop_obstacle && e.action != EventAction::park_obstacle) continue;
    if (obstacles < 0) obstacles = robots::Simulation(world, *s.start).obstacle_count();
    if (e.index >= obstacles) {
      throw ScenarioError(e.origin + ": events." + to_string(e.action) + ".index: the world has " +
                          std::to_string(obstacles) + " spare obstacles (obstacle0.." + std::to_string(obstacles - 1) +
                          "), got " + std::to_string(e.index));
    }
  }
  const bool posts_traced = s.trace == TraceLevel::standard || s.trace == TraceLevel::full;
  for (const Expectation& x : s.expectations) {
    if (x.kind == ExpectationKind::post && !posts_traced) {
      throw ScenarioError(x.origin + ": expectations.post: expected trace.level standard or full (posts are not traced at " +
                          to_string(s.trace) + ")");
    }
  }
}

// The robots module's names of the settings it checks, and their scenario paths: messages name
// what the user wrote.
constexpr std::pair<std::string_view, std::string_view> kRobotFields[] = {
    {"SonarConfig.rays_per_cone", "robot.sonar.rays_per_cone"},
    {"SonarConfig.cone_aperture_deg", "robot.sonar.cone_aperture_deg"},
    {"SonarConfig.min_range", "robot.sonar.min_range_m"},
    {"SonarConfig.max_range", "robot.sonar.max_range_m"},
    {"SonarConfig.period_ms", "robot.sonar.period_ms"},
    {"SonarConfig.max_incidence_deg", "robot.sonar.max_incidence_deg"},
    {"BumperConfig.press_threshold_n", "robot.bumper.press_threshold_n"},
    {"MotorLimits.max_speed", "robot.motor.max_speed_mps"},
    {"MotorLimits.max_turn_rate", "robot.motor.max_turn_rate_radps"},
    {"SonarNoise.", "noise.sonar."},
    {"BumperNoise.", "noise.bumper."},
    {"OdometryNoise.", "noise.odometry."},
    {"> min_range", "> robot.sonar.min_range_m"},
};

// robots::validate's message in the scenario's words, at the line of the setting it names.
[[noreturn]] void bad_robot_setting(const Scenario& s, std::string message) {
  std::string path;
  for (const auto& [internal, scenario_path] : kRobotFields) {
    const std::size_t at = message.find(internal);
    if (at == std::string::npos) continue;
    message.replace(at, internal.size(), scenario_path);
    if (path.empty() && at == 0) path = message.substr(0, message.find(' '));
  }
  bad(s, path.empty() ? "robot" : path, message);
}

// What the parameter table's ranges cannot say (one setting against another), then the robots
// module's own checks.
void check_robot_settings(const Scenario& s) {
  const robots::SonarConfig& sonar = s.robot.sonar;
  if (!(sonar.max_range > sonar.min_range)) {
    const bool max_given = s.origins.contains("robot.sonar.max_range_m");
    bad(s, max_given ? "robot.sonar.max_range_m" : "robot.sonar.min_range_m",
        max_given ? "robot.sonar.max_range_m: expected a number > robot.sonar.min_range_m (" + format_number(sonar.min_range) +
                        "), got " + format_number(sonar.max_range)
                  : "robot.sonar.min_range_m: expected a number < robot.sonar.max_range_m (" +
                        format_number(sonar.max_range) + "), got " + format_number(sonar.min_range));
  }
  try {
    robots::validate(s.robot);
    robots::validate(s.noise);
  } catch (const std::invalid_argument& e) {
    bad_robot_setting(s, e.what());
  }
}

}  // namespace

EpisodeSetup prepare_episode(const Scenario& scenario, const cera::ModelRegistry& models) {
  robots::install_mujoco_handlers();
  Scenario s = scenario;
  check_robot_settings(s);
  if (s.workers == 0 && s.mode != robots::LoopMode::lockstep) {
    bad(s, "cranium.workers",
        std::string("cranium.workers: ") + to_string(s.mode) +
            " mode needs at least 1 worker (free-running CRANIUM scheduling runs on a thread pool)");
  }
  ScriptedModel* scripted = nullptr;
  std::unique_ptr<cera::CognitiveModel> model = build_model(s, models, scripted);

  std::optional<robots::BuildingPlan> building;
  robots::World world = load_world(s, building);
  const bool start_given = start_position_given(s);
  const robots::Pose2D start = resolve_start(s, world);
  if (s.start_settings.random) {  // the resolved scenario gives the pose drawn, and says so
    s.start_settings.drawn_around = s.start.value_or(robots::Pose2D{s.start_settings.x.value_or(world.default_start().x),
                                                                     s.start_settings.y.value_or(world.default_start().y),
                                                                     s.start_settings.theta.value_or(world.default_start().theta)});
    s.start_settings.random = false;
  }
  s.start = start;
  check_timing(s, world);
  robots::GroundTruthGrid truth = enclosed_free_space(s, world, start_given);
  const int steps = steps_per_cycle(s, world);
  check_lists(s, world);
  robots::GroundTruthGrid fine_truth = world.ground_truth(*s.start, kFineGroundTruthCellM);
  return EpisodeSetup{std::move(s),     std::move(world),      std::move(building), steps,
                      std::move(truth), std::move(fine_truth), std::move(model),    scripted};
}

void check_model(const Scenario& scenario, const cera::ModelRegistry& models) {
  Scenario s = scenario;
  ScriptedModel* scripted = nullptr;
  build_model(s, models, scripted);
}

}  // namespace experiments::detail
