#include "core/layers.hpp"

#include "cera/frames.hpp"

namespace cera {

cranium::WorkspaceParams PhysicalLayerConfig::default_workspace() {
  cranium::WorkspaceParams p;
  p.decay_rate_per_s = 0.5;  // physical percepts matter for a moment
  p.item_ttl_ms = 3000;
  p.capacity = 4000;
  p.winners_per_cycle = 3;
  return p;
}

cranium::WorkspaceParams MissionLayerConfig::default_workspace() {
  cranium::WorkspaceParams p;
  p.decay_rate_per_s = 0.2;
  p.item_ttl_ms = 5000;
  p.capacity = 4000;
  p.winners_per_cycle = 5;
  return p;
}

namespace detail {

using cranium::type_of;

std::unique_ptr<cranium::Workspace> build_physical_workspace(const PhysicalLayerConfig& config,
                                                             const RobotFootprint& footprint,
                                                             SensoryMotorServices& services,
                                                             const WorkspaceEnvironment& env,
                                                             MotorSink motor) {
  const std::span<const SonarTransducer> sonar = services.sonar.transducers();
  const std::vector<SonarTransducer> transducers(sonar.begin(), sonar.end());
  const std::span<const BumperPanel> bumper = services.bumper.panels();
  const std::vector<BumperPanel> panels(bumper.begin(), bumper.end());

  cranium::WorkspaceBuilder b("physical", env.clock, env.executor);
  b.set_id(kPhysicalWorkspaceId).set_params(config.workspace).set_scheduling(env.scheduling);
  b.set_trace(env.trace, env.trace_events);
  b.accept_external<RawSonarEcho>("sensory_motor_services")
      .accept_external<RawBumperContact>("sensory_motor_services")
      .accept_external<RawOdometry>("sensory_motor_services")
      .accept_external<SimpleBehavior>("mission");
  b.compete_over({type_of<BumperComplexPercept>(), type_of<ObstacleComplexPercept>(),
                  type_of<MismatchPercept>(), type_of<SimpleBehavior>()});

  b.add(std::make_unique<ProprioceptionModule>());
  b.add(std::make_unique<SonarPreprocessor>(transducers));
  b.add(std::make_unique<BumperPreprocessor>(panels));
  b.add(std::make_unique<BumperAggregator>(panels, config.bumper_aggregator));
  b.add(std::make_unique<SonarScanAggregator>(static_cast<int>(transducers.size())));
  b.add(std::make_unique<ObstacleAggregator>(config.obstacle_aggregator));
  for (std::size_t i = 0; i < transducers.size(); ++i)
    b.add(std::make_unique<SonarPredictor>(transducers[i], static_cast<int>(i), config.sonar_predictor));
  b.add(std::make_unique<BumpReflex>(config.bump_reflex));
  AvoidanceReflexConfig avoidance = config.avoidance;
  avoidance.footprint = footprint;  // one body for both layers
  b.add(std::make_unique<AvoidanceReflex>(avoidance));
  b.add(std::make_unique<ActionPlanner>(config.planner));
  b.add(std::make_unique<ActionPreprocessor>());
  ActionDispatcherConfig dispatcher = config.dispatcher;
  dispatcher.footprint = footprint;
  b.add(std::make_unique<ActionDispatcher>(dispatcher, services.motor.limits(), std::move(motor)));
  return b.build();
}

std::unique_ptr<cranium::Workspace> build_mission_workspace(const MissionLayerConfig& config,
                                                            const WorkspaceEnvironment& env) {
  cranium::WorkspaceBuilder b("mission", env.clock, env.executor);
  b.set_id(kMissionWorkspaceId).set_params(config.workspace).set_scheduling(env.scheduling);
  b.set_trace(env.trace, env.trace_events);
  b.accept_external<SonarScanPercept>("physical")
      .accept_external<ObstacleComplexPercept>("physical")
      .accept_external<BumperComplexPercept>("physical")
      .accept_external<MismatchPercept>("physical")
      .accept_external<BodyState>("physical")
      .accept_external<BehaviorStatus>("physical");
  // Mission and complex percepts compete to become explicit content for the core layer.
  b.compete_over({type_of<NoveltyPercept>(), type_of<WallPercept>(), type_of<CorridorPercept>(),
                  type_of<NearestObstacle>(), type_of<PossibleImpact>(), type_of<MismatchPercept>(),
                  type_of<BumperComplexPercept>(), type_of<ObstacleComplexPercept>(),
                  type_of<MissionBehavior>()});

  b.add(std::make_unique<NearestObstacleDetector>(config.footprint));
  b.add(std::make_unique<PossibleImpactDetector>(config.footprint, config.possible_impact));
  OccupancyMapperConfig mapper = config.mapper;
  mapper.footprint = config.footprint;  // one footprint for the whole layer
  b.add(std::make_unique<OccupancyMapper>(mapper));
  b.add(std::make_unique<WallCorridorDetector>(config.walls));
  b.add(std::make_unique<NoveltyDetector>(config.novelty));
  b.add(std::make_unique<ExplorationBehaviorGenerator>(config.exploration));
  b.add(std::make_unique<MissionBehaviorDecomposer>(config.decomposer));
  return b.build();
}

void link_layers(cranium::Workspace& physical, cranium::Workspace& mission) {
  // Each workspace indexes content in its own frame (geometry.hpp): the links re-index.
  physical.link(mission,
                {type_of<SonarScanPercept>(), type_of<ObstacleComplexPercept>(), type_of<BumperComplexPercept>(),
                 type_of<MismatchPercept>(), type_of<BodyState>(), type_of<BehaviorStatus>()},
                cranium::LinkPolicy::every_item, [](const cranium::ContentItem& item) { return odometry_index(item); });
  mission.link(physical, {type_of<SimpleBehavior>()}, cranium::LinkPolicy::every_item,
               [](const cranium::ContentItem& item) { return robot_index(item); });
}

}  // namespace detail
}  // namespace cera
