#pragma once
// A scenario: everything an episode depends on (world, start pose, robot and noise settings,
// cognitive model and its parameters, duration, mode, seed, CRANIUM workers, cycle periods,
// video and trace settings). An episode is a function of its scenario, and in lockstep mode a
// pure one.
//
// Scenario files are XML with one uniform shape: elements hold attributes, and every setting
// has a parameter path "element.attribute" ("run.duration_s", "noise.sonar.range_sd_m",
// "model.params.curiosity_gain"). The same paths serve command-line overrides and sweeps
// (set_parameter). The schema, with every default, is the comment block at the top of
// scenarios/default.xml.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cera/cognitive_model.hpp"
#include "cranium/clock.hpp"
#include "robots/building_generator.hpp"
#include "robots/noise.hpp"
#include "robots/physics_loop.hpp"
#include "robots/pose.hpp"
#include "robots/robot_config.hpp"

namespace experiments {

// Bad input, as one line: "<where>: <what was expected>", where <where> is "FILE:LINE",
// "FILE", or the command-line flag that gave the value.
class ScenarioError : public std::runtime_error {
 public:
  explicit ScenarioError(const std::string& what);  // line breaks in `what` become spaces
};

// generated: a building made from Scenario::building (world.generate.*) when the episode is
// prepared, and written into its folder (building.yaml, building.png).
enum class WorldFormat { mjcf, map_yaml, generated };

// How the trace is stored: trace.jsonl.zst (zstd frames) or plain trace.jsonl; either has
// trace.index.json beside it.
enum class TraceFormat { jsonl_zst, jsonl };

// Which workspace events the trace gets.
enum class TraceLevel {
  none,      // no trace (an empty trace file)
  commands,  // wins, context and parameter commands, processor errors, the core layer's lines
  standard,  // everything but the per-command activation dumps
  full,      // everything
};

struct VideoSettings {
  bool enabled = true;
  int width = 640;
  int height = 480;
  double fps = 30.0;  // frames per simulated second
};

// A scripted event (<events> in a scenario file): something done to the world, the robot's
// sensors or the cognitive model at a simulated time. Its element name is its action.
enum class EventAction {
  set,            // path, value: a noise.* or model.params.* parameter takes a new value
  kill_sonar,     // index: the transducer never echoes again (noise.sonar.dead)
  stick_sonar,    // index: the transducer repeats its last reading (noise.sonar.stuck)
  revive_sonar,   // index: the transducer works again (neither dead nor stuck)
  kill_bumper,    // index: the panel is never pressed again (noise.bumper.dead_panels)
  revive_bumper,  // index: the panel works again
  drop_obstacle,  // index, x, y, theta: a spare obstacle (obstacle0..3) stands at the pose
  park_obstacle,  // index: the spare obstacle goes back under the floor
  push,           // fx, fy, duration_ms: a horizontal world-frame force on the chassis
};

struct ScriptedEvent {
  EventAction action = EventAction::set;
  cranium::TimeMs at_ms = 0;      // simulated; given in seconds (at_s)
  std::string path;               // set
  std::string value;              // set
  int index = 0;                  // sensors and obstacles
  robots::Pose2D pose;            // drop_obstacle
  double fx = 0.0, fy = 0.0;      // push, newtons
  cranium::TimeMs duration_ms = 0;  // push
  std::string origin;             // "FILE:LINE"
};

// An expectation (<expectations>) on the episode's metrics or on its trace. An episode that
// runs to its end with some expectation failing ends as failed_expectations.
enum class ExpectationKind {
  metric,      // path (a number in metrics.json, e.g. "bumper_events"), min and/or max
  coverage,    // at_least by by_s (default: the end)
  bump_reflex, // every bumper press in [after_s, before_s) answered by a reflex within within_ms
  post,        // a post of type and/or signal (in ws, by a processor) within within_s after after_s
};

struct Expectation {
  ExpectationKind kind = ExpectationKind::metric;
  std::string path;                      // metric
  std::optional<double> min, max;        // metric
  double at_least = 0.0;                 // coverage
  std::optional<double> by_s;            // coverage
  double within_ms = 20.0;               // bump_reflex
  double after_s = 0.0;                  // bump_reflex, post
  std::optional<double> before_s;        // bump_reflex
  std::string type, signal, workspace;   // post ("" matches any)
  std::string by;                        // post: the posting processor ("sonar_predictor_3"; "" any)
  std::optional<double> within_s;        // post (default: until the end)
  std::string origin;                    // "FILE:LINE"
};

// How an episode's start pose is made when the scenario does not give the whole of it.
struct StartSettings {
  // Coordinates given (world frame); each one not given is the world's default start's.
  std::optional<double> x, y, theta;
  // Draw x, y and theta uniformly from the free space reachable from the pose above, with the
  // episode's seeded generator, at least clearance_m from every wall.
  bool random = false;
  double clearance_m = 0.5;
  // Set when the episode drew its start: the pose it was drawn around (for scenario.xml).
  std::optional<robots::Pose2D> drawn_around;
};

struct Scenario {
  std::string name = "default";                  // a file without one: the file's name, less .xml

  WorldFormat world_format = WorldFormat::mjcf;
  std::filesystem::path world_file;              // absolute (mjcf, map_yaml)
  robots::BuildingSpec building;                 // generated
  // The start pose, world frame: the whole pose (a resolved scenario has it), or empty and
  // start_settings says how to make it.
  std::optional<robots::Pose2D> start;
  StartSettings start_settings;

  robots::RobotConfig robot;
  robots::NoiseConfig noise;

  std::string model = "curiosity";
  std::map<std::string, double> model_params;
  cranium::TimeMs model_period_ms = 100;         // how often the core layer runs the model

  int workers = 1;                               // CRANIUM worker threads (0: the runner's thread)

  robots::LoopMode mode = robots::LoopMode::lockstep;
  double duration_s = 300.0;                     // simulated
  std::uint64_t seed = 1;
  cranium::TimeMs cycle_period_ms = 10;          // one CERA cycle every this much simulated time
  double realtime_factor = 1.0;                  // realtime mode: simulated seconds per wall second

  // The watchdog on CERA cycles: a cycle running longer than this (wall clock) ends the
  // episode as model_hung. 0: no watchdog.
  cranium::TimeMs watchdog_ms = 10000;

  VideoSettings video;
  TraceLevel trace = TraceLevel::standard;
  TraceFormat trace_format = TraceFormat::jsonl_zst;

  std::vector<ScriptedEvent> events;             // in file order (events at one time run so)
  std::vector<Expectation> expectations;

  // Where each setting came from, by parameter path (also element paths such as "start"):
  // "FILE:LINE" or a command-line flag. Settings left at their defaults have no entry.
  std::map<std::string, std::string> origins;
  std::string source;                            // the scenario file, for messages

  // "<origin of path>" (or the scenario file when the setting has no origin of its own).
  std::string where(std::string_view path) const;
};

const char* to_string(WorldFormat format);
const char* to_string(TraceLevel level);
const char* to_string(robots::LoopMode mode);
const char* to_string(EventAction action);
const char* to_string(ExpectationKind kind);

// Reads a scenario file; relative paths in it resolve against the file's folder. Checks syntax,
// value ranges, that the world file exists and that `models` knows the model's name. Throws
// ScenarioError ("FILE:LINE: ...").
Scenario load_scenario(const std::filesystem::path& file,
                       const cera::ModelRegistry& models = cera::ModelRegistry::builtin());
// The same from text; `source` names it in messages, `base_dir` resolves relative paths.
Scenario parse_scenario(std::string_view xml, const std::string& source, const std::filesystem::path& base_dir,
                        const cera::ModelRegistry& models = cera::ModelRegistry::builtin());

// Sets one parameter by its path from text, as if the file had said it; `origin` names the
// source in messages and in Scenario::origins (e.g. "--seed"); relative paths resolve against
// `base_dir`. Throws ScenarioError "<origin>: <path>: <what was expected>".
void set_parameter(Scenario& scenario, std::string_view path, std::string_view value, const std::string& origin,
                   const std::filesystem::path& base_dir = std::filesystem::current_path(),
                   const cera::ModelRegistry& models = cera::ModelRegistry::builtin());

// Every parameter path of the schema ("model.params.<name>" stands for the model's own).
std::vector<std::string> parameter_paths();

// The scenario as a file: every setting written out, defaults included, paths absolute, so the
// episode can be rerun from it alone (the resolved scenario.xml of an episode folder).
std::string to_xml(const Scenario& scenario);

// The built-in scenarios (the repository's scenarios/ folder) and the default one.
std::filesystem::path builtin_scenarios_dir();
std::filesystem::path default_scenario_path();

}  // namespace experiments
