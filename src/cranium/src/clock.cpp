#include "cranium/clock.hpp"

#include <stdexcept>
#include <string>

namespace cranium {

void AgentClock::advance_to(TimeMs t) {
  TimeMs current = now_.load(std::memory_order_acquire);
  // a compare-exchange loop keeps time monotonic even when two threads drive the clock
  do {
    if (t < current) {
      throw std::invalid_argument("AgentClock::advance_to: " + std::to_string(t) +
                                  " ms is earlier than now (" + std::to_string(current) +
                                  " ms); agent time never runs backwards");
    }
  } while (!now_.compare_exchange_weak(current, t, std::memory_order_acq_rel,
                                       std::memory_order_acquire));
}

}  // namespace cranium
