#pragma once
// Where things go on a video frame (image coordinates, top-left origin): the text block top
// left, the robot's map top right, the ground-truth top-down view bottom right. The GL pass and
// the OpenCV pass both read it, so the insets never overlap.
#include <opencv2/core.hpp>

namespace render::detail {

struct FrameLayout {
  cv::Rect map_inset;
  cv::Rect topdown;
  cv::Rect text;      // the text block stays inside this
  double font_scale;  // for cv::FONT_HERSHEY_SIMPLEX
};

FrameLayout frame_layout(int width, int height);

}  // namespace render::detail
