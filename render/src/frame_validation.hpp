#pragma once
// Checks a FrameState against the model before it is queued, on the producer's thread, so that
// a bad frame is the producer's exception and not a failure of the render thread.
#include <cstddef>

#include "render/frame_state.hpp"

namespace render::detail {

struct ModelShape {
  int nq = 0;
  int nmocap = 0;
  std::size_t bumper_sites = 0;
};

// Throws std::invalid_argument with the frame's time and the first problem found.
void validate_frame(const FrameState& frame, const ModelShape& shape);

}  // namespace render::detail
