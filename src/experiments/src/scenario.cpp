#include "experiments/scenario.hpp"

#include "scenario_parameters.hpp"

#ifndef CERA_SCENARIOS_DIR
#error "CERA_SCENARIOS_DIR must name the repository's scenarios/ folder"
#endif

namespace experiments {

namespace {
std::string one_line(std::string text) {
  for (char& c : text) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  return text;
}
}  // namespace

ScenarioError::ScenarioError(const std::string& what) : std::runtime_error(one_line(what)) {}

std::string Scenario::where(std::string_view path) const {
  if (const auto it = origins.find(std::string(path)); it != origins.end()) return it->second;
  return source.empty() ? "scenario" : source;
}

const char* to_string(WorldFormat format) {
  switch (format) {
    case WorldFormat::mjcf: return "mjcf";
    case WorldFormat::map_yaml: return "map";
    case WorldFormat::generated: return "generate";
  }
  return "unknown";
}

const char* to_string(TraceLevel level) {
  switch (level) {
    case TraceLevel::none: return "none";
    case TraceLevel::commands: return "commands";
    case TraceLevel::standard: return "standard";
    case TraceLevel::full: return "full";
  }
  return "unknown";
}

const char* to_string(robots::LoopMode mode) {
  switch (mode) {
    case robots::LoopMode::lockstep: return "lockstep";
    case robots::LoopMode::fast: return "fast";
    case robots::LoopMode::realtime: return "realtime";
  }
  return "unknown";
}

const char* to_string(EventAction action) {
  switch (action) {
    case EventAction::set: return "set";
    case EventAction::kill_sonar: return "kill_sonar";
    case EventAction::stick_sonar: return "stick_sonar";
    case EventAction::revive_sonar: return "revive_sonar";
    case EventAction::kill_bumper: return "kill_bumper";
    case EventAction::revive_bumper: return "revive_bumper";
    case EventAction::drop_obstacle: return "drop_obstacle";
    case EventAction::park_obstacle: return "park_obstacle";
    case EventAction::push: return "push";
  }
  return "unknown";
}

const char* to_string(ExpectationKind kind) {
  switch (kind) {
    case ExpectationKind::metric: return "metric";
    case ExpectationKind::coverage: return "coverage";
    case ExpectationKind::bump_reflex: return "bump_reflex";
    case ExpectationKind::post: return "post";
  }
  return "unknown";
}

void set_parameter(Scenario& scenario, std::string_view path, std::string_view value, const std::string& origin,
                   const std::filesystem::path& base_dir, const cera::ModelRegistry& models) {
  const detail::SetContext ctx{base_dir, models};
  const std::string params_prefix = std::string(detail::kModelParamsElement) + ".";
  try {
    if (path.starts_with(params_prefix)) {
      detail::set_model_param(scenario, path.substr(params_prefix.size()), value);
    } else if (const detail::Parameter* p = detail::find_parameter(path)) {
      p->set(scenario, value, ctx);
    } else {
      throw ScenarioError(origin + ": unknown parameter '" + std::string(path) +
                          "' (cera run --help lists the parameter paths)");
    }
  } catch (const std::invalid_argument& error) {
    throw ScenarioError(origin + ": " + std::string(path) + ": " + error.what());
  }
  scenario.origins[std::string(path)] = origin;
}

std::vector<std::string> parameter_paths() {
  std::vector<std::string> out;
  for (const detail::Parameter& p : detail::parameters()) {
    out.push_back(p.path());
    if (p.path() == "model.period_ms") out.push_back(std::string(detail::kModelParamsElement) + ".<name>");
  }
  return out;
}

std::filesystem::path builtin_scenarios_dir() { return CERA_SCENARIOS_DIR; }
std::filesystem::path default_scenario_path() { return builtin_scenarios_dir() / "default.xml"; }

}  // namespace experiments
