#include "start_pose.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "scenario_values.hpp"

namespace experiments::detail {

namespace {

constexpr double kTruthCellM = 0.1;
constexpr double kPi = 3.14159265358979323846;

using Cell = robots::GroundTruthGrid::Cell;

// Whether every occupied cell is at least `clearance` from the centre of cell (ix, iy): the
// distance to an occupied cell is to its nearest point.
bool clear_of_walls(const robots::GroundTruthGrid& g, int ix, int iy, double clearance) {
  const int r = static_cast<int>(std::ceil(clearance / g.cell_size));
  for (int y = iy - r; y <= iy + r; ++y) {
    for (int x = ix - r; x <= ix + r; ++x) {
      if (x < 0 || y < 0 || x >= g.width || y >= g.height) return false;  // the grid's edge: no wall known
      if (g.at(x, y) != Cell::occupied) continue;
      const double dx = std::max(0.0, (std::abs(x - ix) - 0.5) * g.cell_size);
      const double dy = std::max(0.0, (std::abs(y - iy) - 0.5) * g.cell_size);
      if (std::hypot(dx, dy) < clearance) return false;
    }
  }
  return true;
}

}  // namespace

std::optional<robots::Pose2D> draw_start_pose(const robots::GroundTruthGrid& g, double clearance_m, cranium::Random& random) {
  std::vector<std::pair<int, int>> candidates;
  for (int iy = 0; iy < g.height; ++iy) {
    for (int ix = 0; ix < g.width; ++ix) {
      if (g.at(ix, iy) == Cell::reachable && clear_of_walls(g, ix, iy, clearance_m)) candidates.emplace_back(ix, iy);
    }
  }
  if (candidates.empty()) return std::nullopt;
  const auto [ix, iy] = candidates[random.below(candidates.size())];
  robots::Pose2D pose;
  // the cell's centre, rounded to a micrometre so that scenario.xml reads it plainly
  pose.x = std::round((g.origin_x + (ix + 0.5) * g.cell_size) * 1e6) / 1e6;
  pose.y = std::round((g.origin_y + (iy + 0.5) * g.cell_size) * 1e6) / 1e6;
  pose.theta = random.uniform(-kPi, kPi);
  return pose;
}

bool start_position_given(const Scenario& s) { return s.start || s.start_settings.x || s.start_settings.y; }

robots::Pose2D resolve_start(const Scenario& s, const robots::World& world) {
  robots::Pose2D base = world.default_start();
  if (s.start) {
    base = *s.start;
  } else {
    if (s.start_settings.x) base.x = *s.start_settings.x;
    if (s.start_settings.y) base.y = *s.start_settings.y;
    if (s.start_settings.theta) base.theta = *s.start_settings.theta;
  }
  if (!s.start_settings.random) {
    // The world's own start is judged with the world (a world without a room says so first).
    if (!start_position_given(s)) return base;
    try {
      world.check_start_pose(base);
    } catch (const std::exception& e) {
      throw ScenarioError(s.where("start") + ": start: " + e.what());
    }
    return base;
  }
  // Drawn from the free space reachable from the base pose, with the episode's own stream.
  const robots::GroundTruthGrid truth = world.ground_truth(base, kTruthCellM);
  cranium::Random random = cranium::Random(s.seed).stream("start_pose");
  std::optional<robots::Pose2D> pose = draw_start_pose(truth, s.start_settings.clearance_m, random);
  if (!pose) {
    throw ScenarioError(s.where("start.random") + ": start.random: no free cell reachable from (" + format_number(base.x) +
                        ", " + format_number(base.y) + ") is " + format_number(s.start_settings.clearance_m) +
                        " m from every wall (start.clearance_m); expected a start region with room for the robot");
  }
  try {
    world.check_start_pose(*pose);
  } catch (const std::exception& e) {
    throw ScenarioError(s.where("start.random") + ": start.random: the drawn pose is not free: " + e.what() +
                        " (a larger start.clearance_m keeps the robot off the walls)");
  }
  return *pose;
}

}  // namespace experiments::detail
