#pragma once
// Draws the robot's map (MapOverlay, in its map frame) into an OpenCV image: one piece of code
// for the video's map inset and for map.png.
#include <opencv2/core.hpp>

#include "render/frame_state.hpp"
#include "render/map_style.hpp"

namespace render::detail {

cv::Scalar to_bgr(const Rgb& colour);

// Throws std::invalid_argument naming `what` and the first problem: a grid with cells and image
// both or neither filled, a size that does not match width * height, a cell outside -1..100, a
// resolution that is not > 0, non-finite coordinates.
void validate_map(const MapOverlay& map, const char* what);

// Draws `map` scaled to fit `canvas` (BGR, 8-bit) and centred in it; what lies outside the grid
// is left as it was. `map` must be valid and have a grid (width > 0).
void draw_map(cv::Mat& canvas, const MapOverlay& map, const MapStyle& style);

}  // namespace render::detail
