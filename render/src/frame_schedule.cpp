#include "render/frame_schedule.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace render {
namespace {
// Physics time is a sum of steps; a frame time reached to within this counts as reached.
constexpr double kTimeTolerance = 1e-7;
}  // namespace

FrameSchedule::FrameSchedule(double fps) : fps_(fps) {
  if (!std::isfinite(fps) || fps <= 0.0) {
    throw std::invalid_argument("frame schedule: fps must be finite and > 0");
  }
}

bool FrameSchedule::due(double sim_time) {
  if (sim_time + kTimeTolerance < static_cast<double>(next_) / fps_) return false;
  ++frames_;
  // the next frame is the first one after sim_time, so a long step yields one frame, not many
  const auto reached = static_cast<std::int64_t>(std::floor((sim_time + kTimeTolerance) * fps_));
  next_ = std::max(next_, reached) + 1;
  return true;
}

}  // namespace render
