#pragma once
// What the core-layer tests feed a cognitive model: items as the core layer receives them
// (explicit content, goal reports) and maps, built without any workspace.
#include <cstdint>
#include <memory>
#include <utility>

#include "cera/cognitive_model.hpp"
#include "cera/percepts.hpp"

namespace cera::test {

// An item of type T as it would reach the core layer, with its J-index at `referent` (in the
// odometry frame, as everything that reaches the core layer).
template <class T>
cranium::ItemView item(cranium::ItemId id, T payload, OdometryPoint referent = {0, 0}, cranium::TimeMs created_ms = 0) {
  auto content = std::make_shared<cranium::ContentItem>();
  content->id = id;
  content->type = cranium::type_of<T>();
  content->signal = cranium::type_of<T>()->signal;
  content->index = index_at(referent);
  content->index.set_time(created_ms);
  content->created_ms = created_ms;
  content->salience = 1.0;
  content->payload = std::make_shared<T>(std::move(payload));
  return {content, 1.0};
}

inline cranium::ItemView novelty(cranium::ItemId id, OdometryPoint target, double path_distance_m, int unknown_cells,
                                 cranium::TimeMs t = 0) {
  NoveltyPercept n;
  n.target = target;
  n.path_distance_m = path_distance_m;
  n.unknown_cells = unknown_cells;
  return item(id, n, target, t);
}

inline cranium::ItemView goal_report(cranium::ItemId id, OdometryPoint target, BehaviorOutcome outcome) {
  MissionStatus s;
  s.outcome = outcome;
  s.target = target;
  return item(id, s, target);
}

inline cranium::ItemView failed_goal(cranium::ItemId id, OdometryPoint target) {
  return goal_report(id, target, BehaviorOutcome::failed);
}

// A front-panel bump at `bearing` (robot frame) of a robot standing at `robot`, indexed as the
// link up from the physical layer indexes it: in the odometry frame.
inline cranium::ItemView bump(cranium::ItemId id, Pose2 robot, double bearing, cranium::TimeMs t) {
  BumperComplexPercept b;
  b.front = true;
  b.left_angle = bearing + 0.2;
  b.right_angle = bearing - 0.2;
  b.sensed_from = robot;
  return item(id, b, robot.to_odometry(RobotPoint(0.26 * unit(bearing))), t);
}

// A 10 x 10 m map (0.1 m cells, origin (-5, -5)): a corridor 1 m wide along y = 0 from
// x = -4 to x = 4, known free, walled on both sides; everything else unknown. Its two ends are
// the only frontiers.
inline std::shared_ptr<const MapPercept> corridor_map(Pose2 robot) {
  auto grid = std::make_shared<OccupancyGrid>(Vec2{-5, -5}, 100, 100, 0.1);
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 100; ++ix) {
      const Vec2 c = grid->center_of({ix, iy});
      if (std::abs(c.x()) > 4.0) continue;
      if (std::abs(c.y()) < 0.5) grid->add_evidence({ix, iy}, -3.0f);
      else if (std::abs(c.y()) < 0.7) grid->add_evidence({ix, iy}, 3.0f);
    }
  }
  auto map = std::make_shared<MapPercept>();
  map->grid = grid;
  map->robot = robot;
  map->known_free_m2 = grid->known_free_area_m2();
  return map;
}

inline CoreInput input_at(cranium::TimeMs now, Pose2 pose) {
  CoreInput in;
  in.now_ms = now;
  in.pose = pose;
  return in;
}

inline std::unique_ptr<CognitiveModel> make_model(const std::string& name, std::map<std::string, double> values = {},
                                                  std::uint64_t seed = 1) {
  ModelParams params(std::move(values));
  return ModelRegistry::builtin().create(name, params, cranium::Random(seed));
}

}  // namespace cera::test
