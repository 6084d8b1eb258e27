#include "png_file.hpp"

#include <stdexcept>
#include <string>

#include <png.h>

namespace test_support {
namespace {

[[noreturn]] void cannot_read(const std::filesystem::path& path, const std::string& reason) {
  throw std::runtime_error("cannot read '" + path.string() + "': " + reason);
}

// A png_image with the file's header read; the caller finishes or frees it.
png_image open_png(const std::filesystem::path& path) {
  png_image png{};
  png.version = PNG_IMAGE_VERSION;
  if (png_image_begin_read_from_file(&png, path.string().c_str()) == 0) cannot_read(path, png.message);
  return png;
}

}  // namespace

int png_channels(const std::filesystem::path& path) {
  png_image png = open_png(path);
  const int channels = static_cast<int>(PNG_IMAGE_SAMPLE_CHANNELS(png.format));
  png_image_free(&png);
  return channels;
}

cv::Mat read_png(const std::filesystem::path& path, int channels) {
  png_uint_32 format = 0;
  int type = 0;
  switch (channels) {
    case 1: format = PNG_FORMAT_GRAY; type = CV_8UC1; break;
    case 3: format = PNG_FORMAT_BGR; type = CV_8UC3; break;
    case 4: format = PNG_FORMAT_BGRA; type = CV_8UC4; break;
    default: throw std::invalid_argument("read_png: channels must be 1, 3 or 4, not " + std::to_string(channels));
  }
  png_image png = open_png(path);
  png.format = format;
  cv::Mat image(static_cast<int>(png.height), static_cast<int>(png.width), type);
  if (png_image_finish_read(&png, nullptr, image.data, static_cast<png_int_32>(image.step[0]), nullptr) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    cannot_read(path, reason);
  }
  return image;
}

}  // namespace test_support
