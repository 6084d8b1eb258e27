// The mission behavior decomposer: the newest explore_towards mission behavior becomes an A*
// path on the robot's map and a series of go_to simple behaviors along it, one waypoint at a
// time, sent down to the physical layer. Reports the mission's progress (MissionStatus).
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cera/mission_layer.hpp"
#include "mission/grid_walk.hpp"
#include "mission/inputs.hpp"
#include "mission/robot_on_map.hpp"

namespace cera {

namespace {

// The next waypoint is sent this close to the current one (never more than ~half the spacing,
// so that waypoints are not skipped), so that the robot keeps moving.
constexpr double kAdvanceDistanceM = 0.35;
// Progress: the remaining path got this much shorter.
constexpr double kProgressM = 0.1;
// After a reflex took over, wait for it to end (or this long) before replanning from where
// the reflex left the robot.
constexpr cranium::TimeMs kReflexHoldMs = 2000;
// A replanned waypoint this close to the one already sent is not sent again.
constexpr double kResendDistanceM = 0.15;
// Plans keep this much more than the robot's radius from obstacles where they can (a shortest
// path otherwise skims every door jamb at the inflation border), relaxed near an end that has
// not that room itself (targets often lie close to walls, and reflexes leave the robot there).
constexpr double kClearanceMarginM = 0.1;
constexpr double kRelaxNearEndsM = 0.8;

void check_config(const DecomposerConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto fail = [](const std::string& what) { throw std::invalid_argument("DecomposerConfig: " + what); };
  if (!(std::isfinite(c.robot_radius_m) && c.robot_radius_m >= 0.0)) fail("robot_radius_m must not be negative");
  if (!positive(c.waypoint_spacing_m)) fail("waypoint_spacing_m must be positive");
  if (!positive(c.goal_tolerance_m)) fail("goal_tolerance_m must be positive");
  if (c.stall_ms <= 0) fail("stall_ms must be positive");
  if (!positive(c.speed)) fail("speed must be positive");
}

bool terminal(BehaviorOutcome o) { return o != BehaviorOutcome::started; }

struct Plan {
  std::vector<Vec2> waypoints;  // the last one is the goal
  Vec2 goal{0, 0};
  bool snapped = false;         // the goal is not the target's own cell
};

// Waypoints along a cell path: each the farthest path cell within `spacing` of the previous
// one that it sees in a straight line over traversable cells.
std::vector<Vec2> waypoints_along(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                  const std::vector<GridCell>& path, double spacing) {
  std::vector<Vec2> out;
  std::size_t anchor = 0;
  while (anchor + 1 < path.size()) {
    std::size_t best = anchor + 1;  // a path step is always in sight (no corner cutting)
    const Vec2 from = grid.center_of(path[anchor]);
    for (std::size_t j = anchor + 1; j < path.size(); ++j) {
      if ((grid.center_of(path[j]) - from).norm() > spacing) break;
      if (mission::line_of_sight(grid, traversable, path[anchor], path[j])) best = j;
    }
    out.push_back(grid.center_of(path[best]));
    anchor = best;
  }
  return out;
}

// The traversable cells to plan on: those with the clearance margin, plus the nominal ones
// within kRelaxNearEndsM of the start or the goal when that end's own cell lacks the margin.
// An end with the margin needs no relaxing, and relaxing round it anyway let the plan skim a
// door jamb near it at the inflation border: the robot then crept past the jamb a few
// centimetres off it, the avoidance reflex turned it away, the go_to turned it back, until the
// mission stalled (office, frontier, seed 10, 35-42 s).
std::vector<std::uint8_t> clear_with_ends(const OccupancyGrid& grid, const std::vector<std::uint8_t>& nominal,
                                          const std::vector<std::uint8_t>& clear, GridCell start, GridCell goal) {
  std::vector<std::uint8_t> mask = clear;
  const int r = static_cast<int>(std::ceil(kRelaxNearEndsM / grid.resolution()));
  for (GridCell end : {start, goal}) {
    if (clear[static_cast<std::size_t>(end.iy) * grid.width() + end.ix]) continue;  // room enough there
    for (int y = std::max(0, end.iy - r); y <= std::min(grid.height() - 1, end.iy + r); ++y) {
      for (int x = std::max(0, end.ix - r); x <= std::min(grid.width() - 1, end.ix + r); ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * grid.width() + x;
        if ((x - end.ix) * (x - end.ix) + (y - end.iy) * (y - end.iy) <= r * r) mask[i] |= nominal[i];
      }
    }
  }
  return mask;
}

// A* from where the robot stands to the target's cell, or, when that cell cannot be reached,
// to the reachable cell nearest the target; with the clearance margin where the map allows.
std::optional<Plan> plan_towards(const OccupancyGrid& grid, const std::vector<std::uint8_t>& traversable,
                                 const std::vector<std::uint8_t>& clear, const Vec2& robot, const Vec2& target,
                                 double spacing) {
  const std::optional<GridCell> start = mission::standing_cell(grid, traversable, robot);
  if (!start) return std::nullopt;
  const std::optional<GridCell> target_cell = grid.cell_at(target);
  std::vector<GridCell> path;
  Plan plan;
  GridCell goal{};
  if (target_cell) path = plan_path(grid, traversable, *start, *target_cell);
  if (!path.empty()) {
    plan.goal = target;
    goal = *target_cell;
  } else {
    const std::optional<GridCell> snapped =
        mission::nearest_reachable(grid, path_distances(grid, traversable, *start), target);
    if (!snapped) return std::nullopt;
    path = plan_path(grid, traversable, *start, *snapped);
    if (path.empty()) return std::nullopt;  // cannot happen: the goal was reachable
    plan.goal = grid.center_of(*snapped);
    plan.snapped = true;
    goal = *snapped;
  }
  // The same trip with room to spare, if there is a way (else the tight one).
  const std::vector<std::uint8_t> roomy = clear_with_ends(grid, traversable, clear, *start, goal);
  const std::vector<std::uint8_t>* mask = &traversable;
  if (std::vector<GridCell> wide = plan_path(grid, roomy, *start, goal); !wide.empty()) {
    path = std::move(wide);
    mask = &roomy;
  }
  // From the robot onto its start cell first, when it stands off the traversable cells.
  if (!(grid.cell_at(robot) == std::optional<GridCell>(*start))) plan.waypoints.push_back(grid.center_of(*start));
  for (const Vec2& w : waypoints_along(grid, *mask, path, spacing)) plan.waypoints.push_back(w);
  if (plan.waypoints.empty()) plan.waypoints.push_back(plan.goal);
  plan.waypoints.back() = plan.goal;
  return plan;
}

// The path still ahead: to the current waypoint, then waypoint to waypoint.
double remaining_length(const std::vector<Vec2>& waypoints, std::size_t next, const Vec2& robot) {
  if (next >= waypoints.size()) return 0.0;
  double length = (waypoints[next] - robot).norm();
  for (std::size_t i = next + 1; i < waypoints.size(); ++i) length += (waypoints[i] - waypoints[i - 1]).norm();
  return length;
}

}  // namespace

// What the decomposer knows, and the steps of process() in the order they run.
struct MissionBehaviorDecomposer::State {
  explicit State(const DecomposerConfig& c) : config(c) {}
  DecomposerConfig config;

  // The latest map and the robot's latest pose.
  std::shared_ptr<const OccupancyGrid> map;
  std::vector<std::uint8_t> traversable;  // at the robot's radius
  std::vector<std::uint8_t> clear;        // with the clearance margin
  double known_area_m2 = 0.0;
  std::optional<Pose2> pose;
  bool pose_from_body = false;

  // The mission behavior in hand.
  struct Mission {
    cranium::ItemId id = 0;
    OdometryPoint target;
    bool planned = false;
    bool replan = false;
    int plans = 0;
    std::vector<Vec2> waypoints;
    std::size_t next = 0;                   // the waypoint being driven to
    std::optional<Vec2> sent;               // the go_to in force (empty: none)
    cranium::ItemId sent_id = 0;            // its item id, once committed
    std::optional<cranium::TimeMs> hold_until;
    cranium::TimeMs progress_ms = 0;
    double best_remaining = kInf;
  };
  std::optional<Mission> mission;

  // The newest body state and map; true if the map changed.
  bool observe(std::span<const cranium::ItemView> inputs) {
    if (const auto body = mission::newest_input<BodyState>(inputs)) {
      pose = (*body)->as<BodyState>().pose;
      pose_from_body = true;
    }
    const auto item = mission::newest_input<MapPercept>(inputs);
    if (!item || !(*item)->as<MapPercept>().grid) return false;
    const MapPercept& m = (*item)->as<MapPercept>();
    map = m.grid;
    traversable = traversable_cells(*map, config.robot_radius_m, false);
    clear = traversable_cells(*map, config.robot_radius_m + kClearanceMarginM, false);
    known_area_m2 = m.known_free_m2;
    if (!pose_from_body) pose = m.robot;
    return true;
  }

  void report(cranium::ProcessorContext& ctx, cranium::ItemId id, const OdometryPoint& target, BehaviorOutcome outcome) const {
    MissionStatus status;
    status.mission_behavior = id;
    status.outcome = outcome;
    status.target = target;
    status.known_area_m2 = known_area_m2;
    cranium::PostOptions options;
    options.index = index_at(target);
    options.index.set_time(ctx.now());
    options.provenance = {id};
    ctx.post(status, std::move(options));
  }
  void end(cranium::ProcessorContext& ctx, BehaviorOutcome outcome) {
    report(ctx, mission->id, mission->target, outcome);
    mission.reset();
  }

  // The newest mission behavior replaces the one in hand.
  void adopt_newest(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
    const auto newest = mission::newest_input<MissionBehavior>(inputs);
    if (!newest || (mission && (*newest)->id <= mission->id)) return;
    if (mission) end(ctx, BehaviorOutcome::preempted);
    mission = Mission{};
    mission->id = (*newest)->id;
    mission->target = (*newest)->as<MissionBehavior>().target;
    mission->progress_ms = ctx.now();
    report(ctx, mission->id, mission->target, BehaviorOutcome::started);
  }

  // What became of the go_to in force (statuses about earlier ones are old news); true when
  // it reached its waypoint.
  bool hear_news(const cranium::ProcessorContext& ctx, std::string_view me, std::span<const cranium::ItemView> inputs) {
    Mission& m = *mission;
    if (m.sent && m.sent_id == 0) {
      for (const cranium::ItemView& v : ctx.items<SimpleBehavior>()) {
        const SimpleBehavior& b = v->as<SimpleBehavior>();
        if (v->producer == me && b.mission_behavior == m.id && b.target == *m.sent) {
          m.sent_id = v->id;
          break;
        }
      }
    }
    bool reached = false;
    for (const cranium::ItemView& v : mission::inputs_of<BehaviorStatus>(inputs)) {
      const BehaviorStatus& st = v->as<BehaviorStatus>();
      if (st.mission_behavior == 0) {
        // A reflex's behavior ended: the robot is free again, replan from where it is.
        if (st.kind != SimpleBehaviorKind::go_to && terminal(st.outcome) && m.hold_until) m.hold_until = ctx.now();
        continue;
      }
      if (st.mission_behavior != m.id || (m.sent_id != 0 && st.behavior != m.sent_id)) continue;
      switch (st.outcome) {
        case BehaviorOutcome::started: break;
        case BehaviorOutcome::completed: reached = true; break;
        case BehaviorOutcome::preempted:
        case BehaviorOutcome::aborted:  // a reflex took over: the go_to is gone
          m.sent.reset();
          m.hold_until = ctx.now() + kReflexHoldMs;
          break;
        case BehaviorOutcome::failed:
          m.sent.reset();
          m.replan = true;
          break;
      }
    }
    return reached;
  }

  bool holding(cranium::TimeMs now) const { return mission->hold_until && now < *mission->hold_until; }

  // Plans when there is no plan, after a reflex, or when the new map closes the way ahead.
  // False when the mission ended.
  bool replan_if_needed(cranium::ProcessorContext& ctx, bool map_changed) {
    Mission& m = *mission;
    const cranium::TimeMs now = ctx.now();
    if (m.hold_until && !holding(now)) {
      m.hold_until.reset();
      m.replan = true;
    }
    if (m.planned && map_changed && !m.replan) m.replan = !way_ahead_clear();
    if ((m.planned && !m.replan) || holding(now) || !map || !pose) return true;
    const std::optional<Plan> plan =
        plan_towards(*map, traversable, clear, pose->position(), m.target, config.waypoint_spacing_m);
    if (!plan) {
      end(ctx, BehaviorOutcome::failed);  // no way there from here
      return false;
    }
    if (plan->snapped && (plan->goal - pose->position()).norm() <= config.goal_tolerance_m) {
      // As close as the map lets the robot get: done if it travelled here, failed if it never could.
      end(ctx, m.plans > 0 ? BehaviorOutcome::completed : BehaviorOutcome::failed);
      return false;
    }
    m.waypoints = plan->waypoints;
    m.next = 0;
    m.planned = true;
    m.replan = false;
    ++m.plans;
    m.best_remaining = remaining_length(m.waypoints, 0, pose->position());
    return true;
  }

  // Every straight stretch still ahead is traversable on the current map.
  bool way_ahead_clear() const {
    const Mission& m = *mission;
    if (!mission::line_of_sight(*map, traversable, pose->position(), m.waypoints[m.next])) return false;
    for (std::size_t i = m.next + 1; i < m.waypoints.size(); ++i) {
      if (!mission::line_of_sight(*map, traversable, m.waypoints[i - 1], m.waypoints[i])) return false;
    }
    return true;
  }

  // Drives along the plan: completion at the goal, the next waypoint sent early, progress kept.
  // False when the mission ended.
  bool follow(cranium::ProcessorContext& ctx, bool reached) {
    Mission& m = *mission;
    if (!m.planned || !pose || holding(ctx.now())) return true;
    const Vec2 robot = pose->position();
    if ((m.waypoints.back() - robot).norm() <= config.goal_tolerance_m) {
      end(ctx, BehaviorOutcome::completed);
      return false;
    }
    if (reached && m.sent && m.next + 1 < m.waypoints.size()) ++m.next;
    // The next waypoint goes out early, once the robot sees it from where it is, never more
    // than about half the spacing early (so that no waypoint is skipped).
    const double advance = std::min(kAdvanceDistanceM, 0.45 * config.waypoint_spacing_m);
    while (m.next + 1 < m.waypoints.size() && (m.waypoints[m.next] - robot).norm() < advance &&
           mission::line_of_sight(*map, traversable, robot, m.waypoints[m.next + 1])) {
      ++m.next;
    }
    const Vec2& waypoint = m.waypoints[m.next];
    if (!m.sent || (waypoint - *m.sent).norm() > kResendDistanceM) send(ctx, waypoint);
    const double remaining = remaining_length(m.waypoints, m.next, robot);
    if (remaining < m.best_remaining - kProgressM) {
      m.best_remaining = remaining;
      m.progress_ms = ctx.now();
    }
    return true;
  }

  void send(cranium::ProcessorContext& ctx, const Vec2& waypoint) {
    SimpleBehavior go;
    go.kind = SimpleBehaviorKind::go_to;
    go.priority = BehaviorPriority::mission;
    go.target = OdometryPoint(waypoint);  // the map's cells are in the odometry frame
    go.speed = config.speed;
    go.mission_behavior = mission->id;
    go.planned_from = *pose;
    cranium::PostOptions options;
    // CI-index: the waypoint, in the odometry frame here; the link down re-indexes it in the
    // robot frame of planned_from (the physical workspace's).
    options.index = index_at(go.target);
    options.index.set_time(ctx.now());
    options.provenance = {mission->id};
    ctx.post(go, std::move(options));
    mission->sent = waypoint;
    mission->sent_id = 0;
  }
};

MissionBehaviorDecomposer::MissionBehaviorDecomposer(DecomposerConfig config)
    : SpecializedProcessor("mission_behavior_decomposer"), config_(config) {
  check_config(config_);
  state_ = std::make_unique<State>(config_);
}

MissionBehaviorDecomposer::~MissionBehaviorDecomposer() = default;

cranium::Ports MissionBehaviorDecomposer::ports() const {
  return {{cranium::type_of<MissionBehavior>(), cranium::type_of<BehaviorStatus>(), cranium::type_of<MapPercept>(),
           cranium::type_of<BodyState>()},
          {cranium::type_of<SimpleBehavior>()},
          {cranium::type_of<SimpleBehavior>(), cranium::type_of<MissionStatus>()}};
}

void MissionBehaviorDecomposer::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
  State& s = *state_;
  const bool map_changed = s.observe(inputs);
  s.adopt_newest(ctx, inputs);
  if (!s.mission) return;
  const bool reached = s.hear_news(ctx, name(), inputs);
  if (reached && s.mission->planned && s.mission->next + 1 >= s.mission->waypoints.size()) {
    s.end(ctx, BehaviorOutcome::completed);  // the physical layer reached the goal
    return;
  }
  if (!s.replan_if_needed(ctx, map_changed) || !s.follow(ctx, reached)) return;
  if (ctx.now() - s.mission->progress_ms > config_.stall_ms) s.end(ctx, BehaviorOutcome::failed);
}

}  // namespace cera
