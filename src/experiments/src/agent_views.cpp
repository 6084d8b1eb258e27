#include "agent_views.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace experiments::detail {

namespace {
constexpr double kMarginM = 1.0;  // around the known region of the map
}

namespace {

// The cells to draw: the bounding box of the known cells and the points to keep, with a margin.
struct CellBox {
  int x0, y0, x1, y1;
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
};

CellBox drawn_cells(const cera::OccupancyGrid& grid, std::span<const render::Vec2> keep) {
  int x0 = grid.width(), y0 = grid.height(), x1 = -1, y1 = -1;
  const auto include = [&](int ix, int iy) {
    x0 = std::min(x0, ix), y0 = std::min(y0, iy), x1 = std::max(x1, ix), y1 = std::max(y1, iy);
  };
  for (int iy = 0; iy < grid.height(); ++iy) {
    for (int ix = 0; ix < grid.width(); ++ix) {
      if (!grid.is_unknown({ix, iy})) include(ix, iy);
    }
  }
  for (const render::Vec2& p : keep) {
    if (const std::optional<cera::GridCell> c = grid.cell_at({p.x, p.y})) include(c->ix, c->iy);
  }
  if (x1 < 0) include(grid.width() / 2, grid.height() / 2);
  const int margin = static_cast<int>(std::ceil(kMarginM / grid.resolution()));
  return {std::max(0, x0 - margin), std::max(0, y0 - margin), std::min(grid.width() - 1, x1 + margin),
          std::min(grid.height() - 1, y1 + margin)};
}

}  // namespace

render::MapGrid map_grid(const cera::OccupancyGrid& grid, std::span<const render::Vec2> keep) {
  const CellBox box = drawn_cells(grid, keep);
  render::MapGrid out;
  out.width = box.width();
  out.height = box.height();
  out.resolution = grid.resolution();
  out.origin = {grid.origin().x() + box.x0 * grid.resolution(), grid.origin().y() + box.y0 * grid.resolution()};
  out.cells.reserve(static_cast<std::size_t>(out.width) * out.height);
  for (int iy = box.y0; iy <= box.y1; ++iy) {
    for (int ix = box.x0; ix <= box.x1; ++ix) {
      const cera::GridCell c{ix, iy};
      out.cells.push_back(grid.is_unknown(c) ? std::int8_t{-1}
                                             : static_cast<std::int8_t>(std::lround(100.0 * grid.probability(c))));
    }
  }
  return out;
}

render::MapErrorGrid map_error_grid(const cera::OccupancyGrid& grid, const std::vector<MapCellVerdict>& verdicts,
                                    std::span<const render::Vec2> keep) {
  const CellBox box = drawn_cells(grid, keep);
  render::MapErrorGrid out;
  out.width = box.width();
  out.height = box.height();
  out.cells.reserve(static_cast<std::size_t>(out.width) * out.height);
  for (int iy = box.y0; iy <= box.y1; ++iy) {
    for (int ix = box.x0; ix <= box.x1; ++ix) {
      out.cells.push_back(static_cast<render::MapErrorCell>(verdicts.at(static_cast<std::size_t>(iy) * grid.width() + ix)));
    }
  }
  return out;
}

render::MapOverlay map_overlay(const cera::AgentSnapshot& s, render::MapGrid grid, std::vector<render::Vec2> path) {
  render::MapOverlay o;
  o.grid = std::move(grid);
  o.path = std::move(path);
  o.robot = render::Pose2{s.pose.x, s.pose.y, s.pose.theta};
  if (s.attention) o.attention = to_render(s.attention->target);
  for (const cera::Vec2& n : s.novelty_targets) o.novelty.push_back({to_render(n), std::nullopt});
  if (s.behavior_target) o.behavior_target = to_render(*s.behavior_target);
  return o;
}

render::OverlayText overlay_text(const cera::AgentSnapshot& s, const std::string& model) {
  render::OverlayText t;
  t.cognitive_model = model;
  t.behavior = s.current_behavior;
  t.winning_percepts = s.winners;
  for (const auto& [name, value] : s.model_state) {
    char buffer[96];
    std::snprintf(buffer, sizeof buffer, "%s%s %.2f", t.emotion.empty() ? "" : "  ", name.c_str(), value);
    t.emotion += buffer;
  }
  if (s.attention && !s.attention->reason.empty()) t.extra_lines.push_back("attention: " + s.attention->reason);
  return t;
}

}  // namespace experiments::detail
