#pragma once
// Running an episode: the world, the Pioneer 3DX and its physics loop, a CERA agent with the
// scenario's cognitive model, metrics against ground truth, and the episode folder:
//
//   scenario.xml   the resolved scenario (every default filled in; reruns the episode alone)
//   trace.jsonl.zst the workspaces' trace (and the core layer's and the episode's lines),
//                  or trace.jsonl (trace.format jsonl); trace.index.json beside it
//   coverage.csv   time_s,coverage: one row per simulated second, and one at the end
//   map.png        the robot's own map with its path (render module)
//   coverage.png   coverage against time (render module)
//   video.mp4      unless the scenario disables video (render module)
//   report.html    the episode report, when EpisodeOptions::write_report (report.hpp)
//   building.yaml, building.png   a generated world's floor plan (world.generate.*)
//   metrics.json   written last: its presence means the folder is complete (metrics.hpp)
//
// Each file is written under a temporary name and renamed when complete (output_files.hpp).
//
// Threads: the physics loop steps MuJoCo on its own thread and calls the step observer there
// (contact episodes, path length, video frames); CERA runs on the caller's thread, one cycle per
// frame (coverage samples, the robot's path and the video's overlay come from the agent's
// snapshot there); CRANIUM's worker pool runs the processors; the recorder renders on its own
// thread. In lockstep the episode is a pure function of the scenario: video on or off changes
// no metric and no trace line.
#include <atomic>
#include <filesystem>
#include <functional>

#include "cera/cognitive_model.hpp"
#include "experiments/metrics.hpp"
#include "experiments/scenario.hpp"
#include "robots/physics_loop.hpp"

namespace experiments {

enum class EpisodeStatus {
  completed,      // ran for its duration
  diverged,       // the physics went bad (NaN, MuJoCo instability warnings)
  physics_error,  // MuJoCo raised an error (or a scheduled event threw)
  model_error,    // the cognitive model or a specialized processor threw (message recorded)
  model_hung,     // a CERA cycle outran the watchdog (run.watchdog_ms); the process ends (below)
  interrupted,    // a stop was requested (SIGINT/SIGTERM in `cera run`); the data so far is kept
  failed_expectations,  // ran for its duration, but some of the scenario's expectations failed
  io_error,       // an output could not be written (a full disk, a file-size limit): it is missing,
                  // and the message names the first such file
};

const char* to_string(EpisodeStatus status);
// The process exit code of `cera run` for an episode that ended so: 0 completed,
// 4 failed_expectations, 3 otherwise (2 is bad input: a ScenarioError before the episode
// starts).
int exit_code(EpisodeStatus status);

struct EpisodeResult;

struct EpisodeOptions {
  std::filesystem::path out_dir;                    // created if missing
  const cera::ModelRegistry* models = &cera::ModelRegistry::builtin();
  // When it becomes true the episode stops at its next cycle (status interrupted). Read from
  // the CERA thread; a signal handler may set it.
  const std::atomic<bool>* stop = nullptr;
  // When it becomes true (a second stop signal) the clean-up after the loop is shortened: the
  // video is dropped instead of finished. metrics.json is written all the same.
  const std::atomic<bool>* hurry = nullptr;
  // Called with the result of a hung episode, on the watchdog's thread, just before the process
  // ends (run_episode does not return then): the program's last word on stderr.
  std::function<void(const EpisodeResult&)> on_hang = nullptr;
  // Called once the physics loop exists, before it runs: schedule events on it (fault
  // injection, scripted disturbances, tests).
  std::function<void(robots::PhysicsLoop&)> before_run = nullptr;
  // Called once on the CERA thread before the first cycle with a function that measures a map's
  // coverage as the metrics do, against the ground truth: cera.Env's reward. Never for a model
  // (models do not see ground truth).
  std::function<void(std::function<double(const cera::OccupancyGrid&)>)> coverage_probe = nullptr;
  // Write report.html (experiments/report.hpp) before metrics.json; a report that fails is a
  // warning in metrics.json, never the episode's failure. `cera run` does unless --no-report.
  bool write_report = false;
};

struct EpisodeResult {
  EpisodeStatus status = EpisodeStatus::completed;
  EpisodeMetrics metrics;                           // as written to metrics.json
  std::filesystem::path out_dir;
};

// What the scenario file alone cannot tell: loads the world, checks the start pose against
// its walls (or takes the world's default start), the cycle period against its timestep, the
// robot and noise settings, the workers against the mode, and builds the model once with its
// parameters (unknown ones are errors). Returns the scenario resolved (start pose filled in).
// Throws ScenarioError naming the file and line of the setting at fault.
Scenario resolve_scenario(const Scenario& scenario,
                          const cera::ModelRegistry& models = cera::ModelRegistry::builtin());

// Runs one episode and writes its folder. Throws ScenarioError for bad input (before anything is
// written) and OutputError if scenario.xml or metrics.json cannot be written (the first and the
// last file; any other output that cannot be written makes the episode's status io_error);
// every other way an episode can end is a status in the result and in metrics.json. The scenario's expectations are
// checked at the end (metrics.json lists each); a completed episode with one failing ends as
// failed_expectations.
//
// A hung cycle (the watchdog, Scenario::watchdog_ms) cannot be taken back from its thread: the
// watchdog writes the folder with what the episode had at the last finished cycle (status
// model_hung) and ends the process with exit_code(model_hung), from inside run_episode.
EpisodeResult run_episode(const Scenario& scenario, const EpisodeOptions& options);

// A model's name as a piece of a folder name: a built-in model's name as it is; a model named
// by its file (python:/x/wanderlust.py:Wanderlust) by the file's stem and its class
// (wanderlust.Wanderlust).
std::string model_label(const std::string& model);

// results/<scenario name>-<model label>-seed<N> under `base`.
std::filesystem::path default_out_dir(const Scenario& scenario,
                                      const std::filesystem::path& base = std::filesystem::current_path());

}  // namespace experiments
