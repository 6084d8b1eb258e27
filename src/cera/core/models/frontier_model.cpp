// frontier: not a machine-consciousness model at all, but the classical baseline the models are
// compared against (Yamauchi 1997): go to a reachable frontier between known-free and unknown
// space, re-planning as the map changes. Of the frontiers with open unknown space behind them,
// the one that shows the most of it per metre driven (information gain over path cost, as
// Gonzalez-Banos and Latombe 2002 and Burgard et al. 2005 weigh it): the unknown area within
// the sensor's range of the frontier, over the path to it plus that range (what the robot drives
// to see it). On a sonar map the nearest frontier is often a sliver along a wall, which shows
// nothing new. Without such a frontier, the nearest. Blacklist frontiers that turn out unreachable,
// and those the robot went to that stayed frontiers (the front-only sonar ring cannot see them
// from there). A blacklisted place is forgotten when the map around it changes or after
// blacklist_s. It reads the map mission percept and points attention at the chosen frontier;
// the mission layer drives there.
//
// It looks at the chosen frontier from view_clearance_m (1 m) off the walls where it can
// (stand_point()), not from the frontier's nearest reachable cell: that cell is beside the wall
// when the frontier runs along one, and 0.3 m off a wall the sonar's 30 deg cones meet it ~1.2 m
// ahead, so the robot mapped a wall a metre a target and walked the cave's outer wall that way.
//
// Sonar cones smear a doorway's jambs across it: seen from a few metres, a 1.5 m doorway reads
// as a wall with a gap of a cell or two, or a gap too narrow for the robot. So when no frontier
// of min_frontier_cells is reachable, any frontier counts (the gap's few cells), and when none
// is reachable at all, the model goes as near as the map lets it to the nearest one: closer
// readings of the doorway are what open it in the map. Without this the robot parks for good
// in a room whose door the map has shut while the building is still unexplored.
//
// A way that fails with the robot still where it chose the target is the robot's failure to
// start, not the target's: the model yields to the mission layer until the robot has moved
// (yielding()).
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iterator>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "cera/cognitive_model.hpp"
#include "cera/occupancy_grid.hpp"

namespace cera::frontier_model {
namespace {

class FrontierModel final : public CognitiveModel {
 public:
  explicit FrontierModel(ModelContext& ctx)
      : min_cells_(static_cast<std::size_t>(ctx.params.get("min_frontier_cells", 4))),
        robot_radius_(ctx.params.get("robot_radius_m", 0.28)),
        reached_m_(ctx.params.get("reached_m", 0.6)),
        blacklist_radius_(ctx.params.get("blacklist_radius_m", 1.0)),
        replan_ms_(cranium::AgentClock::from_seconds(ctx.params.get("replan_period_s", 1.0))),
        min_distance_(ctx.params.get("min_distance_m", 1.0)),
        blacklist_ms_(cranium::AgentClock::from_seconds(ctx.params.get("blacklist_s", 60.0))),
        forget_cells_(static_cast<int>(ctx.params.get("forget_changed_cells", 30))),
        approach_m_(ctx.params.get("approach_m", 1.5)),
        sensor_range_m_(ctx.params.get("sensor_range_m", 4.0)),
        view_clearance_m_(ctx.params.get("view_clearance_m", 1.0)),
        stand_off_m_(ctx.params.get("stand_off_m", 1.0)) {
    if (robot_radius_ < 0 || reached_m_ <= 0 || replan_ms_ <= 0 || min_distance_ < 0 || blacklist_ms_ <= 0 ||
        forget_cells_ < 1 || approach_m_ < 0 || !(sensor_range_m_ > 0) || !(view_clearance_m_ >= 0) ||
        !(stand_off_m_ >= 0))
      throw std::invalid_argument(
          "frontier model: need robot_radius_m >= 0, reached_m > 0, replan_period_s > 0, min_distance_m >= 0, "
          "blacklist_s > 0, forget_changed_cells >= 1, approach_m >= 0, sensor_range_m > 0, "
          "view_clearance_m >= 0, stand_off_m >= 0");
  }

  CoreCommands step(const CoreInput& in) override {
    learn_from_goal_reports(in);
    CoreCommands out;
    if (!in.map || !in.map->grid) return out;
    if (yielding(in)) return out;
    const bool reached = target_ && (in.pose.position() - *target_).norm() < reached_m_;
    if (target_ && !reached && in.now_ms < next_plan_ms_) return out;
    next_plan_ms_ = in.now_ms + replan_ms_;

    const OccupancyGrid& grid = *in.map->grid;
    forget(grid, in.now_ms);
    // Every frontier, of any size, once: the groups are the same whatever the minimum size.
    const std::vector<Frontier> any = find_frontiers(grid, 1);
    std::vector<Frontier> frontiers;
    std::copy_if(any.begin(), any.end(), std::back_inserter(frontiers),
                 [&](const Frontier& f) { return f.cells.size() >= std::max<std::size_t>(min_cells_, 1); });
    // Go to the frontier, then pick the next (Yamauchi): switching to whichever is nearest
    // as the robot moves makes it zigzag between frontiers and reach none. A target is held
    // while the frontier cell it looks at is still on a frontier (of any size, for a fallback
    // target, below): the target itself may be a metre from it (stand_point()).
    if (target_ && !reached && target_frontier_) {
      const bool held = still_a_frontier(grid, target_fallback_ ? any : frontiers, *target_frontier_);
      if (held) return out;
    }
    const Vec2 robot = in.pose.position();
    const std::vector<double> distance = path_distances_from(grid, robot);  // once a step: every approach uses it
    std::vector<std::optional<Choice>> ways = approaches(grid, frontiers, distance, robot, 2);
    std::optional<Choice> next = most_informative(grid, frontiers, ways);
    if (!next) next = nearest(ways);
    bool fallback = false;
    if (!next) {
      // No opening of min_frontier_cells within reach: a doorway the sonar smeared shows as a
      // few frontier cells, or lies beyond a gap the robot cannot pass yet. Go to the nearest
      // frontier of any size, reached from as near as the map allows (approach_m).
      next = nearest(approaches(grid, any, distance, robot, 2));
      if (!next) next = nearest(approaches(grid, any, distance, robot, approach_cells(grid)));
      fallback = true;
    }
    if (!next) return out;
    target_frontier_ = next->frontier_cell;
    target_fallback_ = fallback;
    if (!fallback) next->target = stand_point(grid, *next, distance, robot);
    if (target_ && (next->target - *target_).norm() < 0.3) return out;  // same frontier: nothing new to say
    target_ = next->target;
    set_from_ = in.pose.position();
    Attention a;
    a.target = next->target;
    a.kernel_scale_m = 1.0;
    a.reason = next->gain_m2 > 0.0 ? "informative_frontier" : "nearest_frontier";
    out.attention = a;
    return out;
  }

  std::vector<std::pair<std::string, double>> state() const override {
    return {{"blacklisted", static_cast<double>(blacklist_.size())}};
  }

 private:
  struct Blacklisted {
    OdometryPoint place;
    cranium::TimeMs at_ms = 0;
    std::optional<int> known_cells;  // known cells within the radius on the first map after it
  };

  // A mission behavior that failed went to an unreachable frontier; one that completed went where
  // the robot has now been, and a frontier still there cannot be seen from it. Either way the
  // place is blacklisted (the mission layer too passes over a focus where a behavior just ended:
  // ExplorationConfig::retarget_distance_m, 1 m, the blacklist radius's default), and when it was
  // our target the next frontier is chosen at once.
  void learn_from_goal_reports(const CoreInput& in) {
    for (const cranium::ItemView& v : in.goal_reports) {
      if (!v->is<MissionStatus>()) continue;
      const MissionStatus& s = v->as<MissionStatus>();
      if (s.outcome != BehaviorOutcome::failed && s.outcome != BehaviorOutcome::completed) continue;
      blacklist_.push_back({s.target, in.now_ms, std::nullopt});
      if (!target_ || (*target_ - s.target).norm() >= blacklist_radius_) continue;
      // Our target failed without the robot ever leaving the place it was chosen from: the way
      // out of here is what failed, and every next target's way starts the same.
      if (s.outcome == BehaviorOutcome::failed && set_from_ && (in.pose.position() - *set_from_).norm() < reached_m_) {
        stuck_ = Stuck{in.pose.position(), in.now_ms};
      }
      target_.reset();
    }
  }

  // The recovery, after a target failed with the robot still where it chose it: the decomposer
  // gave up after its stall time (8 s) because the robot could not start on the way (the
  // avoidance reflex turning it back each time it turned towards its first waypoint, beside a
  // wall), and the next frontier's way starts with the same waypoint, so choosing at once failed
  // again and again (office, seed 6: six failures in a row, 48 s). Navigation stacks recover
  // in the navigation layer, not by choosing another goal; here that layer is the mission
  // layer's own exploration, which takes over when the focus of attention is a target that just
  // ended. So the model says nothing until the robot has moved reached_m from where it was
  // stuck, or for kMinForgetMs (the mission layer's memory of ended targets), then chooses again.
  bool yielding(const CoreInput& in) {
    if (!stuck_) return false;
    if ((in.pose.position() - stuck_->at).norm() < reached_m_ && in.now_ms - stuck_->since_ms < kMinForgetMs) return true;
    stuck_.reset();
    return false;
  }

  bool blacklisted(const OdometryPoint& p) const {
    for (const Blacklisted& b : blacklist_) {
      if ((p - b.place).norm() < blacklist_radius_) return true;
    }
    return false;
  }

  // A blacklisted place is tried again once the map around it has changed (the way may have
  // opened, or the frontier may show from elsewhere) or after blacklist_s: a blacklist that never
  // forgets parks the robot once every frontier it can reach has been on it.
  // "Changed" is forget_changed_cells known cells more or fewer within the blacklist radius (30 of
  // the 1 m disc's 317 cells), not before kMinForgetMs: the robot's own visit keeps changing the
  // map there for a while, and the mission layer passes over a focus within 1 m of a behavior
  // that ended in the last 30 s anyway (ExplorationBehaviorGenerator), so a target there sooner
  // leaves the robot standing.
  static constexpr cranium::TimeMs kMinForgetMs = 30000;
  void forget(const OccupancyGrid& grid, cranium::TimeMs now) {
    std::erase_if(blacklist_, [&](Blacklisted& b) {
      if (now - b.at_ms >= blacklist_ms_) return true;
      const int known = known_cells_around(grid, b.place);
      if (!b.known_cells) b.known_cells = known;
      return now - b.at_ms >= kMinForgetMs && std::abs(known - *b.known_cells) >= forget_cells_;
    });
  }

  int known_cells_around(const OccupancyGrid& grid, const Vec2& p) const {
    const std::optional<GridCell> c = grid.cell_at(p);
    if (!c) return 0;
    const int r = static_cast<int>(std::ceil(blacklist_radius_ / grid.resolution()));
    int known = 0;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const GridCell n{c->ix + dx, c->iy + dy};
        if (dx * dx + dy * dy <= r * r && grid.contains(n) && !grid.is_unknown(n)) ++known;
      }
    }
    return known;
  }

  int approach_cells(const OccupancyGrid& grid) const {
    return std::max(2, static_cast<int>(std::ceil(approach_m_ / grid.resolution())));
  }

  // The target was a cell within two cells of a frontier cell (or, for a fallback target, the
  // frontier cell it leads to): it still is, unless the map around it has become known.
  static bool still_a_frontier(const OccupancyGrid& grid, const std::vector<Frontier>& frontiers, const Vec2& target) {
    const double reach = 2.5 * std::sqrt(2.0) * grid.resolution();
    for (const Frontier& f : frontiers) {
      for (const GridCell& c : f.cells) {
        if ((grid.center_of(c) - target).norm() <= reach) return true;
      }
    }
    return false;
  }

  // For each frontier, the reachable cell nearest (path plus straight gap) to one of its cells
  // within `reach` cells of it, among those not blacklisted and at least min_distance_m from the
  // robot, with that frontier cell and the way's length; none where there is no such cell.
  struct Choice {
    OdometryPoint target;
    Vec2 frontier_cell;
    double distance_m = 0.0;
    double gain_m2 = 0.0;  // the open unknown area it shows (0: chosen as the nearest)
  };
  // `distance`: path_distances_from(grid, robot).
  std::vector<std::optional<Choice>> approaches(const OccupancyGrid& grid, const std::vector<Frontier>& frontiers,
                                                const std::vector<double>& distance, const Vec2& robot,
                                                int reach) const {
    std::vector<std::optional<Choice>> ways(frontiers.size());
    if (distance.empty()) return ways;

    // A frontier cell is often too close to a wall for the robot's centre: it counts as reached
    // from any reachable cell within two cells of it (`reach`: 2), or, when none is, as near as
    // the robot can get.
    for (std::size_t k = 0; k < frontiers.size(); ++k) {
      double best = std::numeric_limits<double>::infinity();
      for (const GridCell& c : frontiers[k].cells) {
        if (blacklisted(OdometryPoint(grid.center_of(c)))) continue;  // nor approached from elsewhere
        for (int dy = -reach; dy <= reach; ++dy) {
          for (int dx = -reach; dx <= reach; ++dx) {
            const GridCell n{c.ix + dx, c.iy + dy};
            if (dx * dx + dy * dy > std::max(8, reach * reach) || !grid.contains(n)) continue;
            const double d = distance[index(grid, n)] + grid.resolution() * std::hypot(dx, dy);
            if (d >= best) continue;
            const OdometryPoint p(grid.center_of(n));  // the map is in the odometry frame
            // the front-only sonar ring leaves unknown space just behind the robot: a frontier
            // there is where the robot already is, and would count as reached at once
            if (blacklisted(p) || (p - robot).norm() < min_distance_) continue;
            best = d;
            ways[k] = Choice{p, grid.center_of(c), d, 0.0};
          }
        }
      }
    }
    return ways;
  }

  // Path distance from the robot's nearest traversable cell to every cell; empty when the robot
  // stands on no traversable cell and none is near.
  std::vector<double> path_distances_from(const OccupancyGrid& grid, const Vec2& robot) const {
    const std::vector<std::uint8_t> traversable = traversable_cells(grid, robot_radius_, false);
    const std::optional<GridCell> start = nearest_traversable(grid, traversable, robot);
    if (!start) return {};
    return path_distances(grid, traversable, *start);
  }

  // The nearest of the ways (ties: the first frontier).
  static std::optional<Choice> nearest(const std::vector<std::optional<Choice>>& ways) {
    std::optional<Choice> best;
    for (const std::optional<Choice>& w : ways) {
      if (w && (!best || w->distance_m < best->distance_m)) best = w;
    }
    return best;
  }

  // The frontier that shows the most open unknown area per metre: the area within sensor_range_m
  // of the frontier cell its way leads to, over the way's length plus sensor_range_m. Only a
  // frontier behind which lies open unknown space the robot could stand in (a disc of its
  // radius) counts; none: no such frontier in reach.
  std::optional<Choice> most_informative(const OccupancyGrid& grid, const std::vector<Frontier>& frontiers,
                                         const std::vector<std::optional<Choice>>& ways) const {
    const double cell_m2 = grid.resolution() * grid.resolution();
    const double min_gain_m2 = std::max(kPi * robot_radius_ * robot_radius_, cell_m2);
    const auto most = static_cast<std::size_t>(std::ceil(kPi * sensor_range_m_ * sensor_range_m_ / cell_m2));
    std::vector<std::uint8_t> marks;
    std::optional<Choice> best;
    double best_rate = 0.0;
    for (std::size_t k = 0; k < frontiers.size(); ++k) {
      if (!ways[k]) continue;
      const double gain =
          open_unknown_cells(grid, frontiers[k].cells, most, marks, ways[k]->frontier_cell, sensor_range_m_) * cell_m2;
      if (gain < min_gain_m2) continue;
      const double rate = gain / (ways[k]->distance_m + sensor_range_m_);
      if (rate > best_rate) {
        best_rate = rate;
        best = ways[k];
        best->gain_m2 = gain;
      }
    }
    return best;
  }

  // Where to look at a frontier from (see the top): of the reachable cells within stand_off_m
  // of the frontier cell, in its sight and no more than stand_off_m further to drive than the
  // approach cell, those with the most clearance up to view_clearance_m (from there the cones
  // reach 2-4 m along a wall), and of those the nearest to the frontier cell; the approach cell
  // when none is clearer than it.
  OdometryPoint stand_point(const OccupancyGrid& grid, const Choice& way, const std::vector<double>& distance,
                            const Vec2& robot) const {
    const std::optional<GridCell> f = grid.cell_at(way.frontier_cell);
    const std::optional<GridCell> a = grid.cell_at(way.target);
    if (!f || !a || stand_off_m_ <= 0.0 || view_clearance_m_ <= 0.0) return way.target;
    const std::shared_ptr<const std::vector<std::uint8_t>> clearance = grid.capped_clearance();
    const double res = grid.resolution();
    const double want2 = std::min(static_cast<double>(OccupancyGrid::kClearanceCap),
                                  (view_clearance_m_ / res) * (view_clearance_m_ / res));
    const auto clear2 = [&](GridCell c) { return std::min<double>((*clearance)[index(grid, c)], want2); };
    const double approach_clear = clear2(*a);
    double best_clear = approach_clear;
    double best_d2 = 0.0;
    std::optional<GridCell> best;
    const int r = static_cast<int>(std::floor(stand_off_m_ / res));
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const GridCell n{f->ix + dx, f->iy + dy};
        const double d2 = dx * dx + dy * dy;
        if (d2 > r * r || !grid.contains(n)) continue;
        const double c2 = clear2(n);
        if (c2 <= approach_clear || c2 < best_clear || (c2 == best_clear && d2 >= best_d2)) continue;
        const double path = distance[index(grid, n)];
        if (!std::isfinite(path) || path > way.distance_m + stand_off_m_) continue;
        const OdometryPoint p(grid.center_of(n));
        if (blacklisted(p) || (p - robot).norm() < min_distance_ || !in_sight(grid, n, *f)) continue;
        best_clear = c2;
        best_d2 = d2;
        best = n;
      }
    }
    return best ? OdometryPoint(grid.center_of(*best)) : way.target;
  }

  // No occupied cell on the straight line between the two cells' centres.
  static bool in_sight(const OccupancyGrid& grid, GridCell from, GridCell to) {
    const int steps = std::max(std::abs(to.ix - from.ix), std::abs(to.iy - from.iy));
    for (int i = 1; i < steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      const GridCell c{static_cast<int>(std::lround(from.ix + t * (to.ix - from.ix))),
                       static_cast<int>(std::lround(from.iy + t * (to.iy - from.iy)))};
      if (grid.is_occupied(c)) return false;
    }
    return true;
  }

  static std::size_t index(const OccupancyGrid& grid, GridCell c) {
    return static_cast<std::size_t>(c.iy) * grid.width() + c.ix;
  }

  // The robot's own cell can be non-traversable right next to a wall; start from the nearest
  // traversable cell within half a metre.
  static std::optional<GridCell> nearest_traversable(const OccupancyGrid& grid,
                                                     const std::vector<std::uint8_t>& traversable,
                                                     const Vec2& p) {
    const std::optional<GridCell> c = grid.cell_at(p);
    if (!c) return std::nullopt;
    const int reach = static_cast<int>(std::ceil(0.5 / grid.resolution()));
    std::optional<GridCell> best;
    int best_d2 = std::numeric_limits<int>::max();
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const GridCell n{c->ix + dx, c->iy + dy};
        const int d2 = dx * dx + dy * dy;
        if (grid.contains(n) && traversable[index(grid, n)] && d2 < best_d2) {
          best_d2 = d2;
          best = n;
        }
      }
    }
    return best;
  }

  std::size_t min_cells_;
  double robot_radius_;
  double reached_m_;
  double blacklist_radius_;
  cranium::TimeMs replan_ms_;
  double min_distance_;
  cranium::TimeMs blacklist_ms_;
  int forget_cells_;
  double approach_m_;
  double sensor_range_m_;  // the sonar's mapping range (OccupancyMapperConfig::max_mapping_range_m)
  double view_clearance_m_;
  double stand_off_m_;
  cranium::TimeMs next_plan_ms_ = 0;
  std::optional<OdometryPoint> target_;
  std::optional<Vec2> target_frontier_;  // the frontier cell target_ looks at
  bool target_fallback_ = false;         // target_ is a fallback (any frontier of any size holds it)
  std::optional<Vec2> set_from_;         // where the robot was when target_ was chosen
  struct Stuck {
    Vec2 at;
    cranium::TimeMs since_ms = 0;
  };
  std::optional<Stuck> stuck_;  // yielding to the mission layer (yielding())
  std::vector<Blacklisted> blacklist_;
};

}  // namespace

const RegisterModel<FrontierModel> registered{
    "frontier", "not a consciousness model: classical frontier exploration (Yamauchi 1997), weighed by information gain"};

}  // namespace cera::frontier_model
