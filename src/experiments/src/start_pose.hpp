#pragma once
// The start pose of an episode: given in the scenario, completed from the world's default
// start, or drawn at random from the free space reachable from there (start.random).
#include "cranium/random.hpp"
#include "experiments/scenario.hpp"
#include "robots/world.hpp"

namespace experiments::detail {

// Whether the scenario places the robot (a whole pose, or x or y); otherwise it starts where
// the world's own start is (theta alone turns it there), which is judged with the world.
bool start_position_given(const Scenario& s);

// The pose `s` asks for in `world`; throws ScenarioError naming the start element's line when
// it cannot be had (inside a wall, no free cell with the clearance asked for).
robots::Pose2D resolve_start(const Scenario& s, const robots::World& world);

// A pose drawn uniformly from the cells of the ground truth reachable from `base` whose centre
// is at least clearance_m from every wall, with a uniform heading; nothing when no cell has it.
std::optional<robots::Pose2D> draw_start_pose(const robots::GroundTruthGrid& reachable_from_base, double clearance_m,
                                              cranium::Random& random);

}  // namespace experiments::detail
