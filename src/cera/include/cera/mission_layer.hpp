#pragma once
// The CERA mission-specific layer's processors (paper 2.1, 3.1) for the autonomous
// exploration mission. They read the complex percepts sent up from the physical layer and make
// mission percepts (obstacles, walls, corridors, the map, novelty) and mission behaviors, which
// they decompose into simple behaviors sent down to the physical layer.
#include <memory>
#include <optional>
#include <vector>

#include "cera/actions.hpp"
#include "cera/behaviors.hpp"
#include "cera/body.hpp"
#include "cera/mission_percepts.hpp"
#include "cera/occupancy_grid.hpp"
#include "cera/percepts.hpp"
#include "cranium/processor.hpp"

namespace cera {

// --- local obstacle monitoring: mission percepts of nearby obstacles -------------------
class NearestObstacleDetector final : public cranium::SpecializedProcessor {
 public:
  explicit NearestObstacleDetector(RobotFootprint footprint = {});
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  RobotFootprint footprint_;
};

struct PossibleImpactConfig {
  double horizon_s = 1.5;    // report impacts expected within this time
};

// Reads sonar complex percepts and the current motion and behavior, and estimates whether
// and when the robot would hit something if it went on as it is.
class PossibleImpactDetector final : public cranium::SpecializedProcessor {
 public:
  explicit PossibleImpactDetector(RobotFootprint footprint = {}, PossibleImpactConfig config = {});
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  RobotFootprint footprint_;
  PossibleImpactConfig config_;
};

// --- the map ---------------------------------------------------------------------------
struct OccupancyMapperConfig {
  RobotFootprint footprint;         // cells under the robot's body are free
  double size_m = 40.0;             // square map centred on the start pose
  double resolution_m = 0.1;
  double free_log_odds = -0.4;      // evidence per reading inside the cone, before the range
  double occupied_log_odds = 0.85;  // evidence on the range arc
  double arc_thickness_m = 0.15;
  double free_probability = 0.35;   // below: known free
  double occupied_probability = 0.65;
  float clamp = 6.0f;
  double max_mapping_range_m = 4.0; // readings farther than this add free space only up to it
  // A reading without an echo (or at the sonar's maximum range) is ambiguous: open space, a
  // surface that reflected the sound away (specular loss), an absorbing surface or a dead
  // transducer. It clears free space only this far along the cone (0: not at all).
  double no_echo_free_range_m = 0.0;
  cranium::TimeMs publish_period_ms = 500;
  // The snapshot covers the cells with evidence and this much unknown space around them (not
  // the whole map): the searches over it cost what the explored area costs.
  // 30 m: the whole map in practice. At 3 m (five times fewer cells to search) the episodes
  // take other ways and the curiosity model stalled in the office (0.488 coverage at 300 s
  // against 0.872): kept off until the stall is understood (issue 4 note).
  double snapshot_margin_m = 30.0;
};

// Moravec-Elfes sonar occupancy grid in the odometry frame; bumper contacts mark occupied
// cells too. Publishes a MapPercept snapshot every publish_period_ms: the part of the map
// with evidence, plus snapshot_margin_m of unknown space around it.
class OccupancyMapper final : public cranium::SpecializedProcessor {
 public:
  explicit OccupancyMapper(OccupancyMapperConfig config = {});
  ~OccupancyMapper() override;
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  struct State;
  OccupancyMapperConfig config_;
  std::unique_ptr<State> state_;
};

struct WallCorridorConfig {
  cranium::TimeMs memory_ms = 3000;  // echo points kept for line fitting
  int min_support = 6;
  double min_length_m = 0.8;
  double inlier_distance_m = 0.06;
  double max_corridor_width_m = 3.0;
  double parallel_tolerance_deg = 12.0;
  // Echoes are gathered from every scan, but lines are refitted at most this often: walls do not
  // move, and refitting 3 s of echoes on each of 25 scans a second was an eighth of an episode.
  cranium::TimeMs fit_period_ms = 200;
};

class WallCorridorDetector final : public cranium::SpecializedProcessor {
 public:
  explicit WallCorridorDetector(WallCorridorConfig config = {});
  ~WallCorridorDetector() override;
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  struct State;
  WallCorridorConfig config_;
  std::unique_ptr<State> state_;
};

struct NoveltyDetectorConfig {
  int directions = 16;              // straight scans every 22.5 degrees (figure 10)
  double scan_range_m = 6.0;
  std::size_t min_frontier_cells = 4;
  double robot_radius_m = 0.3;      // for path distances
  int max_percepts = 12;
};

// Scans the map for unexplored directions: straight rays through known-free cells that reach
// unknown ones, and frontier regions reachable along the map. Each becomes a novelty percept
// whose primary j-referent points at it.
class NoveltyDetector final : public cranium::SpecializedProcessor {
 public:
  explicit NoveltyDetector(NoveltyDetectorConfig config = {});
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  NoveltyDetectorConfig config_;
};

// --- mission behaviors -----------------------------------------------------------------
struct ExplorationConfig {
  double retarget_distance_m = 1.0;  // a new focus of attention this far from the current target
                                     // replaces the current mission behavior
  cranium::TimeMs min_behavior_ms = 1500;  // ... but not sooner than this after the last one
};

// The mission goal "explore": keeps one explore_towards mission behavior alive. Its target is
// the focus of attention (the contextual J-index in force) when the core layer has set one, and
// otherwise the most active novelty percept (the null model's case: no modulation).
class ExplorationBehaviorGenerator final : public cranium::SpecializedProcessor {
 public:
  explicit ExplorationBehaviorGenerator(ExplorationConfig config = {});
  ~ExplorationBehaviorGenerator() override;
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  struct State;
  ExplorationConfig config_;
  std::unique_ptr<State> state_;
};

struct DecomposerConfig {
  double robot_radius_m = 0.28;      // obstacle inflation for planning
  double waypoint_spacing_m = 0.8;
  double goal_tolerance_m = 0.4;
  cranium::TimeMs stall_ms = 8000;   // no progress for this long: the mission behavior failed
  double speed = 0.45;
};

// Decomposes the active mission behavior into go_to simple behaviors along an A* path on the
// map, one waypoint at a time, replanning when the map or a reflex changes the situation;
// reports goal accomplishment (MissionStatus).
class MissionBehaviorDecomposer final : public cranium::SpecializedProcessor {
 public:
  explicit MissionBehaviorDecomposer(DecomposerConfig config = {});
  ~MissionBehaviorDecomposer() override;
  cranium::Ports ports() const override;
  void process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) override;

 private:
  struct State;
  DecomposerConfig config_;
  std::unique_ptr<State> state_;
};

}  // namespace cera
