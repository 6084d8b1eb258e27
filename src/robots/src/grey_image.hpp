#pragma once
// The floor plan's image as grey levels in [0, 255], row 0 at the top. PGM/PPM (P2, P3, P5,
// P6; 8 or 16 bits) are read here; PNG through MuJoCo's own texture loader (lodepng), so the
// library needs no image library of its own. Colour pixels become the mean of their channels,
// as in ROS map_server.
#include <cstdint>
#include <filesystem>
#include <vector>

namespace robots::detail {

struct GreyImage {
  int width = 0;
  int height = 0;
  std::vector<double> levels;  // row-major
};

// Throws std::runtime_error with what is wrong (without the file name; the caller adds it),
// also for an image of more than `max_pixels` pixels or a file of more than `max_bytes`,
// before allocating for it.
GreyImage read_grey_image(const std::filesystem::path& path, std::int64_t max_pixels, std::uintmax_t max_bytes);

}  // namespace robots::detail
