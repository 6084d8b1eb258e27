#pragma once
// An episode ready to start: the scenario resolved, its world loaded, its model built.
#include <memory>
#include <optional>

#include "cera/cognitive_model.hpp"
#include "episode_events.hpp"
#include "experiments/scenario.hpp"
#include "robots/building_generator.hpp"
#include "robots/world.hpp"

namespace experiments::detail {

struct EpisodeSetup {
  Scenario scenario;                              // resolved: start pose filled in
  robots::World world;
  // A generated world's plan (WorldFormat::generated), for the episode folder.
  std::optional<robots::BuildingPlan> building;
  int steps_per_cycle = 5;
  // The free space reachable from the start pose (0.1 m cells): coverage is measured over it.
  robots::GroundTruthGrid ground_truth;
  // The same at a quarter of the map's cell size, to judge the robot's map cell by cell.
  robots::GroundTruthGrid fine_ground_truth;
  std::unique_ptr<cera::CognitiveModel> model;    // built from the episode's seed
  // The model, when scripted events change its parameters (it is `model`): it traces them.
  ScriptedModel* scripted_model = nullptr;
};

// Throws ScenarioError for everything the file alone could not check (episode.hpp).
EpisodeSetup prepare_episode(const Scenario& scenario, const cera::ModelRegistry& models);

// The model part of prepare_episode alone (no world is loaded): the model exists and takes every
// parameter given it, by building it. Throws ScenarioError at the parameter's line.
void check_model(const Scenario& scenario, const cera::ModelRegistry& models);


}  // namespace experiments::detail
