#include "episode_setup.hpp"

#include <cmath>
#include <stdexcept>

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

// The free space reachable from the start, which must be enclosed: a start pose outside the
// walls would run an "exploration" of the open plane around the building, whose coverage means
// nothing. Reachable cells on the grid's border (the grid spans the walls plus one cell) show it.
robots::GroundTruthGrid enclosed_free_space(const Scenario& s, const robots::World& world) {
  robots::GroundTruthGrid truth = world.ground_truth(*s.start, kGroundTruthCellM);
  const auto reachable = [&](int ix, int iy) { return truth.at(ix, iy) == robots::GroundTruthGrid::Cell::reachable; };
  bool open = false;
  for (int ix = 0; ix < truth.width; ++ix) open = open || reachable(ix, 0) || reachable(ix, truth.height - 1);
  for (int iy = 0; iy < truth.height; ++iy) open = open || reachable(0, iy) || reachable(truth.width - 1, iy);
  if (open) {
    bad(s, "start",
        "start: (" + format_number(s.start->x) + ", " + format_number(s.start->y) +
            ") is not inside the world's walls: the free space around it reaches the world's edge "
            "(expected a start pose in an enclosed room)");
  }
  return truth;
}

int steps_per_cycle(const Scenario& s, const robots::World& world) {
  const double timestep_ms = world.model()->opt.timestep * 1000.0;
  const double steps = static_cast<double>(s.cycle_period_ms) / timestep_ms;
  if (std::abs(steps - std::round(steps)) > 1e-9 || std::round(steps) < 1) {
    bad(s, "run.cycle_period_ms",
        "run.cycle_period_ms: expected a multiple of the world's physics timestep (" +
            format_number(timestep_ms) +
            " ms), got " + std::to_string(s.cycle_period_ms));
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

}  // namespace

EpisodeSetup prepare_episode(const Scenario& scenario, const cera::ModelRegistry& models) {
  robots::install_mujoco_handlers();
  Scenario s = scenario;
  try {
    robots::validate(s.robot);
  } catch (const std::invalid_argument& e) {
    bad(s, "robot", e.what());
  }
  try {
    robots::validate(s.noise);
  } catch (const std::invalid_argument& e) {
    bad(s, "noise", e.what());
  }
  if (s.workers == 0 && s.mode != robots::LoopMode::lockstep) {
    bad(s, "cranium.workers",
        std::string("cranium.workers: ") + to_string(s.mode) +
            " mode needs at least 1 worker (free-running CRANIUM scheduling runs on a thread pool)");
  }
  ScriptedModel* scripted = nullptr;
  std::unique_ptr<cera::CognitiveModel> model = build_model(s, models, scripted);

  std::optional<robots::BuildingPlan> building;
  robots::World world = load_world(s, building);
  const robots::Pose2D start = resolve_start(s, world);
  if (s.start_settings.random) {  // the resolved scenario gives the pose drawn, and says so
    s.start_settings.drawn_around = s.start.value_or(robots::Pose2D{s.start_settings.x.value_or(world.default_start().x),
                                                                     s.start_settings.y.value_or(world.default_start().y),
                                                                     s.start_settings.theta.value_or(world.default_start().theta)});
    s.start_settings.random = false;
  }
  s.start = start;
  robots::GroundTruthGrid truth = enclosed_free_space(s, world);
  const int steps = steps_per_cycle(s, world);
  check_lists(s, world);
  robots::GroundTruthGrid fine_truth = world.ground_truth(*s.start, kFineGroundTruthCellM);
  return EpisodeSetup{std::move(s),     std::move(world),      std::move(building), steps,
                      std::move(truth), std::move(fine_truth), std::move(model),    scripted};
}

}  // namespace experiments::detail
