#include "frame_layout.hpp"

#include <algorithm>
#include <cmath>

namespace render::detail {

FrameLayout frame_layout(int width, int height) {
  const int margin = std::max(3, height / 80);
  const int inset_w = static_cast<int>(std::lround(0.30 * width));
  const int map_h = static_cast<int>(std::lround(0.38 * height));
  const int topdown_h = static_cast<int>(std::lround(0.30 * height));
  FrameLayout layout;
  layout.map_inset = cv::Rect(width - inset_w - margin, margin, inset_w, map_h);
  layout.topdown = cv::Rect(width - inset_w - margin, height - topdown_h - margin, inset_w, topdown_h);
  layout.text = cv::Rect(margin, margin, std::max(1, width - inset_w - 3 * margin), height / 2);
  layout.font_scale = std::clamp(0.42 * height / 480.0, 0.3, 1.2);
  return layout;
}

}  // namespace render::detail
