#pragma once
// The agent's snapshot as the render module draws it: the robot's own map (odometry frame)
// with its path, attention, novelty and behavior target, and the video's text lines. Shared by
// the video's map inset and map.png.
#include <span>
#include <string>
#include <vector>

#include "cera/agent.hpp"
#include "cera/occupancy_grid.hpp"
#include "experiments/metrics.hpp"
#include "render/frame_state.hpp"
#include "render/map_error_png.hpp"

namespace experiments::detail {

inline render::Vec2 to_render(const cera::Vec2& v) { return {v.x(), v.y()}; }

// The map cropped to what the robot knows (and `keep` points), with a margin: occupancy
// 0..100 where the grid classifies a cell free or occupied, -1 where unknown.
render::MapGrid map_grid(const cera::OccupancyGrid& grid, std::span<const render::Vec2> keep);

// The map's verdicts (MapQualityMeter::measure) over the same cells as map_grid draws.
render::MapErrorGrid map_error_grid(const cera::OccupancyGrid& grid, const std::vector<MapCellVerdict>& verdicts,
                                    std::span<const render::Vec2> keep);
// The two enumerations name the same verdicts in the same order.
static_assert(static_cast<int>(MapCellVerdict::false_occupied) == static_cast<int>(render::MapErrorCell::false_occupied));

render::MapOverlay map_overlay(const cera::AgentSnapshot& snapshot, render::MapGrid grid,
                               std::vector<render::Vec2> path);

render::OverlayText overlay_text(const cera::AgentSnapshot& snapshot, const std::string& model);

}  // namespace experiments::detail
