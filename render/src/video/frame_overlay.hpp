#pragma once
// The OpenCV pass over a read-back frame: the text block and the robot's map inset (the GL pass
// has already drawn the 3D view and the top-down view).
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "frame_layout.hpp"
#include "render/frame_state.hpp"
#include "render/recorder.hpp"

namespace render::detail {

// The text block's lines: time, model and coverage; behavior; winning percepts; emotion; extras.
std::vector<std::string> overlay_lines(const FrameState& state);

void draw_overlays(cv::Mat& frame, const FrameState& state, const FrameLayout& layout,
                   const RecorderOptions& options);

}  // namespace render::detail
