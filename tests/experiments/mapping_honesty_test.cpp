// Sensor faults cannot inflate the map: the mission layer's occupancy mapper, fed the readings
// a healthy and a faulty sonar ring take along the same path through two rooms, judged with the
// episode metrics (CoverageMeter, MapQualityMeter). A fault only takes information away, so the
// faulty robot's map covers at most what the healthy one's does, and invents no free space,
// except beside the walls: there an echo's arc (0.15 m thick) straddles the wall's face and the
// free cell in front of it, and which of the two the map ends up calling occupied depends on the
// order of the readings (the map holds free cells that an arc covers free, and occupied cells
// take the echoes they explain). A fault changes that order, so the faulty map may hold free a
// few cells beside a wall that the healthy one's extra echoes blamed (occupied, or leaning so),
// and the other way round. With the mapper of d34c282 (no bridged gaps), two dead transducers
// and the healthy ring tied at 2121 free cells with 3 cells different each way, all within
// 0.25 m of a wall. Clearing free space along no-echo readings (no_echo_free_range_m 3 m, the
// fault the issue found) fails this test by 94 checks.
#include <algorithm>
#include <cmath>
#include <string>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "cera/mission_layer.hpp"
#include "cranium/executor.hpp"
#include "cranium/random.hpp"
#include "cranium/workspace.hpp"
#include "experiments/metrics.hpp"

namespace experiments {
namespace {

using cera::Vec2;
using Cell = robots::GroundTruthGrid::Cell;

struct Box {
  double x0, y0, x1, y1;
};

// Two 4 x 3 m rooms side by side, a 0.1 m wall between them with a 1 m doorway, outer walls
// 0.1 m thick; the robot starts in the left room.
const std::vector<Box>& walls() {
  static const std::vector<Box> w = {
      {-0.1, -0.1, 8.1, 0.0}, {-0.1, 3.0, 8.1, 3.1},  // bottom, top
      {-0.1, 0.0, 0.0, 3.0},  {8.0, 0.0, 8.1, 3.0},   // left, right
      {3.95, 0.0, 4.05, 1.0}, {3.95, 2.0, 4.05, 3.0},  // the middle wall, a doorway at y in [1, 2]
  };
  return w;
}

// The nearest wall along a ray, or +infinity beyond max_range (slab intersection per box).
double cast(const Vec2& o, double heading, double max_range) {
  const Vec2 d{std::cos(heading), std::sin(heading)};
  double best = cera::kInf;
  for (const Box& b : walls()) {
    double t0 = 0.0, t1 = max_range;
    bool hit = true;
    for (int a = 0; a < 2 && hit; ++a) {
      const double lo = a == 0 ? b.x0 : b.y0, hi = a == 0 ? b.x1 : b.y1;
      const double oa = o[a], da = d[a];
      if (std::abs(da) < 1e-12) {
        hit = oa >= lo && oa <= hi;
        continue;
      }
      double ta = (lo - oa) / da, tb = (hi - oa) / da;
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      hit = t0 <= t1;
    }
    if (hit) best = std::min(best, t0);
  }
  return best;
}

// The ground truth at 0.025 m: the walls occupied, the free space flooded from the start.
robots::GroundTruthGrid truth(double cell) {
  robots::GroundTruthGrid g;
  g.cell_size = cell;
  g.origin_x = -0.5;
  g.origin_y = -0.5;
  g.width = static_cast<int>(std::lround(9.0 / cell));
  g.height = static_cast<int>(std::lround(4.1 / cell));
  g.cells.assign(static_cast<std::size_t>(g.width) * g.height, Cell::free);
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      const double x0 = g.origin_x + ix * cell, y0 = g.origin_y + iy * cell;
      for (const Box& b : walls()) {
        if (x0 < b.x1 && x0 + cell > b.x0 && y0 < b.y1 && y0 + cell > b.y0) {
          g.cells[static_cast<std::size_t>(iy) * g.width + ix] = Cell::occupied;
        }
      }
    }
  }
  std::vector<std::pair<int, int>> stack{*g.cell_of(1.0, 1.5)};
  while (!stack.empty()) {
    const auto [x, y] = stack.back();
    stack.pop_back();
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) continue;
    Cell& c = g.cells[static_cast<std::size_t>(y) * g.width + x];
    if (c != Cell::free) continue;
    c = Cell::reachable;
    ++g.reachable_count;
    for (auto [dx, dy] : {std::pair{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) stack.emplace_back(x + dx, y + dy);
  }
  return g;
}

struct Faults {
  bool enabled = true;
  double dropout = 0.0;
  std::vector<int> dead = {};  // an initializer, so that designated initializers may leave it out
};

// The robot's map after driving the path (a loop through both rooms, 0.4 m/s, one scan every
// 40 ms) with the Pioneer's sonar ring (30-degree cones of 5 rays, 0.1-5 m).
std::shared_ptr<const cera::OccupancyGrid> map_after_path(const Faults& faults) {
  cranium::AgentClock clock;
  cranium::SequentialExecutor executor;
  cranium::WorkspaceBuilder b("mission", clock, executor);
  b.accept_external<cera::SonarScanPercept>("physical").accept_external<cera::BumperComplexPercept>("physical");
  b.add(std::make_unique<cera::OccupancyMapper>());
  std::unique_ptr<cranium::Workspace> ws = b.build();
  cranium::Random random = cranium::Random(7).stream("dropout");

  static const double ring[8][3] = {{0.069, 0.136, 90},  {0.114, 0.119, 50},  {0.148, 0.078, 30},
                                    {0.166, 0.027, 10},  {0.166, -0.027, -10}, {0.148, -0.078, -30},
                                    {0.114, -0.119, -50}, {0.069, -0.136, -90}};
  const std::vector<Vec2> route = {{1.0, 1.5}, {3.0, 1.5}, {6.5, 1.5}, {6.5, 0.7}, {5.0, 2.4},
                                   {2.5, 2.4}, {0.8, 0.7}, {1.0, 1.5}};
  const Vec2 start = route.front();
  cranium::TimeMs t = 0;
  for (std::size_t leg = 0; leg + 1 < route.size(); ++leg) {
    const Vec2 a = route[leg], d = route[leg + 1] - route[leg];
    const double heading = std::atan2(d.y(), d.x());
    const int steps = static_cast<int>(std::ceil(d.norm() / (0.4 * 0.04)));
    for (int i = 0; i < steps; ++i, t += 40) {
      const Vec2 p = a + d * (static_cast<double>(i) / steps);
      const cera::Pose2 pose{p.x() - start.x(), p.y() - start.y(), heading};  // the odometry frame
      cera::SonarScanPercept scan;
      scan.sensed_from = pose;
      if (faults.enabled) {
        for (int k = 0; k < 8; ++k) {
          cera::SonarScanPercept::Reading r;
          r.transducer = k;
          r.sensor_position = cera::RobotPoint(ring[k][0], ring[k][1]);
          r.sensor_heading = cera::deg_to_rad(ring[k][2]);
          r.cone_half_angle = cera::deg_to_rad(15.0);
          r.max_range = 5.0;
          const Vec2 o = p + cera::Pose2{0, 0, heading}.to_parent(r.sensor_position);
          double range = cera::kInf;
          for (int ray = -2; ray <= 2; ++ray) range = std::min(range, cast(o, heading + r.sensor_heading + ray * r.cone_half_angle / 2, 5.0));
          const bool dropped = random.uniform() < faults.dropout;
          if (dropped || std::find(faults.dead.begin(), faults.dead.end(), k) != faults.dead.end()) range = cera::kInf;
          r.range_m = std::isfinite(range) ? std::max(range, 0.1) : cera::kInf;
          r.echo = std::isfinite(r.range_m);
          scan.readings.push_back(r);
        }
      }
      clock.advance_to(t);
      ws->post(scan);
      ws->run_cycle();
    }
  }
  const std::vector<cranium::ItemView> maps = ws->items(cranium::type_of<cera::MapPercept>());
  EXPECT_FALSE(maps.empty());
  return maps.empty() ? nullptr : maps.front()->as<cera::MapPercept>().grid;  // newest first
}

// The distance from a point to the nearest wall.
double wall_distance(const Vec2& p) {
  double best = cera::kInf;
  for (const Box& b : walls()) {
    const double dx = std::max({b.x0 - p.x(), 0.0, p.x() - b.x1}), dy = std::max({b.y0 - p.y(), 0.0, p.y() - b.y1});
    best = std::min(best, std::hypot(dx, dy));
  }
  return best;
}

// Beside a wall, within two arc thicknesses of its face, the map depends on the order of the
// readings (see the top of the file).
const double kWallBandM = 2.0 * cera::OccupancyMapperConfig{}.arc_thickness_m;

// What a map says about one reachable cell of the truth grid.
enum class Seen : char { free, occupied, unknown };

struct Score {
  double coverage;
  MapQuality quality;
  std::vector<Vec2> centres;  // the reachable cells of the truth grid (world)
  std::vector<Seen> seen;     // what the map says about each of them
  std::vector<float> log_odds;  // the map's evidence for each (0, unknown, outside the map)
  std::size_t free_in_open = 0;  // of them free, farther than kWallBandM from walls
};

Score score(const Faults& faults) {
  const robots::Pose2D start{1.0, 1.5, 0.0};
  const robots::GroundTruthGrid cells = truth(0.1);
  const CoverageMeter coverage(cells, start);
  const MapQualityMeter quality(truth(0.025), start);
  const std::shared_ptr<const cera::OccupancyGrid> map = map_after_path(faults);
  Score s{coverage.measure(*map), quality.measure(*map), {}, {}, {}, 0};
  for (int iy = 0; iy < cells.height; ++iy) {
    for (int ix = 0; ix < cells.width; ++ix) {
      if (cells.cells[static_cast<std::size_t>(iy) * cells.width + ix] != Cell::reachable) continue;
      const Vec2 w{cells.origin_x + (ix + 0.5) * cells.cell_size, cells.origin_y + (iy + 0.5) * cells.cell_size};
      const std::optional<cera::GridCell> c = map->cell_at(w - Vec2{start.x, start.y});  // the odometry frame
      const Seen seen = !c ? Seen::unknown : map->is_free(*c) ? Seen::free : map->is_occupied(*c) ? Seen::occupied : Seen::unknown;
      s.centres.push_back(w);
      s.seen.push_back(seen);
      s.log_odds.push_back(c ? map->log_odds(*c) : 0.0f);
      s.free_in_open += seen == Seen::free && wall_distance(w) > kWallBandM;
    }
  }
  return s;
}

TEST(MappingHonesty, FaultySonarsNeverCoverMoreThanHealthyOnesOnTheSamePathNorInventFreeSpace) {
  const Score healthy = score({});
  ASSERT_GT(healthy.coverage, 0.6);  // the path sees most of both rooms
  EXPECT_LT(healthy.quality.false_free_m2, 1.0);

  const Score disabled = score({.enabled = false});
  EXPECT_LE(disabled.coverage, healthy.coverage);
  EXPECT_LT(disabled.coverage, 0.5 * healthy.coverage);  // only where the body stood
  EXPECT_LT(disabled.quality.false_free_m2, 0.1);

  ASSERT_GT(healthy.free_in_open, 1000u);  // most of the rooms lie farther than the band from walls
  for (const Faults& f : {Faults{.dropout = 0.3}, Faults{.dead = {2, 5}}, Faults{.dropout = 0.6}, Faults{.dead = {1, 3, 4, 6}}}) {
    const Score s = score(f);
    SCOPED_TRACE("dropout " + std::to_string(f.dropout) + ", " + std::to_string(f.dead.size()) + " dead");
    ASSERT_EQ(s.centres.size(), healthy.centres.size());
    // A cell the faulty map covers and the healthy one does not lies beside a wall, where the
    // healthy ring's extra echoes blamed it (its evidence leans occupied, log-odds above 0,
    // wrongly: the cell is reachable): the fault took those echoes away, it added no free space.
    // Away from the walls there is no such cell.
    std::size_t in_open = 0, beside_wall_unblamed = 0;
    for (std::size_t i = 0; i < s.seen.size(); ++i) {
      if (s.seen[i] != Seen::free || healthy.seen[i] == Seen::free) continue;
      if (wall_distance(s.centres[i]) > kWallBandM) {
        ++in_open;
        ADD_FAILURE() << "free in the faulty map only, away from the walls: (" << s.centres[i].x() << ", " << s.centres[i].y() << ")";
      } else if (!(healthy.log_odds[i] > 0.0f)) {
        ++beside_wall_unblamed;
        ADD_FAILURE() << "free in the faulty map only, beside a wall the healthy ring did not blame: (" << s.centres[i].x()
                      << ", " << s.centres[i].y() << "), healthy log-odds " << healthy.log_odds[i];
      }
    }
    EXPECT_EQ(in_open + beside_wall_unblamed, 0u);
    EXPECT_LE(s.free_in_open, healthy.free_in_open);
    EXPECT_LT(s.quality.false_free_m2, 1.0);
  }
}

}  // namespace
}  // namespace experiments
