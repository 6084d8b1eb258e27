#pragma once
// map.png, written at the end of an episode: the robot's own map (in its map frame) with its
// path and whatever else the overlay carries, and the final coverage in a banner on top.
// Plain OpenCV drawing; needs no GL.
#include <filesystem>

#include "render/frame_state.hpp"
#include "render/map_style.hpp"

namespace render {

struct ImageSize {
  int width = 0;
  int height = 0;
  friend bool operator==(const ImageSize&, const ImageSize&) = default;
};

struct MapPngOptions {
  // Each cell becomes cell_px x cell_px pixels, cell_px = max(1, max_side_px / max(width, height)).
  int max_side_px = 800;
  int banner_px = 32;  // the coverage banner above the map
  MapStyle style;
};

// The size write_map_png gives a grid: (width * cell_px) x (height * cell_px + banner_px).
ImageSize map_png_size(const MapGrid& grid, const MapPngOptions& options = {});

// Writes the PNG and returns its size. `coverage` is a fraction in [0, 1], or NaN ("n/a").
// Throws std::invalid_argument for an empty or malformed map, a coverage outside [0, 1] or bad
// options, and std::runtime_error naming the file when it cannot be written.
ImageSize write_map_png(const std::filesystem::path& path, const MapOverlay& map, double coverage,
                        const MapPngOptions& options = {});

}  // namespace render
