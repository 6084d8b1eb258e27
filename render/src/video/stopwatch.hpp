#pragma once
// Milliseconds since a start time, for the per-stage timings in RecorderStats.
#include <chrono>

namespace render::detail {

inline double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace render::detail
