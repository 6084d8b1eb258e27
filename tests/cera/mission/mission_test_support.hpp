#pragma once
// A mission workspace for tests: the processors under test in a real CRANIUM workspace, on a
// sequential executor and a clock the test drives. Inputs are posted from outside (in the agent
// they arrive over the links from the physical layer).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "cera/mission_layer.hpp"
#include "cranium/executor.hpp"
#include "cranium/workspace.hpp"

namespace cera::test {

class MissionBench {
 public:
  explicit MissionBench(std::vector<cranium::ItemType> external, cranium::WorkspaceParams params = long_lived())
      : external_(std::move(external)), params_(params) {}

  // Items live for a minute and barely decay: tests read what was posted.
  static cranium::WorkspaceParams long_lived() {
    cranium::WorkspaceParams p;
    p.item_ttl_ms = 60000;
    p.decay_rate_per_s = 0.01;
    return p;
  }

  MissionBench& add(std::unique_ptr<cranium::SpecializedProcessor> processor) {
    processors_.push_back(std::move(processor));
    return *this;
  }

  cranium::Workspace& workspace() {
    if (!ws_) {
      cranium::WorkspaceBuilder b("mission", clock_, executor_);
      b.set_id(2).set_params(params_);
      for (cranium::ItemType t : external_) b.accept_external(t, "physical");
      for (auto& p : processors_) b.add(std::move(p));
      ws_ = b.build();
    }
    return *ws_;
  }

  template <class T>
  void post(T payload, cranium::PostOptions options = {}) {
    workspace().post(std::move(payload), std::move(options));
  }

  // Advances the clock to t and runs one cycle.
  cranium::CycleReport run_at(cranium::TimeMs t) {
    cranium::Workspace& ws = workspace();
    clock_.advance_to(t);
    return ws.run_cycle();
  }

  // Live items of T, oldest first.
  template <class T>
  std::vector<cranium::ItemView> items() {
    std::vector<cranium::ItemView> v = workspace().items(cranium::type_of<T>());
    std::reverse(v.begin(), v.end());
    return v;
  }
  template <class T>
  std::vector<T> payloads() {
    std::vector<T> out;
    for (const cranium::ItemView& v : items<T>()) out.push_back(v->template as<T>());
    return out;
  }

  cranium::TimeMs now() const { return clock_.now(); }

 private:
  std::vector<cranium::ItemType> external_;
  cranium::WorkspaceParams params_;
  std::vector<std::unique_ptr<cranium::SpecializedProcessor>> processors_;
  cranium::AgentClock clock_;
  cranium::SequentialExecutor executor_;
  std::unique_ptr<cranium::Workspace> ws_;
};

// --- the Pioneer 3DX front sonar ring (platform notes) ----------------------------------
inline SonarScanPercept::Reading sonar_reading(int transducer, double range_m) {
  static const double table[8][3] = {{0.069, 0.136, 90},  {0.114, 0.119, 50},  {0.148, 0.078, 30},
                                     {0.166, 0.027, 10},  {0.166, -0.027, -10}, {0.148, -0.078, -30},
                                     {0.114, -0.119, -50}, {0.069, -0.136, -90}};
  SonarScanPercept::Reading r;
  r.transducer = transducer;
  r.range_m = range_m;
  r.echo = std::isfinite(range_m);
  r.sensor_position = {table[transducer][0], table[transducer][1]};
  r.sensor_heading = deg_to_rad(table[transducer][2]);
  r.cone_half_angle = deg_to_rad(15.0);
  r.max_range = 5.0;
  return r;
}

inline SonarScanPercept sonar_scan(const Pose2& from, std::vector<SonarScanPercept::Reading> readings,
                                   std::uint64_t sequence = 0) {
  SonarScanPercept s;
  s.readings = std::move(readings);
  s.sensed_from = from;
  s.scan = sequence;
  return s;
}

inline ObstacleComplexPercept obstacle(std::vector<RobotPoint> points, const Pose2& from = {}) {
  ObstacleComplexPercept o;
  o.points = std::move(points);
  o.sensed_from = from;
  o.nearest_m = 0.0;
  return o;
}

inline BodyState body(const Pose2& pose, double v = 0.0, double w = 0.0, cranium::TimeMs t = 0) {
  BodyState b;
  b.pose = pose;
  b.v = v;
  b.w = w;
  b.time_ms = t;
  return b;
}

// --- maps drawn as text --------------------------------------------------------------------
// One character per cell: '#' occupied, '.' free, '?' unknown. The first row is the top
// (highest y); cell (0, 0) is the bottom-left character and its corner is `origin`.
inline OccupancyGrid draw_grid(const std::vector<std::string>& rows, Vec2 origin = {0, 0}, double resolution = 0.1) {
  const int height = static_cast<int>(rows.size());
  const int width = static_cast<int>(rows.front().size());
  OccupancyGrid grid(origin, width, height, resolution);
  for (int r = 0; r < height; ++r) {
    EXPECT_EQ(static_cast<int>(rows[r].size()), width) << "row " << r << " of the drawn map";
    for (int x = 0; x < width && x < static_cast<int>(rows[r].size()); ++x) {
      const GridCell c{x, height - 1 - r};
      if (rows[r][x] == '#') grid.add_evidence(c, 5.0f);
      if (rows[r][x] == '.') grid.add_evidence(c, -5.0f);
    }
  }
  return grid;
}

// A grid of `fill` cells ('.', '#' or '?') of the given size.
inline std::vector<std::string> blank_rows(int width, int height, char fill) {
  return std::vector<std::string>(static_cast<std::size_t>(height), std::string(static_cast<std::size_t>(width), fill));
}

// Sets a character at cell (ix, iy) of rows drawn for draw_grid.
inline void put(std::vector<std::string>& rows, int ix, int iy, char c) {
  rows[rows.size() - 1 - static_cast<std::size_t>(iy)][static_cast<std::size_t>(ix)] = c;
}

inline MapPercept map_percept(const OccupancyGrid& grid, const Pose2& robot) {
  MapPercept m;
  m.grid = std::make_shared<const OccupancyGrid>(grid);
  m.robot = robot;
  m.known_free_m2 = grid.known_free_area_m2();
  return m;
}

// Post options with a J-index at `j`, in the odometry frame (the mission workspace's).
inline cranium::PostOptions at_index(const Vec2& j, cranium::TimeMs t) {
  cranium::PostOptions o;
  o.index = index_at(OdometryPoint(j));
  o.index.set_time(t);
  return o;
}

}  // namespace cera::test
