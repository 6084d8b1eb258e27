// The occupancy mapper: Moravec-Elfes sonar cones into a log-odds grid in the odometry frame,
// bumper contacts as certain obstacles, and a map mission percept snapshot every period.
// Free space is evidence only where the sound went: before an echo's range arc, and never
// behind a cell the map already holds occupied (standard ray-cast inverse sensor models;
// Thrun, Burgard and Fox, Probabilistic Robotics, ch. 9). A reading without an echo says little
// (open space, specular loss, an absorbing surface, a dead transducer): it clears at most
// no_echo_free_range_m.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cera/cone_side.hpp"
#include "cera/frames.hpp"
#include "cera/mission_layer.hpp"
#include "mission/inputs.hpp"

namespace cera {

namespace {

// The echo came from somewhere on the range arc (Moravec-Elfes), likelier near the cone's axis:
// evidence falls to this fraction at the cone's edge (quadratically in the angle off the axis),
// and is spread over the arc: an arc wider than this many cells gives each cell its share.
// (A far echo's wide arc would otherwise paint a doorway shut from one hit on its jamb.)
constexpr double kArcEdgeWeight = 0.5;
constexpr double kArcFullCells = 3.0;
// An echo explained by cells the map holds occupied still blames the unknown cells of its arc
// between two of them if the opening between those two is narrower than this: a wall whose
// cells are known here and there, not a doorway (the buildings' are 0.9 m to 1.2 m wide, and a
// gap narrower than this would not let the robot, 0.4 m wide, through with any clearance).
// Such a bridged cell was not heard, only inferred from its neighbours: it takes the evidence
// of a free reading's size (free_log_odds), not an echo's (occupied_log_odds), spread over the
// arc as an echo's is. So one reading that sees through a bridged cell undoes the strongest
// bridge, and a line the bridges draw in front of a wall (a range arc's thickness, odometry
// drift), which other readings see through, takes longer to fill than the wall's real gaps.
constexpr double kMaxBridgedGap = 0.8;

void check_config(const OccupancyMapperConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto fail = [](const std::string& what) { throw std::invalid_argument("OccupancyMapperConfig: " + what); };
  if (!positive(c.size_m) || !positive(c.resolution_m)) fail("size_m and resolution_m must be positive");
  if (!(c.size_m / c.resolution_m >= 1.0)) fail("size_m must be at least one cell (resolution_m)");
  if (!(std::isfinite(c.free_log_odds) && c.free_log_odds < 0.0)) fail("free_log_odds must be negative");
  if (!(std::isfinite(c.occupied_log_odds) && c.occupied_log_odds > 0.0)) fail("occupied_log_odds must be positive");
  if (!positive(c.arc_thickness_m)) fail("arc_thickness_m must be positive");
  if (!positive(c.max_mapping_range_m)) fail("max_mapping_range_m must be positive");
  if (!(std::isfinite(c.no_echo_free_range_m) && c.no_echo_free_range_m >= 0.0)) fail("no_echo_free_range_m must not be negative");
  if (c.publish_period_ms < 0) fail("publish_period_ms must not be negative");
  if (!(std::isfinite(c.snapshot_margin_m) && c.snapshot_margin_m >= 0.0)) fail("snapshot_margin_m must not be negative");
}

OccupancyGrid make_grid(const OccupancyMapperConfig& c) {
  const int cells = static_cast<int>(std::lround(c.size_m / c.resolution_m));
  const double half = 0.5 * cells * c.resolution_m;
  OccupancyGrid grid(Vec2{-half, -half}, cells, cells, c.resolution_m);  // the start pose is at the centre
  grid.set_thresholds(c.free_probability, c.occupied_probability, c.clamp);
  return grid;
}

// The grid cells whose centres fall in the axis-aligned box [lo, hi], clipped to the grid.
struct CellBox {
  int x0, y0, x1, y1;
  bool empty() const { return x0 > x1 || y0 > y1; }
};
CellBox cell_box(const OccupancyGrid& g, Vec2 lo, Vec2 hi) {
  const auto index = [&](double v, double o, int n, bool upper) {
    const double f = (v - o) / g.resolution() - 0.5;  // cell whose centre is at v
    const double clipped = std::clamp(upper ? std::floor(f) : std::ceil(f), -1.0, static_cast<double>(n));
    return static_cast<int>(clipped);
  };
  CellBox b{index(lo.x(), g.origin().x(), g.width(), false), index(lo.y(), g.origin().y(), g.height(), false),
            index(hi.x(), g.origin().x(), g.width(), true), index(hi.y(), g.origin().y(), g.height(), true)};
  b.x0 = std::max(b.x0, 0);
  b.y0 = std::max(b.y0, 0);
  b.x1 = std::min(b.x1, g.width() - 1);
  b.y1 = std::min(b.y1, g.height() - 1);
  return b;
}

}  // namespace

namespace mission {

// What the mapper remembers between invocations, and the evidence updates.
struct MapperMemory {
  explicit MapperMemory(const OccupancyMapperConfig& c)
      : config(c),
        grid(make_grid(c)),
        touched(grid.raw().size(), 0),
        blocks_x((grid.width() + kBlockCells - 1) / kBlockCells),
        block_occupied(static_cast<std::size_t>(blocks_x) * ((grid.height() + kBlockCells - 1) / kBlockCells), 0) {}
  OccupancyMapperConfig config;
  OccupancyGrid grid;  // changed through add() only, which keeps block_occupied
  // Cells a bumper touched: sonar cannot clear them (touch beats sound); only the robot's own
  // body standing there can.
  std::vector<std::uint8_t> touched;
  std::optional<cranium::TimeMs> last_publish;
  Pose2 robot;

  // How many cells the map holds occupied in each block of kBlockCells x kBlockCells cells: the
  // occluder search leaps over a stretch of ray whose cells all lie in empty blocks.
  static constexpr int kBlockCells = 4;
  int blocks_x;
  std::vector<std::uint32_t> block_occupied;
  std::size_t block_of(GridCell c) const {
    return static_cast<std::size_t>(c.iy / kBlockCells) * blocks_x + static_cast<std::size_t>(c.ix / kBlockCells);
  }
  // No cell in the box spanned by a and b (corners, either order) is occupied.
  bool none_occupied_between(GridCell a, GridCell b) const {
    const int bx0 = std::min(a.ix, b.ix) / kBlockCells, bx1 = std::max(a.ix, b.ix) / kBlockCells;
    const int by0 = std::min(a.iy, b.iy) / kBlockCells, by1 = std::max(a.iy, b.iy) / kBlockCells;
    for (int by = by0; by <= by1; ++by) {
      for (int bx = bx0; bx <= bx1; ++bx) {
        if (block_occupied[static_cast<std::size_t>(by) * blocks_x + bx] != 0) return false;
      }
    }
    return true;
  }
  void add(GridCell c, float delta) {
    const bool was = grid.is_occupied(c);
    grid.add_evidence(c, delta);
    if (grid.is_occupied(c) != was) {
      std::uint32_t& n = block_occupied[block_of(c)];
      n = was ? n - 1 : n + 1;
    }
  }

  std::size_t at(GridCell c) const { return static_cast<std::size_t>(c.iy) * grid.width() + c.ix; }
  void add_free(GridCell c, float delta) {
    if (!touched[at(c)]) add(c, delta);
  }
  // One sonar reading as a cone of evidence: free before the range, occupied on the range arc.
  void integrate_reading(const Pose2& robot_pose, const SonarScanPercept::Reading& r);
  // The range arc's cells with their angular weights (scratch, reused between readings).
  struct ArcCell {
    GridCell cell;
    double weight;    // the angular weight
    double off_axis;  // radians
  };
  std::vector<ArcCell> arc;
  std::vector<const ArcCell*> explaining;  // scratch: the arc's cells known occupied, by angle
  std::vector<std::uint8_t> opening;       // scratch: per gap between two explaining cells, a free cell in it
  // Along rays across a cone: where the first cell the map holds occupied begins (scratch).
  struct Occluder {
    double distance = kInf;
    std::optional<GridCell> cell;
  };
  std::vector<Occluder> occluders;
  static constexpr int kLeapSteps = 8;  // four cells
  void find_occluders(const Vec2& apex, double heading, double alpha, double until);
  const Occluder& occluder_for(double off_axis, double alpha) const;
  void free_footprint(const Pose2& robot_pose);
  void mark_contact(const cranium::ContentItem& item);
  // The cells with evidence and the configured margin around them (the start cell if none).
  OccupancyGrid snapshot() const;
};

}  // namespace mission

struct OccupancyMapper::State : mission::MapperMemory {
  using MapperMemory::MapperMemory;
};

OccupancyMapper::OccupancyMapper(OccupancyMapperConfig config)
    : SpecializedProcessor("occupancy_mapper"), config_(config) {
  check_config(config_);
  state_ = std::make_unique<State>(config_);  // also validates the thresholds
}

OccupancyMapper::~OccupancyMapper() = default;

cranium::Ports OccupancyMapper::ports() const {
  return {{cranium::type_of<SonarScanPercept>(), cranium::type_of<BumperComplexPercept>()},
          {},
          {cranium::type_of<MapPercept>()}};
}

void OccupancyMapper::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
  State& s = *state_;
  std::vector<cranium::ItemId> provenance;
  cranium::TimeMs newest_time = std::numeric_limits<cranium::TimeMs>::min();
  const auto saw_robot_at = [&](const cranium::ItemView& item, const Pose2& pose) {
    provenance.push_back(item->id);
    if (mission::item_time(*item) >= newest_time) {
      newest_time = mission::item_time(*item);
      s.robot = pose;
    }
  };

  for (const cranium::ItemView& item : mission::inputs_of<SonarScanPercept>(inputs)) {
    const SonarScanPercept& scan = item->as<SonarScanPercept>();
    for (const SonarScanPercept::Reading& r : scan.readings) s.integrate_reading(scan.sensed_from, r);
    s.free_footprint(scan.sensed_from);
    saw_robot_at(item, scan.sensed_from);
  }
  for (const cranium::ItemView& item : mission::inputs_of<BumperComplexPercept>(inputs)) {
    s.mark_contact(*item);
    saw_robot_at(item, item->as<BumperComplexPercept>().sensed_from);
  }

  const cranium::TimeMs now = ctx.now();
  if (s.last_publish && now - *s.last_publish < config_.publish_period_ms) return;
  s.last_publish = now;
  MapPercept map;
  s.grid.keep_clearance();  // kept up to date around what changed; the snapshot takes its part
  OccupancyGrid snapshot = s.snapshot();
  snapshot.keep_clearance();  // the novelty detector, the decomposer and models plan on it
  map.grid = std::make_shared<const OccupancyGrid>(std::move(snapshot));  // immutable
  map.robot = s.robot;
  map.known_free_m2 = map.grid->known_free_area_m2();  // the same as the whole map's
  cranium::PostOptions options;
  options.index = index_at(OdometryPoint(s.robot.position()));
  options.index.set_time(now);
  options.provenance = std::move(provenance);
  ctx.post(std::move(map), std::move(options));
}

namespace mission {

OccupancyGrid MapperMemory::snapshot() const {
  const int w = grid.width(), h = grid.height();
  GridCell lo{w, h}, hi{-1, -1};
  const std::vector<float>& cells = grid.raw();
  const GridBox& bounds = grid.evidence_bounds();  // no evidence outside
  for (int y = bounds.lo.iy; y <= bounds.hi.iy; ++y) {
    const float* row = cells.data() + static_cast<std::size_t>(y) * w;
    int x = bounds.lo.ix;
    while (x <= bounds.hi.ix && row[x] == 0.0f) ++x;
    if (x > bounds.hi.ix) continue;
    int last = bounds.hi.ix;
    while (row[last] == 0.0f) --last;
    lo = {std::min(lo.ix, x), std::min(lo.iy, y)};
    hi = {std::max(hi.ix, last), std::max(hi.iy, y)};
  }
  if (hi.ix < 0) lo = hi = GridCell{w / 2, h / 2};  // nothing sensed yet: around the start pose
  const int margin = static_cast<int>(std::ceil(config.snapshot_margin_m / grid.resolution()));
  return grid.crop({lo.ix - margin, lo.iy - margin}, {hi.ix + margin, hi.iy + margin});
}

void MapperMemory::free_footprint(const Pose2& robot_pose) {
  const RobotFootprint& f = config.footprint;
  Vec2 lo = robot_pose.position(), hi = robot_pose.position();
  for (const Vec2& corner : {Vec2{f.front_m, f.half_width_m}, Vec2{f.front_m, -f.half_width_m},
                             Vec2{-f.rear_m, f.half_width_m}, Vec2{-f.rear_m, -f.half_width_m}}) {
    const Vec2 p = robot_pose.to_parent(corner);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const CellBox box = cell_box(grid, lo, hi);
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const GridCell c{x, y};
      if (!inside_footprint(f, robot_pose.to_robot(OdometryPoint(grid.center_of(c))))) continue;
      touched[at(c)] = 0;  // the robot stands here: whatever was touched has moved
      add(c, static_cast<float>(config.free_log_odds));
    }
  }
}

void MapperMemory::mark_contact(const cranium::ContentItem& item) {
  const BumperComplexPercept& bump = item.as<BumperComplexPercept>();
  // The contact arc, robot frame: from the CJ-index's right to left j-referents (figure 13)
  // at the bumper radius; without an index, the payload's angles at the outline. (The link up
  // re-indexed it in the odometry frame: back to the robot frame it was sensed in.)
  double right = bump.right_angle, left = bump.left_angle;
  double radius = bump.front ? config.footprint.front_m : config.footprint.rear_m;
  const cranium::ContextIndex sensed = robot_index(item);
  const auto refs = sensed.referents();
  if (refs.size() >= 3) {
    radius = to_vec2(refs[0]).norm();
    left = std::atan2(refs[1].y, refs[1].x);
    right = std::atan2(refs[2].y, refs[2].x);
  }
  if (!std::isfinite(radius) || !std::isfinite(left) || !std::isfinite(right)) return;
  // The obstacle is beyond the bumper's surface: one cell out, clear of the freed footprint.
  radius += grid.resolution();
  double span = left - right;
  span -= 2.0 * kPi * std::floor(span / (2.0 * kPi));  // counter-clockwise from right to left, [0, 2pi)
  const int steps = 1 + static_cast<int>(std::ceil(span * radius / (0.5 * grid.resolution())));
  for (int i = 0; i <= steps; ++i) {
    const double a = right + span * i / steps;
    const std::optional<GridCell> c = grid.cell_at(bump.sensed_from.to_parent(radius * unit(a)));
    if (!c) continue;
    touched[at(*c)] = 1;
    add(*c, 2.0f * config.clamp);  // saturates: a contact is certain
  }
}

void MapperMemory::integrate_reading(const Pose2& robot_pose, const SonarScanPercept::Reading& r) {
  if (std::isnan(r.range_m) || r.range_m <= 0.0 || !std::isfinite(r.cone_half_angle) || r.cone_half_angle < 0.0) {
    return;
  }
  // A reading at the sonar's maximum range is how the hardware says "nothing heard" (a spurious
  // max-range return): as ambiguous as no echo at all.
  const bool echo = r.echo && std::isfinite(r.range_m) && r.range_m < r.max_range;
  const bool occupied_arc = echo && r.range_m <= config.max_mapping_range_m;
  const double half_arc = 0.5 * config.arc_thickness_m;
  // Free space: before the echo's arc; for an echo past the mapping range, up to that range;
  // without an echo, only the short no-echo range (an echo would have come from closer).
  const double free_until =
      occupied_arc ? r.range_m - half_arc
      : echo       ? std::min(config.max_mapping_range_m, r.range_m)
                   : std::min({config.no_echo_free_range_m, config.max_mapping_range_m, std::max(r.max_range, 0.0)});
  const double reach = occupied_arc ? r.range_m + half_arc : free_until;
  if (!(reach > 0.0)) return;

  const Pose2 sensor = robot_pose.compose({r.sensor_position.x(), r.sensor_position.y(), r.sensor_heading});
  const double alpha = r.cone_half_angle;
  const Vec2 o = sensor.position();
  const Vec2 axis = unit(sensor.theta);
  // Bounding box of the sector: apex, edge ends, and the circle's extremes inside the cone.
  Vec2 lo = o, hi = o;
  const auto include = [&](const Vec2& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  };
  include(o + reach * unit(sensor.theta + alpha));
  include(o + reach * unit(sensor.theta - alpha));
  include(o + reach * axis);
  for (int k = 0; k < 4; ++k) {
    if (std::abs(wrap_angle(k * kPi / 2 - sensor.theta)) <= alpha) include(o + reach * unit(k * kPi / 2));
  }
  const double res = grid.resolution();
  const Vec2 margin{0.5 * res, 0.5 * res};  // cells within half a cell of the axis count too
  const CellBox box = cell_box(grid, lo - margin, hi + margin);
  if (box.empty()) return;

  find_occluders(o, sensor.theta, alpha, free_until);
  const float free_delta = static_cast<float>(config.free_log_odds);
  // a box cell surely off the cone needs no angle (the cone's edge is decided by it, as before)
  const bool sided = alpha > 0.0 && alpha < 0.5 * kPi;
  const double sin_alpha = std::sin(alpha), cos_alpha = std::cos(alpha);
  for (int y = box.y0; y <= box.y1; ++y) {
    for (int x = box.x0; x <= box.x1; ++x) {
      const GridCell cell{x, y};
      const Vec2 v = grid.center_of(cell) - o;
      const double d = v.norm();
      if (d > reach) continue;
      const double along = v.dot(axis);
      const double across = axis.x() * v.y() - axis.y() * v.x();
      // Inside the cone, or on the axis' own cells (a narrow cone's apex, a zero-width beam).
      const bool on_axis = along >= 0.0 && std::abs(across) <= 0.5 * res;
      if (!on_axis && sided && cone_side(along, across, d, sin_alpha, cos_alpha) == ConeSide::outside) continue;
      const double off_axis = std::atan2(across, along);
      if (std::abs(off_axis) > alpha && !on_axis) continue;
      if (d < free_until) {
        const Occluder& block = occluder_for(off_axis, alpha);
        // Nothing behind a cell the map holds occupied is seen through it; the cell itself
        // takes an echo's free evidence (an obstacle that moved away fades), not a no-echo's.
        if (d < block.distance || (echo && block.cell && *block.cell == cell)) add_free(cell, free_delta);
      } else if (occupied_arc) {
        const double rel = alpha > 0.0 ? std::min(std::abs(off_axis) / alpha, 1.0) : 0.0;
        arc.push_back({cell, 1.0 - (1.0 - kArcEdgeWeight) * rel * rel, off_axis});
      }
    }
  }
  if (arc.empty()) return;
  // An arc that holds cells the map already holds occupied is explained by them: the echo is
  // the nearest hit, and they are at its range, so it came from one of them and says nothing of
  // the arc's other cells (a cone aimed into a doorway from a few metres hears a jamb; blaming
  // the opening beside it would paint the doorway shut). Except for unknown cells on the line
  // between two of them less than kMaxBridgedGap apart, with no known-free cell between them on
  // the arc: a wall known in patches, whose every echo its known patches would otherwise
  // explain, so that the cells between them never got evidence; they take a bridged share (see
  // kMaxBridgedGap). (A doorway whose two jambs are on the arc is wider; its cells, once
  // something was heard through them, are free, and free cells are neither blamed nor bridged
  // across.) Otherwise known-free cells on the arc did not echo (other readings saw through
  // them), unless the whole arc is known free: then the map is out of date and every cell takes
  // its share.
  explaining.clear();
  for (const ArcCell& a : arc) {
    if (grid.is_occupied(a.cell)) explaining.push_back(&a);
  }
  std::sort(explaining.begin(), explaining.end(), [](const ArcCell* a, const ArcCell* b) { return a->off_axis < b->off_axis; });
  // The gap an arc cell lies in: between explaining cells gap - 1 and gap (by angle), and on the
  // wall between them, not behind or before it: within 0.75 cell of the segment joining their
  // centres (a diagonal wall's cells too, a line no flood fill leaks through). Nothing when it is
  // not between two explaining cells close enough to bridge.
  const auto gap_of = [&](const ArcCell& cell) -> std::optional<std::size_t> {
    const auto next = std::upper_bound(explaining.begin(), explaining.end(), cell.off_axis,
                                       [](double v, const ArcCell* a) { return v < a->off_axis; });
    if (next == explaining.begin() || next == explaining.end()) return std::nullopt;
    const Vec2 a = grid.center_of((*std::prev(next))->cell), b = grid.center_of((*next)->cell);
    if (!((b - a).norm() - res < kMaxBridgedGap)) return std::nullopt;
    const Vec2 ab = b - a, ac = grid.center_of(cell.cell) - a;
    const double t = std::clamp(ac.dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
    if ((ac - t * ab).norm() > 0.75 * res) return std::nullopt;
    return static_cast<std::size_t>(next - explaining.begin());
  };
  // A gap that holds a cell known free is an opening, not a wall: sound went through it (this
  // reading's own free space ends before its arc, so other readings did).
  opening.assign(explaining.size() + 1, 0);
  for (const ArcCell& a : arc) {
    if (!grid.is_free(a.cell)) continue;
    if (const std::optional<std::size_t> g = gap_of(a)) opening[*g] = 1;
  }
  const auto bridged = [&](const ArcCell& cell) {
    const std::optional<std::size_t> g = gap_of(cell);
    return g && !opening[*g];
  };
  const bool all_free = std::all_of(arc.begin(), arc.end(), [&](const ArcCell& a) { return grid.is_free(a.cell); });
  const double arc_cells = 2.0 * alpha * r.range_m / res;
  const double spread = std::min(1.0, kArcFullCells / std::max(arc_cells, 1.0));
  const double share = config.occupied_log_odds * spread;
  const double bridged_share = -config.free_log_odds * spread;
  for (const ArcCell& a : arc) {
    if (!explaining.empty()) {
      if (grid.is_occupied(a.cell)) {
        add(a.cell, static_cast<float>(share * a.weight));
      } else if (!grid.is_free(a.cell) && bridged(a)) {
        add(a.cell, static_cast<float>(bridged_share * a.weight));
      }
    } else if (all_free || !grid.is_free(a.cell)) {
      add(a.cell, static_cast<float>(share * a.weight));
    }
  }
  arc.clear();
}

void MapperMemory::find_occluders(const Vec2& apex, double heading, double alpha, double until) {
  const double res = grid.resolution();
  // Rays at most half a cell apart at the far end, so that every cell of the cone meets one.
  const int count = 1 + 2 * static_cast<int>(std::ceil(2.0 * alpha * until / res));
  occluders.assign(static_cast<std::size_t>(count), Occluder{});
  const double step = 0.5 * res;
  const double end = until + res;
  for (int i = 0; i < count; ++i) {
    const double off = count == 1 ? 0.0 : -alpha + 2.0 * alpha * (i + 0.5) / count;
    const Vec2 dir = unit(heading + off);
    std::optional<GridCell> last;
    // The points apex + t dir, t = 0, step, 2 step, ... (summed step by step) up to `end`: the
    // first cell among theirs that the map holds occupied.
    int n = 0, next_leap = 0;  // the point's number; no leap is tried before next_leap
    for (double t = 0.0; t <= end; t += step, ++n) {
      const std::optional<GridCell> c = grid.cell_at(apex + t * dir);
      if (!c) continue;
      if (!(last && *c == *last)) {
        last = c;
        if (grid.is_occupied(*c)) {
          // Free space stops at the occupied cell's near side.
          occluders[static_cast<std::size_t>(i)] = {(grid.center_of(*c) - apex).norm() - 0.5 * res, *c};
          break;
        }
      }
      // Leap over the next kLeapSteps points when no cell they can fall in is occupied: along a
      // ray each cell index only grows or only shrinks (every operation of cell_at is monotone
      // in t), so their cells lie in the box between this point's cell and the last one's.
      // Tried from points in empty blocks only, and after a miss not again for half a leap.
      if (n < next_leap || block_occupied[block_of(*c)] != 0) continue;
      double u = t;
      for (int k = 0; k < kLeapSteps; ++k) u += step;
      if (!(u <= end)) continue;
      const std::optional<GridCell> d = grid.cell_at(apex + u * dir);
      if (!d || !none_occupied_between(*c, *d)) {
        next_leap = n + kLeapSteps / 2;
        continue;
      }
      last = d;  // the cell of the point at u, taken and not occupied
      t = u;
      n += kLeapSteps;
    }
  }
}

const MapperMemory::Occluder& MapperMemory::occluder_for(double off_axis, double alpha) const {
  const int count = static_cast<int>(occluders.size());
  const int bin = alpha > 0.0 ? std::clamp(static_cast<int>(std::floor((off_axis + alpha) / (2.0 * alpha) * count)), 0, count - 1)
                              : count / 2;
  // The nearest of the ray through the cell's bearing and its two neighbours: a cell between
  // two rays is blocked by what either of them met.
  const Occluder* best = &occluders[static_cast<std::size_t>(bin)];
  for (int b : {bin - 1, bin + 1}) {
    if (b >= 0 && b < count && occluders[static_cast<std::size_t>(b)].distance < best->distance) best = &occluders[static_cast<std::size_t>(b)];
  }
  return *best;
}

}  // namespace mission

}  // namespace cera
