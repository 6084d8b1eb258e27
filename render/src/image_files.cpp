#include "image_files.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace render::detail {

std::string fixed(double value, int decimals) {
  char text[64];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

std::string coverage_label(double coverage) {
  if (std::isnan(coverage)) return "coverage n/a";
  return "coverage " + fixed(100.0 * coverage, 1) + " %";
}

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  bool written = false;
  std::string reason = "the folder is missing or not writable";
  try {
    written = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    reason = e.what();
  }
  if (!written) throw std::runtime_error("cannot write '" + path.string() + "': " + reason);
}

}  // namespace render::detail
