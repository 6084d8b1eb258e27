#pragma once
// A CERA agent: the four layers on two CRANIUM workspaces and a core layer, over the
// sensory-motor services. Runs one cycle at a time, driven by the caller's clock:
//
//   1. sensory-motor services -> raw data posted into the physical workspace
//   2. physical workspace cycle (reflexes close here: loop a)
//   3. mission workspace cycle (mission behaviors: loop b)
//   4. every core period: the cognitive model reads the explicit content and answers with
//      context and parameter commands (loop c), applied at the next cycle
//   5. the action dispatcher's motor command -> motor service
//
// Links: physical -> mission (every complex percept, body state, behavior status);
// mission -> physical (simple behaviors). Reflexes (bump and avoidance) close in the physical
// layer on its own percepts.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cera/cognitive_model.hpp"
#include "cera/mission_layer.hpp"
#include "cera/physical_layer.hpp"
#include "cera/sensory_motor_services.hpp"
#include "cranium/trace.hpp"
#include "cranium/workspace.hpp"

namespace cera {

struct PhysicalLayerConfig {
  cranium::WorkspaceParams workspace = default_workspace();
  BumperAggregatorConfig bumper_aggregator;
  ObstacleAggregatorConfig obstacle_aggregator;
  SonarPredictorConfig sonar_predictor;
  BumpReflexConfig bump_reflex;
  AvoidanceReflexConfig avoidance;
  ActionPlannerConfig planner;
  ActionDispatcherConfig dispatcher;
  static cranium::WorkspaceParams default_workspace();
};

struct MissionLayerConfig {
  cranium::WorkspaceParams workspace = default_workspace();
  RobotFootprint footprint;          // the robot's body, for both layers
  PossibleImpactConfig possible_impact;
  OccupancyMapperConfig mapper;
  WallCorridorConfig walls;
  NoveltyDetectorConfig novelty;
  ExplorationConfig exploration;
  DecomposerConfig decomposer;
  static cranium::WorkspaceParams default_workspace();
};

struct CoreLayerConfig {
  cranium::TimeMs period_ms = 100;   // how often the cognitive model runs
};

struct CeraConfig {
  PhysicalLayerConfig physical;
  MissionLayerConfig mission;
  CoreLayerConfig core;
  // rounds: deterministic (lockstep); free_running: processors run as input arrives.
  cranium::Scheduling scheduling = cranium::Scheduling::rounds;
  int workers = 1;                   // CRANIUM worker threads (0: the caller's thread only)
  std::uint32_t trace_events = cranium::kTraceAll & ~cranium::kTraceActivation;
};

// What the agent shows of itself (for video overlays, metrics and tests). Never ground truth.
struct AgentSnapshot {
  cranium::TimeMs time_ms = 0;
  Pose2 pose;                                    // odometry frame
  std::shared_ptr<const OccupancyGrid> map;
  std::optional<Attention> attention;
  std::vector<OdometryPoint> novelty_targets;
  std::optional<OdometryPoint> behavior_target;  // the current mission behavior's target
  std::string current_behavior;                  // e.g. "go_to (mission)", "evade_bump (reflex)"
  std::vector<std::string> winners;              // the last explicit content, as type names
  std::vector<std::pair<std::string, double>> model_state;
};

struct AgentCounts {
  cranium::WorkspaceStats physical;
  cranium::WorkspaceStats mission;
  std::uint64_t core_cycles = 0;
  std::uint64_t context_commands = 0;
  std::uint64_t parameter_commands = 0;
  std::uint64_t motor_commands = 0;
  std::uint64_t evasive_behaviors = 0;
  std::uint64_t mismatch_percepts = 0;
  std::uint64_t novelty_percepts = 0;
  std::uint64_t stale_actions = 0;
};

class CeraAgent {
 public:
  // The services and the trace sink (may be null) must outlive the agent.
  CeraAgent(SensoryMotorServices services, CeraConfig config, std::unique_ptr<CognitiveModel> model,
            cranium::TraceSink* trace);
  ~CeraAgent();
  CeraAgent(const CeraAgent&) = delete;
  CeraAgent& operator=(const CeraAgent&) = delete;

  // One cycle at agent age `now_ms` (non-decreasing). Exceptions from processors or the model
  // propagate (the episode runner turns them into an episode status).
  void cycle(cranium::TimeMs now_ms);

  AgentSnapshot snapshot() const;
  AgentCounts counts() const;

  // For tests and tools: the two workspaces.
  cranium::Workspace& physical_workspace();
  cranium::Workspace& mission_workspace();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cera
