#include "experiments/cli.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>

#include "experiments/episode.hpp"
#include "scenario_values.hpp"

namespace experiments {

namespace {

constexpr int kBadInput = 2;
constexpr int kFailed = 3;

const char* const kUsage =
    "usage: cera run [SCENARIO] [--out DIR] [--seed N] [--duration S] [--model NAME]\n"
    "                [--mode lockstep|fast|realtime] [--workers N] [--trace LEVEL] [--no-video]\n"
    "                [--set PATH=VALUE]...\n"
    "       cera models\n"
    "       cera help\n";

// Flags that set one parameter: flag -> parameter path.
struct ParameterFlag {
  const char* flag;
  const char* path;
};
constexpr ParameterFlag kParameterFlags[] = {
    {"--seed", "run.seed"},         {"--duration", "run.duration_s"}, {"--model", "model.name"},
    {"--mode", "run.mode"},         {"--workers", "cranium.workers"}, {"--trace", "trace.level"},
};

std::string help_text() {
  std::string text = kUsage;
  text +=
      "\n"
      "cera run: runs one episode and writes its folder (scenario.xml, trace.jsonl, coverage.csv,\n"
      "map.png, coverage.png, video.mp4, metrics.json last). SCENARIO is a file or the name of a\n"
      "built-in scenario (" + builtin_scenarios_dir().string() + "/NAME.xml); default: default.xml.\n"
      "Flags override the scenario; --set PATH=VALUE sets any parameter by its path:\n";
  for (const std::string& path : parameter_paths()) text += "  " + path + "\n";
  text += "Exit codes: 0 completed, 2 bad input, 3 any other end (diverged, model_error, interrupted, ...).\n"
          "cera models: lists the cognitive models.\n";
  return text;
}

}  // namespace

CommandLine parse_command_line(const std::vector<std::string>& args) {
  CommandLine c;
  if (args.empty()) throw UsageError("no command given (expected run, models or help)");
  const std::string& command = args[0];
  if (command == "help" || command == "--help" || command == "-h") return c;
  if (command == "models") {
    if (args.size() > 1) throw UsageError("models: unexpected argument '" + args[1] + "'");
    c.command = CommandLine::Command::models;
    return c;
  }
  if (command != "run") throw UsageError("unknown command '" + command + "' (expected run, models or help)");
  c.command = CommandLine::Command::run;

  for (std::size_t i = 1; i < args.size(); ++i) {
    std::string flag = args[i];
    std::optional<std::string> inline_value;  // --flag=value
    if (flag.starts_with("--") && flag.find('=') != std::string::npos) {
      inline_value = flag.substr(flag.find('=') + 1);
      flag = flag.substr(0, flag.find('='));
    }
    const auto value = [&]() -> std::string {
      if (inline_value) return *inline_value;
      if (i + 1 >= args.size()) throw UsageError(flag + ": expected a value");
      return args[++i];
    };
    if (flag == "--help" || flag == "-h") {
      c.command = CommandLine::Command::help;
      return c;
    }
    if (flag == "--out") {
      c.out_dir = value();
      if (c.out_dir->empty()) throw UsageError("--out: expected a folder");
      continue;
    }
    if (flag == "--no-video") {
      if (inline_value) throw UsageError("--no-video takes no value");
      c.overrides.push_back({"video.enabled", "false", "--no-video"});
      continue;
    }
    if (flag == "--set") {
      const std::string assignment = value();
      const std::size_t eq = assignment.find('=');
      if (eq == std::string::npos || eq == 0) throw UsageError("--set: expected PATH=VALUE, got '" + assignment + "'");
      const std::string path = assignment.substr(0, eq);
      c.overrides.push_back({path, assignment.substr(eq + 1), "--set " + path});
      continue;
    }
    bool known = false;
    for (const ParameterFlag& f : kParameterFlags) {
      if (flag == f.flag) {
        c.overrides.push_back({f.path, value(), f.flag});
        known = true;
        break;
      }
    }
    if (known) continue;
    if (flag.starts_with("-")) throw UsageError("run: unknown option '" + flag + "'");
    if (c.scenario) throw UsageError("run: more than one scenario given ('" + *c.scenario + "', '" + flag + "')");
    c.scenario = flag;
  }
  return c;
}

std::filesystem::path scenario_file(const CommandLine& command) {
  if (!command.scenario) return default_scenario_path();
  const std::filesystem::path given = *command.scenario;
  if (std::filesystem::exists(given)) return given;
  const std::filesystem::path builtin = builtin_scenarios_dir() / (given.string() + ".xml");
  if (given.extension() != ".xml" && given.parent_path().empty() && std::filesystem::exists(builtin)) return builtin;
  throw ScenarioError(given.string() + ": no such scenario file (nor a built-in scenario of that name)");
}

Scenario scenario_for(const CommandLine& command, const cera::ModelRegistry& models) {
  Scenario s = load_scenario(scenario_file(command), models);
  for (const ParameterOverride& o : command.overrides) set_parameter(s, o.path, o.value, o.origin, std::filesystem::current_path(), models);
  return s;
}

int run_cli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err, const std::atomic<bool>* stop) {
  CommandLine command;
  try {
    command = parse_command_line(args);
  } catch (const UsageError& e) {
    err << "cera: " << e.what() << "\n" << kUsage;
    return kBadInput;
  }

  if (command.command == CommandLine::Command::help) {
    out << help_text();
    return 0;
  }
  if (command.command == CommandLine::Command::models) {
    const std::vector<const cera::ModelInfo*> models = cera::ModelRegistry::builtin().list();
    std::size_t width = 0;
    for (const cera::ModelInfo* m : models) width = std::max(width, m->name.size());
    for (const cera::ModelInfo* m : models) out << std::left << std::setw(static_cast<int>(width) + 2) << m->name << m->description << "\n";
    return 0;
  }

  try {
    const Scenario scenario = scenario_for(command);
    EpisodeOptions options;
    options.out_dir = command.out_dir ? *command.out_dir : default_out_dir(scenario);
    options.stop = stop;
    const EpisodeResult r = run_episode(scenario, options);
    const EpisodeMetrics& m = r.metrics;
    out << m.status << ": " << m.scenario << " (" << m.world << ", " << m.model << ", seed " << m.seed << ", " << m.mode
        << "): coverage " << detail::format_number(std::round(m.coverage_final * 1000.0) / 1000.0) << " after "
        << detail::format_number(m.sim_time_s) << " s simulated, " << detail::format_number(std::round(m.wall_time_s * 10.0) / 10.0)
        << " s wall -> " << r.out_dir.string() << "\n";
    if (r.status != EpisodeStatus::completed) err << "cera: " << m.status << ": " << m.message << "\n";
    if (m.video.error) err << "cera: video dropped: " << *m.video.error << "\n";
    return exit_code(r.status);
  } catch (const ScenarioError& e) {
    err << e.what() << "\n";
    return kBadInput;
  } catch (const std::exception& e) {
    err << "cera: " << e.what() << "\n";
    return kFailed;
  }
}

}  // namespace experiments
