// Walls and corridors (paper 3.1): sonar obstacle points kept for a while in the odometry
// frame, fitted with straight segments; two parallel walls with the robot between them make a
// corridor. A wall or corridor is posted when it is new or has changed, not on every scan.
#include <algorithm>
#include <cmath>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "cera/mission_layer.hpp"
#include "mission/inputs.hpp"
#include "mission/line_fitting.hpp"

namespace cera {

namespace {

// Echoes along a wall that the robot drives by come centimetres apart; a longer gap is a
// doorway (or chance alignment of scattered points).
constexpr double kMaxGapM = 0.3;
constexpr std::size_t kMaxPoints = 4000;  // memory cap (oldest points go first)
constexpr double kChangedM = 0.25;        // an endpoint (or the width) moved this much: post again
constexpr double kSameLineFactor = 3.0;   // same line: within this many inlier distances
constexpr std::size_t kMaxProvenance = 16;

void check_config(const WallCorridorConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto fail = [](const std::string& what) { throw std::invalid_argument("WallCorridorConfig: " + what); };
  if (c.memory_ms <= 0) fail("memory_ms must be positive");
  if (c.fit_period_ms < 0) fail("fit_period_ms must not be negative");
  if (c.min_support < 2) fail("min_support must be at least 2, got " + std::to_string(c.min_support));
  if (!positive(c.min_length_m)) fail("min_length_m must be positive");
  if (!positive(c.inlier_distance_m)) fail("inlier_distance_m must be positive");
  if (!positive(c.max_corridor_width_m)) fail("max_corridor_width_m must be positive");
  if (!(c.parallel_tolerance_deg >= 0.0 && c.parallel_tolerance_deg < 90.0)) {
    fail("parallel_tolerance_deg must be in [0, 90)");
  }
}

// The angle between two undirected lines, in [0, pi/2].
double line_angle(const Vec2& d1, const Vec2& d2) {
  const double c = std::min(1.0, std::abs(d1.normalized().dot(d2.normalized())));
  return std::acos(c);
}

// A segment as last posted, to tell new and changed from seen.
struct Posted {
  Vec2 a{0, 0};
  Vec2 b{0, 0};
  double width = 0.0;  // corridors
  cranium::TimeMs seen_ms = 0;
};

// The posted segments still remembered. `same` says whether a found segment is one of them;
// offer() returns true when it is new or has changed since it was posted (it is then
// remembered as posted).
class PostedSegments {
 public:
  bool offer(const Vec2& a, const Vec2& b, double width, cranium::TimeMs now, double same_line_m,
             double tolerance_rad) {
    for (Posted& p : posted_) {
      if (line_angle(p.b - p.a, b - a) > tolerance_rad) continue;
      const mission::Line line{p.a, (p.b - p.a).normalized()};
      if (line.distance(a) > same_line_m || line.distance(b) > same_line_m) continue;
      // Same line; it is the same segment if their extents overlap.
      const double ta = line.direction.dot(a - p.a), tb = line.direction.dot(b - p.a);
      const double length = (p.b - p.a).norm();
      if (std::max(ta, tb) < 0.0 || std::min(ta, tb) > length) continue;
      p.seen_ms = now;
      const bool flipped = ta > tb;
      const Vec2& na = flipped ? b : a;
      const Vec2& nb = flipped ? a : b;
      if ((na - p.a).norm() <= kChangedM && (nb - p.b).norm() <= kChangedM && std::abs(width - p.width) <= kChangedM) {
        return false;
      }
      p = {na, nb, width, now};
      return true;
    }
    posted_.push_back({a, b, width, now});
    return true;
  }
  void forget_before(cranium::TimeMs t) {
    std::erase_if(posted_, [t](const Posted& p) { return p.seen_ms < t; });
  }

 private:
  std::vector<Posted> posted_;
};

struct TimedPoint {
  mission::EchoPoint point;
  cranium::TimeMs time_ms = 0;
};

std::vector<cranium::ItemId> newest_sources(std::vector<cranium::ItemId> ids) {
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  if (ids.size() > kMaxProvenance) ids.erase(ids.begin(), ids.end() - kMaxProvenance);
  return ids;
}

}  // namespace

struct WallCorridorDetector::State {
  std::deque<TimedPoint> points;  // in arrival order
  Pose2 robot;
  PostedSegments walls;
  PostedSegments corridors;
  std::optional<cranium::TimeMs> last_fit_ms;
};

WallCorridorDetector::WallCorridorDetector(WallCorridorConfig config)
    : SpecializedProcessor("wall_corridor_detector"), config_(config), state_(std::make_unique<State>()) {
  check_config(config_);
}

WallCorridorDetector::~WallCorridorDetector() = default;

cranium::Ports WallCorridorDetector::ports() const {
  return {{cranium::type_of<ObstacleComplexPercept>()},
          {},
          {cranium::type_of<WallPercept>(), cranium::type_of<CorridorPercept>()}};
}

void WallCorridorDetector::process(cranium::ProcessorContext& ctx, std::span<const cranium::ItemView> inputs) {
  State& s = *state_;
  const cranium::TimeMs now = ctx.now();
  for (const cranium::ItemView& item : mission::inputs_of<ObstacleComplexPercept>(inputs)) {
    const ObstacleComplexPercept& o = item->as<ObstacleComplexPercept>();
    for (const Vec2& p : o.points) {
      if (std::isfinite(p.x()) && std::isfinite(p.y())) {
        s.points.push_back({{o.sensed_from.to_parent(p), item->id}, mission::item_time(*item)});
      }
    }
    s.robot = o.sensed_from;
  }
  const cranium::TimeMs horizon = now - config_.memory_ms;
  while (!s.points.empty() && (s.points.front().time_ms < horizon || s.points.size() > kMaxPoints)) {
    s.points.pop_front();
  }
  s.walls.forget_before(horizon);
  s.corridors.forget_before(horizon);
  if (s.last_fit_ms && now - *s.last_fit_ms < config_.fit_period_ms) return;
  s.last_fit_ms = now;

  std::vector<mission::EchoPoint> echoes;
  echoes.reserve(s.points.size());
  for (const TimedPoint& p : s.points) echoes.push_back(p.point);
  const mission::LineFitParams params{config_.min_support, config_.min_length_m, config_.inlier_distance_m, kMaxGapM};
  const std::vector<mission::FittedSegment> walls = mission::fit_segments(echoes, params, s.robot.position());

  const double same_line = kSameLineFactor * config_.inlier_distance_m;
  const double parallel = deg_to_rad(config_.parallel_tolerance_deg);
  const Vec2 robot = s.robot.position();
  for (const mission::FittedSegment& w : walls) {
    // Right and left as the robot sees them: a is clockwise of b.
    const bool ccw = (w.a - robot).x() * (w.b - robot).y() - (w.a - robot).y() * (w.b - robot).x() >= 0.0;
    WallPercept wall;
    wall.a = OdometryPoint(ccw ? w.a : w.b);  // echo points were fitted in the odometry frame
    wall.b = OdometryPoint(ccw ? w.b : w.a);
    wall.support = w.support;
    if (!s.walls.offer(wall.a, wall.b, 0.0, now, same_line, parallel)) continue;
    cranium::PostOptions options;
    options.index = index_at(OdometryPoint(0.5 * (wall.a + wall.b)));
    options.index.add_referent(to_referent(wall.b)).add_referent(to_referent(wall.a)).set_time(now);
    options.provenance = newest_sources(w.sources);
    ctx.post(wall, std::move(options));
  }

  // Corridors: parallel walls on opposite sides of the robot, overlapping along their length.
  const Vec2 heading = unit(s.robot.theta);
  for (std::size_t i = 0; i < walls.size(); ++i) {
    for (std::size_t j = i + 1; j < walls.size(); ++j) {
      const mission::FittedSegment& w1 = walls[i];
      const mission::FittedSegment& w2 = walls[j];
      if (line_angle(w1.b - w1.a, w2.b - w2.a) > parallel) continue;
      const Vec2 d = (w1.b - w1.a).normalized();
      const Vec2 n{-d.y(), d.x()};
      const double side1 = n.dot(0.5 * (w1.a + w1.b) - robot);
      const double side2 = n.dot(0.5 * (w2.a + w2.b) - robot);
      if (side1 * side2 >= 0.0) continue;
      const double width = std::abs(side1 - side2);
      if (width > config_.max_corridor_width_m) continue;
      const auto extent = [&](const mission::FittedSegment& w) {
        const double ta = d.dot(w.a - robot), tb = d.dot(w.b - robot);
        return std::pair{std::min(ta, tb), std::max(ta, tb)};
      };
      const auto [lo1, hi1] = extent(w1);
      const auto [lo2, hi2] = extent(w2);
      const double lo = std::max(lo1, lo2), hi = std::min(hi1, hi2);
      if (hi - lo < 0.5 * config_.min_length_m) continue;
      const double middle = 0.5 * (side1 + side2);
      Vec2 near = robot + lo * d + middle * n, far = robot + hi * d + middle * n;
      if ((far - near).dot(heading) < 0.0) std::swap(near, far);  // the far end lies ahead
      CorridorPercept corridor;
      corridor.axis_a = OdometryPoint(near);
      corridor.axis_b = OdometryPoint(far);
      corridor.width_m = width;
      if (!s.corridors.offer(near, far, width, now, same_line, parallel)) continue;
      std::vector<cranium::ItemId> sources = w1.sources;
      sources.insert(sources.end(), w2.sources.begin(), w2.sources.end());
      cranium::PostOptions options;
      options.index = index_at(corridor.axis_b);
      options.index.add_referent(to_referent(near)).set_time(now);
      options.provenance = newest_sources(std::move(sources));
      ctx.post(corridor, std::move(options));
    }
  }
}

}  // namespace cera
