#pragma once
// When a video frame is due: at simulated times 0, 1/fps, 2/fps, ... A producer asks once per
// physics step; frame k's time is k / fps (not a running sum), so long episodes do not drift.
#include <cstdint>

namespace render {

class FrameSchedule {
 public:
  // Throws std::invalid_argument unless fps is finite and positive.
  explicit FrameSchedule(double fps);

  // True when a frame is due at `sim_time`; at most one per call. A call that jumps over
  // several frame times yields one frame and moves on (frames are never duplicated).
  bool due(double sim_time);

  std::int64_t frames_due_so_far() const { return frames_; }
  double fps() const { return fps_; }

 private:
  double fps_;
  std::int64_t next_ = 0;    // index of the next frame
  std::int64_t frames_ = 0;
};

}  // namespace render
