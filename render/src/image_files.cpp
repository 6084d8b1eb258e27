#include "image_files.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <png.h>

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
  const auto cannot = [&path](const std::string& reason) {
    throw std::runtime_error("cannot write '" + path.string() + "': " + reason);
  };
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  switch (image.type()) {
    case CV_8UC1: png.format = PNG_FORMAT_GRAY; break;
    case CV_8UC3: png.format = PNG_FORMAT_BGR; break;
    case CV_8UC4: png.format = PNG_FORMAT_BGRA; break;
    default: cannot("pixels of type " + cv::typeToString(image.type()) + " (8-bit grey, BGR or BGRA only)");
  }
  if (image.empty()) cannot("the image is empty");
  png.width = static_cast<png_uint_32>(image.cols);
  png.height = static_cast<png_uint_32>(image.rows);
  // speed over size, as cv::imwrite (zlib level 1) did. A default episode's map.png (725 x 617)
  // took 7.4 ms and 40 KB this way, 27 ms and 42 KB without the flag, 11 ms and 78 KB through
  // cv::imwrite; coverage.png (800 x 500) 7.8 ms and 31 KB, 19 ms and 25 KB, 8.2 ms and 51 KB.
  png.flags = PNG_IMAGE_FLAG_FAST;
  const auto row_stride = static_cast<png_int_32>(image.step[0]);  // in components: 8-bit ones
  if (png_image_write_to_file(&png, path.string().c_str(), 0, image.data, row_stride, nullptr) == 0) {
    const std::string reason = png.message;  // strerror() when the file cannot be opened
    png_image_free(&png);
    cannot(reason);
  }
}

}  // namespace render::detail
