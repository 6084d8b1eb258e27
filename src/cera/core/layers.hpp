#pragma once
// How the agent's workspaces are built and linked (private to src/cera).
#include <memory>

#include "cera/agent.hpp"

namespace cera::detail {

struct WorkspaceEnvironment {
  const cranium::AgentClock& clock;
  cranium::Executor& executor;
  cranium::Scheduling scheduling;
  cranium::TraceSink* trace;
  std::uint32_t trace_events;
};

constexpr std::uint16_t kPhysicalWorkspaceId = 1;
constexpr std::uint16_t kMissionWorkspaceId = 2;

// `footprint`: the robot's body (the mission layer's), for the reflex and the dispatcher.
std::unique_ptr<cranium::Workspace> build_physical_workspace(const PhysicalLayerConfig& config,
                                                             const RobotFootprint& footprint,
                                                             SensoryMotorServices& services,
                                                             const WorkspaceEnvironment& env,
                                                             MotorSink motor);

std::unique_ptr<cranium::Workspace> build_mission_workspace(const MissionLayerConfig& config,
                                                            const WorkspaceEnvironment& env);

// Complex percepts, body state and behavior status go up; simple behaviors come down.
void link_layers(cranium::Workspace& physical, cranium::Workspace& mission);

}  // namespace cera::detail
