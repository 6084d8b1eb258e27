#pragma once
// Counting pixels by colour in rendered frames (BGR).
#include <opencv2/core.hpp>

#include "render/map_style.hpp"

namespace render::testing {

// Pixels matching `test(b, g, r)`.
template <typename Test>
int count_pixels(const cv::Mat& image, Test test) {
  int count = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec3b p = image.at<cv::Vec3b>(y, x);
      count += test(int(p[0]), int(p[1]), int(p[2])) ? 1 : 0;
    }
  }
  return count;
}

// The robot's chassis: red well above green and blue.
inline int reddish_pixels(const cv::Mat& image) {
  return count_pixels(image, [](int b, int g, int r) { return r > g + 60 && r > b + 60; });
}

// A style colour as the pixel OpenCV reads back from a PNG.
inline cv::Vec3b bgr(const Rgb& c) { return {c.b, c.g, c.r}; }

}  // namespace render::testing
