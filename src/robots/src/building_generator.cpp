// generate_building: lay out, speckle, check that every room and doorway is reachable, and
// hand the plan over as an occupancy map.
#include "robots/building_generator.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "building_grid.hpp"

namespace robots {
namespace {

using detail::number;

PlanRect metres(const detail::CellRect& r) {
  const double res = kBuildingResolution;
  return {r.x0 * res, r.y0 * res, r.x1 * res, r.y1 * res};
}

detail::CellRect transposed(const detail::CellRect& r) { return {r.y0, r.x0, r.y1, r.x1}; }

void transpose(detail::CellPlan& plan) {
  plan.grid = plan.grid.transposed();
  std::swap(plan.start_x, plan.start_y);
  for (auto* rects : {&plan.corridors, &plan.rooms, &plan.furniture, &plan.doorways, &plan.keep_clear}) {
    for (detail::CellRect& r : *rects) r = transposed(r);
  }
}

// Every room holds a reachable pixel, and every doorway's centre is reachable.
void check_reachable(const detail::CellPlan& plan, const BuildingSpec& spec) {
  const auto reached = detail::reachable_by_disc(plan.grid, plan.start_x, plan.start_y,
                                                 kBuildingRobotRadiusM / kBuildingResolution);
  const int w = plan.grid.width();
  const auto at = [&](int x, int y) { return reached[static_cast<std::size_t>(y) * w + x]; };
  const std::string which = "building seed " + std::to_string(spec.seed) + ", " + number(spec.width_m) + " m x " +
                            number(spec.height_m) + " m, speckle " + number(spec.speckle);
  for (const detail::CellRect& room : plan.rooms) {
    bool any = false;
    for (int y = room.y0; y < room.y1 && !any; ++y) {
      for (int x = room.x0; x < room.x1 && !any; ++x) any = at(x, y);
    }
    if (!any) throw std::logic_error(which + ": a room is not reachable from the start (a generator bug)");
  }
  for (const detail::CellRect& door : plan.doorways) {
    if (!at((door.x0 + door.x1) / 2, (door.y0 + door.y1) / 2)) {
      throw std::logic_error(which + ": a doorway is not reachable from the start (a generator bug)");
    }
  }
}

OccupancyMap occupancy_map(const detail::BuildingGrid& grid, Pose2D start) {
  OccupancyMap map;
  map.resolution = kBuildingResolution;
  map.origin = Pose2D{0.0, 0.0, 0.0};
  map.width = grid.width();
  map.height = grid.height();
  map.start_pose = start;
  map.cells.resize(static_cast<std::size_t>(map.width) * map.height);
  for (int row = 0; row < map.height; ++row) {
    for (int col = 0; col < map.width; ++col) {
      map.cells[static_cast<std::size_t>(row) * map.width + col] =
          grid.occupied(col, map.height - 1 - row) ? MapCell::occupied : MapCell::free;
    }
  }
  return map;
}

}  // namespace

namespace detail {

std::string number(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

}  // namespace detail

void validate(const BuildingSpec& spec) {
  const auto side = [](const char* name, double v) {
    if (!(v >= kBuildingMinSideM && v <= kBuildingMaxSideM)) {
      throw std::invalid_argument(std::string(name) + ": expected metres in [" + number(kBuildingMinSideM) + ", " +
                                  number(kBuildingMaxSideM) + "], got " + number(v));
    }
  };
  side("width_m", spec.width_m);
  side("height_m", spec.height_m);
  if (!(spec.speckle >= 0.0 && spec.speckle <= 1.0)) {
    throw std::invalid_argument("speckle: expected a probability in [0, 1], got " + number(spec.speckle));
  }
}

BuildingPlan generate_building(const BuildingSpec& spec) {
  validate(spec);
  const int w = detail::to_pixels(spec.width_m), h = detail::to_pixels(spec.height_m);
  const cranium::Random root(spec.seed);
  cranium::Random layout_random = root.stream("building_layout");
  cranium::Random speckle_random = root.stream("building_speckle");
  // laid out along the longer side, then turned if that is y
  detail::CellPlan plan = detail::lay_out_building(std::max(w, h), std::min(w, h), layout_random);
  detail::add_speckle(plan, spec.speckle, speckle_random);
  const bool turned = h > w;
  if (turned) transpose(plan);
  check_reachable(plan, spec);

  BuildingPlan out;
  out.start = Pose2D{(plan.start_x + 0.5) * kBuildingResolution, (plan.start_y + 0.5) * kBuildingResolution,
                     turned ? std::numbers::pi / 2.0 : 0.0};
  out.map = occupancy_map(plan.grid, out.start);
  for (const auto& r : plan.corridors) out.corridors.push_back(metres(r));
  for (const auto& r : plan.rooms) out.rooms.push_back(metres(r));
  for (const auto& r : plan.furniture) out.furniture.push_back(metres(r));
  for (std::size_t i = 0; i < plan.doorways.size(); ++i) {
    out.doorways.push_back({metres(plan.doorways[i]), plan.doorway_widths[i] * kBuildingResolution});
  }
  const std::size_t boxes = merge_wall_pixels(out.map).size();
  if (boxes > kMaxMapWallBoxes) {
    throw std::invalid_argument("speckle: a " + number(spec.width_m) + " m x " + number(spec.height_m) +
                                " m building with speckle " + number(spec.speckle) + " makes " +
                                std::to_string(boxes) + " wall boxes (at most " + std::to_string(kMaxMapWallBoxes) +
                                "): expected less speckle or a smaller building");
  }
  return out;
}

}  // namespace robots
