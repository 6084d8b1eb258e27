#include "episode_setup.hpp"

#include <cmath>
#include <stdexcept>

#include "robots/errors.hpp"
#include "robots/noise.hpp"
#include "robots/robot_config.hpp"
#include "scenario_values.hpp"

namespace experiments::detail {

namespace {

[[noreturn]] void bad(const Scenario& s, std::string_view path, const std::string& what) {
  throw ScenarioError(s.where(path) + ": " + what);
}

robots::World load_world(const Scenario& s) {
  const char* path = s.world_format == WorldFormat::mjcf ? "world.mjcf" : "world.map";
  if (s.world_file.empty()) bad(s, "world", "the scenario names no world (world.mjcf or world.map)");
  try {
    return s.world_format == WorldFormat::mjcf ? robots::World::from_mjcf(s.world_file)
                                                : robots::World::from_map_yaml(s.world_file);
  } catch (const std::exception& e) {
    bad(s, path, std::string(path) + ": " + e.what());
  }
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

std::unique_ptr<cera::CognitiveModel> build_model(Scenario& s, const cera::ModelRegistry& models) {
  const cera::ModelInfo* info = models.find(s.model);
  if (!info) {
    std::string known;
    for (const cera::ModelInfo* m : models.list()) known += (known.empty() ? "" : ", ") + m->name;
    bad(s, "model.name", "model.name: unknown cognitive model '" + s.model + "' (known: " + known + ")");
  }
  cera::ModelParams params(s.model_params);
  cera::ModelContext ctx{params, cranium::Random(s.seed).stream(kModelStream)};
  std::unique_ptr<cera::CognitiveModel> model;
  try {
    model = info->factory(ctx);
  } catch (const std::invalid_argument& e) {
    bad(s, "model.params", "model.params: " + std::string(e.what()));
  }
  if (!model) bad(s, "model.name", "model.name: the factory of '" + s.model + "' built no model");
  for (const std::string& unread : params.unread()) {
    bad(s, "model.params." + unread,
        "model.params." + unread + ": cognitive model '" + s.model + "' has no parameter '" + unread + "'");
  }
  s.model_params = params.used();  // the defaults it read too, for the resolved scenario
  return model;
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
  std::unique_ptr<cera::CognitiveModel> model = build_model(s, models);

  robots::World world = load_world(s);
  if (s.start) {
    try {
      world.check_start_pose(*s.start);
    } catch (const std::exception& e) {
      bad(s, "start", e.what());
    }
  } else {
    s.start = world.default_start();
  }
  const int steps = steps_per_cycle(s, world);
  return EpisodeSetup{std::move(s), std::move(world), steps, std::move(model)};
}

}  // namespace experiments::detail
