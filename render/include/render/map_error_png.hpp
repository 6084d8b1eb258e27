#pragma once
// map_error.png, beside map.png: each cell of the robot's map as the ground truth judges it,
// in three colours (right, false free, false occupied) over the unknown cells' grey.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "render/map_png.hpp"

namespace render {

enum class MapErrorCell : std::uint8_t { unknown, right_free, right_occupied, false_free, false_occupied };

struct MapErrorGrid {
  int width = 0;
  int height = 0;
  std::vector<MapErrorCell> cells;  // row-major, row 0 at the bottom (as MapGrid)
};

struct MapErrorStyle {
  Rgb unknown{150, 160, 175};
  Rgb right_free{200, 235, 200};    // right: greens, light for free, dark for occupied
  Rgb right_occupied{20, 110, 40};
  Rgb false_free{230, 30, 30};      // red
  Rgb false_occupied{40, 70, 230};  // blue
};

// Writes the PNG (each cell max(1, max_side_px / max(width, height)) pixels square, `banner`
// as one line of text above it) and returns its size. Throws std::invalid_argument for an
// empty grid or a cell count that is not width * height, std::runtime_error naming the file
// when it cannot be written.
ImageSize write_map_error_png(const std::filesystem::path& path, const MapErrorGrid& grid, const std::string& banner,
                              const MapPngOptions& options = {}, const MapErrorStyle& style = {});

}  // namespace render
