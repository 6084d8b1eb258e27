// The novelty detector: scans each map mission percept for unexplored space (figure 10).
// Two kinds of novelty: straight scans from the robot through known-free cells that run into
// unknown space (a direction to look in, even where the map does not yet show a way), and
// frontier regions that the robot can reach along traversable cells. Either must open onto at
// least min_frontier_cells unknown cells: a lone unknown cell against a wall is no opening.
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include "cera/mission_layer.hpp"
#include "mission/grid_walk.hpp"
#include "mission/inputs.hpp"
#include "mission/robot_on_map.hpp"

namespace cera {

namespace {

// Salience encodes how worth visiting a novelty is, so that "the most active" means something
// to the competition and to the null model: nearer (by path) and larger is better.
constexpr double kProximityScaleM = 3.0;     // proximity halves at this path distance
constexpr int kLargeRegionCells = 100;       // unknown cells behind a novelty that count as "large"
// The unknown region behind a frontier is measured up to this many cells (bounded work).
constexpr int kRegionBudgetCells = 200;
constexpr double kMinSalience = 0.5;         // novelty always starts well above neutral
// Novelty nearer the robot than this is no place to go: the decomposer counts a target within
// its goal tolerance (0.4 m) as reached at once. (The front-only sonar ring leaves unknown
// space just behind the robot, which would otherwise be "found" on every map.)
constexpr double kMinTargetDistanceM = 0.5;

void check_config(const NoveltyDetectorConfig& c) {
  const auto fail = [](const std::string& what) { throw std::invalid_argument("NoveltyDetectorConfig: " + what); };
  if (c.directions < 0) fail("directions must not be negative, got " + std::to_string(c.directions));
  if (!(std::isfinite(c.scan_range_m) && c.scan_range_m > 0.0)) fail("scan_range_m must be positive");
  if (!(std::isfinite(c.robot_radius_m) && c.robot_radius_m >= 0.0)) fail("robot_radius_m must not be negative");
  if (c.max_percepts < 0) fail("max_percepts must not be negative, got " + std::to_string(c.max_percepts));
}

struct NoveltyCandidate {
  NoveltyPercept percept;
  bool frontier = false;
  double value = 0.0;
};

double value_of(double path_distance_m, int unknown_cells) {
  const double proximity = 1.0 / (1.0 + path_distance_m / kProximityScaleM);
  const double size = std::min(1.0, static_cast<double>(unknown_cells) / kLargeRegionCells);
  return proximity * (0.5 + 0.5 * size);
}

// The path distance to `target`: its own, else through the reachable cell nearest it plus the
// straight gap from there. A scan may end where the robot cannot stand (by a wall, or past a
// doorway the map still shows too narrow); heading as near as it can is how it finds out.
struct Approach {
  GridCell via;     // the reachable cell the way ends on (the target itself when reachable)
  double distance;  // path to `via`, plus the straight gap from there
};
std::optional<Approach> approach(const OccupancyGrid& grid, const mission::Reach& reach, GridCell target) {
  const double own = reach.distance_to(target);
  if (std::isfinite(own)) return Approach{target, own};
  const std::optional<GridCell> near = mission::nearest_reachable(grid, reach.distances, grid.center_of(target));
  if (!near) return std::nullopt;
  return Approach{*near, reach.distance_to(*near) + (grid.center_of(*near) - grid.center_of(target)).norm()};
}
double reach_distance(const OccupancyGrid& grid, const mission::Reach& reach, GridCell target) {
  const std::optional<Approach> a = approach(grid, reach, target);
  return a ? a->distance : kInf;
}

// The open unknown region behind a frontier (open_unknown_cells), up to kRegionBudgetCells.
int unknown_region(const OccupancyGrid& grid, const Frontier& f, std::vector<std::uint8_t>& marks) {
  return static_cast<int>(open_unknown_cells(grid, f.cells, kRegionBudgetCells, marks));
}

bool far_enough(const OccupancyGrid& grid, GridCell c, const Vec2& robot) {
  return (grid.center_of(c) - robot).norm() >= kMinTargetDistanceM;
}

// A straight scan from the robot: the last known-free cell before the first unknown one, if
// the scan meets unknown space before an obstacle within range (and far enough to go to).
std::optional<NoveltyCandidate> scan_direction(const OccupancyGrid& grid, const mission::Reach& reach, const Vec2& robot,
                                        double angle, const NoveltyDetectorConfig& config) {
  std::optional<GridCell> last_free;
  std::optional<GridCell> first_unknown;
  int unknown = 0;
  mission::walk_cells(grid, robot, robot + config.scan_range_m * unit(angle), [&](GridCell c) {
    if (first_unknown) {  // counting the unexplored stretch behind the novelty
      if (!grid.is_unknown(c)) return false;
      ++unknown;
      return true;
    }
    if (grid.is_occupied(c)) return false;
    if (grid.is_free(c)) {
      last_free = c;
      return true;
    }
    if (!last_free) return false;  // unknown under the robot: nothing to scan from
    first_unknown = c;
    unknown = 1;
    return true;
  });
  // A single unknown cell against a wall is no opening.
  if (!first_unknown || unknown < static_cast<int>(std::max<std::size_t>(config.min_frontier_cells, 1)) ||
      !far_enough(grid, *last_free, robot)) {
    return std::nullopt;
  }
  const double path = reach_distance(grid, reach, *last_free);
  if (!std::isfinite(path)) return std::nullopt;
  NoveltyCandidate c;
  c.percept.target = OdometryPoint(grid.center_of(*last_free));  // the map is in the odometry frame
  c.percept.path_distance_m = path;
  c.percept.unknown_cells = unknown;
  return c;
}

// The open unknown region behind each frontier, measured once per map when first asked for:
// the passes below may each weigh the same frontier.
class Regions {
 public:
  Regions(const OccupancyGrid& grid, const std::vector<Frontier>& frontiers)
      : grid_(grid), frontiers_(frontiers), cells_(frontiers.size(), -1), marks_(grid.raw().size(), 0) {}
  int of(std::size_t i) {
    if (cells_[i] < 0) cells_[i] = unknown_region(grid_, frontiers_[i], marks_);
    return cells_[i];
  }

 private:
  const OccupancyGrid& grid_;
  const std::vector<Frontier>& frontiers_;
  std::vector<int> cells_;  // -1: not measured yet
  std::vector<std::uint8_t> marks_;
};

// A frontier as a novelty going to `at`, `path` metres away, if enough open unknown space lies
// behind it (`unknown` cells).
std::optional<NoveltyCandidate> frontier_candidate(const OccupancyGrid& grid, GridCell at, double path, int unknown,
                                                   std::size_t min_cells) {
  if (unknown < static_cast<int>(std::max<std::size_t>(min_cells, 1))) return std::nullopt;
  NoveltyCandidate c;
  c.frontier = true;
  c.percept.target = OdometryPoint(grid.center_of(at));
  c.percept.path_distance_m = path;
  c.percept.unknown_cells = unknown;
  return c;
}

// A frontier region reached at its cell nearest the robot (by path), among those far enough,
// if enough open unknown space lies behind it.
std::optional<NoveltyCandidate> reach_frontier(const OccupancyGrid& grid, const mission::Reach& reach,
                                               const std::vector<Frontier>& frontiers, std::size_t i, const Vec2& robot,
                                               std::size_t min_cells, Regions& regions) {
  const Frontier& f = frontiers[i];
  std::optional<GridCell> nearest;
  double nearest_d = kInf;
  for (GridCell c : f.cells) {  // row-major: ties go to the first
    const double d = reach.distance_to(c);
    if (d < nearest_d && far_enough(grid, c, robot)) {
      nearest_d = d;
      nearest = c;
    }
  }
  if (!nearest) return std::nullopt;
  return frontier_candidate(grid, *nearest, nearest_d, regions.of(i), min_cells);
}

// An unreachable frontier, from the reachable cell nearest to it: its cell nearest the robot
// (straight line) among those far enough, by its approach.
std::optional<NoveltyCandidate> approach_frontier(const OccupancyGrid& grid, const mission::Reach& reach,
                                                  const std::vector<Frontier>& frontiers, std::size_t i, const Vec2& robot,
                                                  std::size_t min_cells, Regions& regions) {
  const Frontier& f = frontiers[i];
  std::optional<GridCell> nearest;
  double nearest_d2 = kInf;
  for (GridCell c : f.cells) {  // row-major: ties go to the first
    const double d2 = (grid.center_of(c) - robot).squaredNorm();
    if (d2 < nearest_d2 && far_enough(grid, c, robot)) {
      nearest_d2 = d2;
      nearest = c;
    }
  }
  if (!nearest) return std::nullopt;
  // Where the way ends must itself be somewhere to go, not where the robot stands.
  const std::optional<Approach> a = approach(grid, reach, *nearest);
  if (!a || !far_enough(grid, a->via, robot)) return std::nullopt;
  return frontier_candidate(grid, *nearest, a->distance, regions.of(i), min_cells);
}

// A frontier smaller than min_frontier_cells, or with no open unknown space behind it, as a
// novelty, from as near as the robot can get (its approach): the last resort, when the map
// shows no other opening. Sonar cones smear a
// doorway's jambs across it, and a corridor's mouth seen from afar, until the opening shows as
// a cell or two of frontier against a wall of false obstacles, with no open unknown space
// behind it; only readings from near by open it again.
std::optional<NoveltyCandidate> small_frontier(const OccupancyGrid& grid, const mission::Reach& reach, const Frontier& f,
                                        const Vec2& robot) {
  std::optional<NoveltyCandidate> best;
  for (GridCell c : f.cells) {  // row-major: ties go to the first
    const std::optional<Approach> a = approach(grid, reach, c);
    if (!a || !far_enough(grid, c, robot) || !far_enough(grid, a->via, robot)) continue;
    if (best && a->distance >= best->percept.path_distance_m) continue;
    NoveltyCandidate n;
    n.frontier = true;
    n.percept.target = OdometryPoint(grid.center_of(c));
    n.percept.path_distance_m = a->distance;
    n.percept.unknown_cells = static_cast<int>(f.cells.size());
    best = n;
  }
  return best;
}

}  // namespace

NoveltyDetector::NoveltyDetector(NoveltyDetectorConfig config)
    : SpecializedProcessor("novelty_detector"), config_(config) {
  check_config(config_);
}

cranium::Ports NoveltyDetector::ports() const {
  return {{cranium::type_of<MapPercept>()}, {}, {cranium::type_of<NoveltyPercept>()}};
}

void NoveltyDetector::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
  // Only the newest map matters; older snapshots are superseded.
  const std::optional<cranium::ItemView> item = mission::newest_input<MapPercept>(inputs);
  if (!item) return;
  const MapPercept& map = (*item)->as<MapPercept>();
  if (!map.grid) return;
  const OccupancyGrid& grid = *map.grid;
  const Vec2 robot = map.robot.position();
  const mission::Reach reach = mission::reach_from(grid, robot, config_.robot_radius_m);
  if (!reach.start) return;  // off the map or boxed in: nothing is reachable

  std::vector<NoveltyCandidate> candidates;
  for (int k = 0; k < config_.directions; ++k) {
    const double angle = wrap_angle(2.0 * kPi * k / config_.directions);
    if (std::optional<NoveltyCandidate> c = scan_direction(grid, reach, robot, angle, config_)) candidates.push_back(*c);
  }
  // Every frontier, of any size, once: the groups are the same whatever the minimum size.
  const std::vector<Frontier> all_frontiers = find_frontiers(grid, 1);
  Regions regions(grid, all_frontiers);
  const std::size_t min_cells = std::max<std::size_t>(config_.min_frontier_cells, 1);
  std::vector<std::size_t> frontiers;  // indices into all_frontiers of those at least min_cells large
  for (std::size_t i = 0; i < all_frontiers.size(); ++i) {
    if (all_frontiers[i].cells.size() >= min_cells) frontiers.push_back(i);
  }
  for (std::size_t i : frontiers) {
    if (std::optional<NoveltyCandidate> c = reach_frontier(grid, reach, all_frontiers, i, robot, config_.min_frontier_cells, regions)) {
      candidates.push_back(*c);
    }
  }
  // Nothing novel within reach: the map may show a doorway narrower than it is (sonar cones
  // smear its jambs). Then the frontiers beyond count from as near as the robot can get, as
  // scans do; driving there gives closer readings of the doorway. Without this the mission
  // layer would stand still for the rest of the episode.
  if (candidates.empty()) {
    for (std::size_t i : frontiers) {
      if (std::optional<NoveltyCandidate> c = approach_frontier(grid, reach, all_frontiers, i, robot, config_.min_frontier_cells, regions)) {
        candidates.push_back(*c);
      }
    }
  }
  // Still nothing: the opening may be a cell or two of frontier, or a frontier with no open
  // unknown space behind it (small_frontier). Without this
  // the robot parks for good in a room whose door the map has shut.
  if (candidates.empty()) {
    for (std::size_t i = 0; i < all_frontiers.size(); ++i) {
      const Frontier& f = all_frontiers[i];
      // a frontier with open unknown space behind it was weighed above (its region measured there, if it was)
      if (f.cells.size() >= min_cells && regions.of(i) >= static_cast<int>(min_cells)) continue;
      if (std::optional<NoveltyCandidate> c = small_frontier(grid, reach, f, robot)) candidates.push_back(*c);
    }
  }
  for (NoveltyCandidate& c : candidates) {
    c.percept.robot = OdometryPoint(robot);
    c.percept.bearing = std::atan2(c.percept.target.y() - robot.y(), c.percept.target.x() - robot.x());
    c.value = value_of(c.percept.path_distance_m, c.percept.unknown_cells);
  }

  // Keep the most valuable; post in a fixed order: counter-clockwise from the robot's heading.
  const auto tie = [](const NoveltyCandidate& c) {
    return std::tuple{c.percept.path_distance_m, !c.frontier, c.percept.target.x(), c.percept.target.y()};
  };
  std::sort(candidates.begin(), candidates.end(), [&](const NoveltyCandidate& a, const NoveltyCandidate& b) {
    return a.value != b.value ? a.value > b.value : tie(a) < tie(b);
  });
  // The same place found twice (a scan ending on a frontier) is posted once, at its best.
  std::vector<NoveltyCandidate> kept;
  for (const NoveltyCandidate& c : candidates) {
    if (kept.size() == static_cast<std::size_t>(config_.max_percepts)) break;
    const bool seen = std::any_of(kept.begin(), kept.end(), [&](const NoveltyCandidate& k) {
      return (k.percept.target - c.percept.target).norm() < 1.5 * grid.resolution();
    });
    if (!seen) kept.push_back(c);
  }
  candidates = std::move(kept);
  const auto ccw_from_heading = [&](const NoveltyCandidate& c) {
    double a = wrap_angle(c.percept.bearing - map.robot.theta);
    return a < 0.0 ? a + 2.0 * kPi : a;
  };
  std::sort(candidates.begin(), candidates.end(), [&](const NoveltyCandidate& a, const NoveltyCandidate& b) {
    const double ka = ccw_from_heading(a), kb = ccw_from_heading(b);
    return ka != kb ? ka < kb : tie(a) < tie(b);
  });

  for (const NoveltyCandidate& c : candidates) {
    cranium::PostOptions options;
    options.index = index_at(c.percept.target);
    options.index.set_time(ctx.now());
    options.provenance = {(*item)->id};
    options.salience = kMinSalience + (1.0 - kMinSalience) * c.value;
    ctx.post(c.percept, std::move(options));
  }
}

}  // namespace cera
