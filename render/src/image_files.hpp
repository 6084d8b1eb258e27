#pragma once
// Small helpers shared by the end-of-episode images and the video overlay.
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

namespace render::detail {

// "coverage 72.4 %", or "coverage n/a" for NaN.
std::string coverage_label(double coverage);

// `value` with `decimals` digits after the point.
std::string fixed(double value, int decimals);

// Writes `image` (8-bit grey, BGR or BGRA; any row stride) as PNG through libpng; throws
// std::runtime_error with one line naming the file when it cannot.
void write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace render::detail
