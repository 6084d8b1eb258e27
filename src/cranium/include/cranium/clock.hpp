#pragma once
// The agent's age: a clock with 1 ms resolution that the caller drives (simulation time).
#include <atomic>
#include <cmath>
#include <cstdint>

namespace cranium {

using TimeMs = std::int64_t;  // milliseconds of agent age

class AgentClock {
 public:
  TimeMs now() const { return now_.load(std::memory_order_acquire); }

  // Time never runs backwards: a t earlier than now() throws std::invalid_argument.
  void advance_to(TimeMs t);
  void advance_by(TimeMs dt) { advance_to(now() + dt); }

  // Seconds of simulated time to the clock's resolution (rounded to the nearest millisecond).
  static TimeMs from_seconds(double s) { return static_cast<TimeMs>(std::llround(s * 1000.0)); }
  static double to_seconds(TimeMs t) { return static_cast<double>(t) / 1000.0; }

 private:
  std::atomic<TimeMs> now_{0};
};

}  // namespace cranium
