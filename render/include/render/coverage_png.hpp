#pragma once
// coverage.png, written at the end of an episode: coverage of the reachable free area against
// simulated time, with axes, ticks and labels. Plain OpenCV drawing; needs no GL.
#include <filesystem>
#include <span>
#include <string>

#include "render/map_style.hpp"

namespace render {

struct CoverageSample {
  double time_s = 0.0;
  double coverage = 0.0;  // fraction in [0, 1]
};

struct CoveragePngOptions {
  int width = 800;
  int height = 500;
  std::string title = "Coverage of the reachable free area";
  Rgb line{30, 110, 250};
};

// Throws std::invalid_argument for no samples, times that are not finite or go backwards,
// coverages outside [0, 1] (each naming the sample's index) or an image smaller than 200 x 150;
// std::runtime_error naming the file when it cannot be written.
void write_coverage_png(const std::filesystem::path& path, std::span<const CoverageSample> samples,
                        const CoveragePngOptions& options = {});

}  // namespace render
