#include "map_drawing.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/imgproc.hpp>

namespace render::detail {
namespace {

[[noreturn]] void reject(const char* what, const std::string& problem) {
  throw std::invalid_argument(std::string(what) + ": " + problem);
}

bool finite(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }

cv::Vec3b to_pixel(const Rgb& c) { return {c.b, c.g, c.r}; }

// Occupancy 0..100 shades from free to occupied; -1 is unknown.
cv::Vec3b cell_colour(int value, const MapStyle& style) {
  if (value < 0) return to_pixel(style.unknown);
  const double t = value / 100.0;
  const auto mix = [t](std::uint8_t a, std::uint8_t b) {
    return static_cast<std::uint8_t>(std::lround(a + t * (b - a)));
  };
  return {mix(style.free.b, style.occupied.b), mix(style.free.g, style.occupied.g),
          mix(style.free.r, style.occupied.r)};
}

// One pixel per cell, top row first (the grid's row 0 is at the bottom).
cv::Mat grid_image(const MapGrid& grid, const MapStyle& style) {
  cv::Mat image(grid.height, grid.width, CV_8UC3);
  cv::Vec3b lut[256];  // occupancy values -1..100, and grey levels 0..255
  const bool grey = !grid.image.empty();
  for (int v = 0; v < 256; ++v) {
    lut[v] = grey ? cv::Vec3b(v, v, v) : cell_colour(v <= 100 ? v : -1, style);
  }
  for (int row = 0; row < grid.height; ++row) {
    auto* out = image.ptr<cv::Vec3b>(grid.height - 1 - row);
    const std::size_t base = static_cast<std::size_t>(row) * grid.width;
    for (int col = 0; col < grid.width; ++col) {
      out[col] = grey ? lut[grid.image[base + col]]
                      : lut[static_cast<std::uint8_t>(grid.cells[base + col])];  // -1 -> 255
    }
  }
  return image;
}

// Map frame (metres) to canvas pixels.
struct MapToPixels {
  const MapGrid& grid;
  double scale;  // pixels per cell
  cv::Point2d offset;
  cv::Point operator()(const Vec2& p) const {
    const double col = (p.x - grid.origin.x) / grid.resolution;
    const double row_from_top = grid.height - (p.y - grid.origin.y) / grid.resolution;
    return {static_cast<int>(std::lround(offset.x + col * scale)),
            static_cast<int>(std::lround(offset.y + row_from_top * scale))};
  }
};

Vec2 ahead(const Vec2& p, double heading, double length) {
  return {p.x + length * std::cos(heading), p.y + length * std::sin(heading)};
}

}  // namespace

cv::Scalar to_bgr(const Rgb& colour) { return {double(colour.b), double(colour.g), double(colour.r)}; }

void validate_map(const MapOverlay& map, const char* what) {
  const MapGrid& grid = map.grid;
  if (grid.width < 0 || grid.height < 0) reject(what, "map width and height must be >= 0");
  if (grid.width > 0 || grid.height > 0) {
    if (grid.width == 0 || grid.height == 0) reject(what, "map width and height must both be > 0");
    if (!(grid.resolution > 0.0) || !std::isfinite(grid.resolution)) {
      reject(what, "map resolution must be > 0 metres per cell");
    }
    if (!finite(grid.origin)) reject(what, "map origin must be finite");
    const auto expected = static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height);
    if (grid.cells.empty() == grid.image.empty()) {
      reject(what, "give the map as cells or as an image, not " +
                       std::string(grid.cells.empty() ? "neither" : "both"));
    }
    const std::size_t given = grid.cells.empty() ? grid.image.size() : grid.cells.size();
    if (given != expected) {
      reject(what, "map has " + std::to_string(given) + " cells, expected width * height = " +
                       std::to_string(expected));
    }
    for (std::size_t i = 0; i < grid.cells.size(); ++i) {
      if (grid.cells[i] < -1 || grid.cells[i] > 100) {
        reject(what, "map cell " + std::to_string(i) + " is " + std::to_string(grid.cells[i]) +
                         ", expected -1 (unknown) or 0..100");
      }
    }
  }
  for (std::size_t i = 0; i < map.path.size(); ++i) {
    if (!finite(map.path[i])) reject(what, "path point " + std::to_string(i) + " is not finite");
  }
  if (map.robot && !(std::isfinite(map.robot->x) && std::isfinite(map.robot->y) &&
                     std::isfinite(map.robot->theta))) {
    reject(what, "robot pose is not finite");
  }
  if (map.attention && !finite(*map.attention)) reject(what, "attention point is not finite");
  if (map.behavior_target && !finite(*map.behavior_target)) reject(what, "behavior target is not finite");
  for (std::size_t i = 0; i < map.novelty.size(); ++i) {
    const NoveltyMark& n = map.novelty[i];
    if (!finite(n.position) || (n.heading && !std::isfinite(*n.heading))) {
      reject(what, "novelty mark " + std::to_string(i) + " is not finite");
    }
  }
}

void draw_map(cv::Mat& canvas, const MapOverlay& map, const MapStyle& style) {
  const MapGrid& grid = map.grid;
  const double scale = std::min(static_cast<double>(canvas.cols) / grid.width,
                                static_cast<double>(canvas.rows) / grid.height);
  const cv::Size drawn(std::max(1, static_cast<int>(grid.width * scale)),
                       std::max(1, static_cast<int>(grid.height * scale)));
  const cv::Point corner((canvas.cols - drawn.width) / 2, (canvas.rows - drawn.height) / 2);
  cv::resize(grid_image(grid, style), canvas(cv::Rect(corner, drawn)), drawn, 0, 0, cv::INTER_NEAREST);

  const MapToPixels px{grid, scale, cv::Point2d(corner.x, corner.y)};
  const double metres_per_px = grid.resolution / scale;
  const int mark_px = std::max(3, canvas.rows / 60);

  // the path, oldest first
  if (map.path.size() >= 2) {
    std::vector<cv::Point> points;
    points.reserve(map.path.size());
    for (const Vec2& p : map.path) points.push_back(px(p));
    cv::polylines(canvas, points, false, to_bgr(style.path), style.path_thickness_px, cv::LINE_AA);
  } else if (map.path.size() == 1) {
    cv::circle(canvas, px(map.path[0]), style.path_thickness_px, to_bgr(style.path), cv::FILLED);
  }

  // novelty percepts: a dot, with a short arrow along the percept's direction when it has one
  for (const NoveltyMark& n : map.novelty) {
    cv::circle(canvas, px(n.position), mark_px, to_bgr(style.novelty), cv::FILLED, cv::LINE_AA);
    if (n.heading) {
      cv::arrowedLine(canvas, px(n.position), px(ahead(n.position, *n.heading, 4 * mark_px * metres_per_px)),
                      to_bgr(style.novelty), 1, cv::LINE_AA, 0, 0.35);
    }
  }

  // the current behavior's target: a ring with a cross
  if (map.behavior_target) {
    const cv::Point t = px(*map.behavior_target);
    cv::circle(canvas, t, 2 * mark_px, to_bgr(style.target), 2, cv::LINE_AA);
    cv::drawMarker(canvas, t, to_bgr(style.target), cv::MARKER_CROSS, 2 * mark_px, 1, cv::LINE_AA);
  }

  // where attention points: an arrow from the robot (or the path's end) to the J-index's point
  std::optional<Vec2> from;
  if (map.robot) from = Vec2{map.robot->x, map.robot->y};
  else if (!map.path.empty()) from = map.path.back();
  if (map.attention && from) {
    cv::arrowedLine(canvas, px(*from), px(*map.attention), to_bgr(style.attention), 2, cv::LINE_AA, 0, 0.2);
  }

  // the robot: a disc with a heading tick
  if (map.robot) {
    const Vec2 at{map.robot->x, map.robot->y};
    cv::circle(canvas, px(at), mark_px + 1, to_bgr(style.robot), cv::FILLED, cv::LINE_AA);
    cv::line(canvas, px(at), px(ahead(at, map.robot->theta, 3 * mark_px * metres_per_px)),
             to_bgr(style.robot), 2, cv::LINE_AA);
  }
}

}  // namespace render::detail
