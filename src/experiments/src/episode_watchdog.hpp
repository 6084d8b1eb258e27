#pragma once
// The watchdog on CERA cycles: a thread that times each cycle on the wall clock and, when one
// runs longer than the timeout, calls `on_hang` (once, on its own thread) with the cycle's
// simulated time. A hung cycle cannot be taken back from its thread: on_hang is expected to
// save what it can and end the process.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>

#include "cranium/clock.hpp"

namespace experiments::detail {

class CycleWatchdog {
 public:
  // A zero timeout watches nothing (no thread).
  CycleWatchdog(std::chrono::milliseconds timeout, std::function<void(cranium::TimeMs cycle_ms)> on_hang);
  ~CycleWatchdog();
  CycleWatchdog(const CycleWatchdog&) = delete;
  CycleWatchdog& operator=(const CycleWatchdog&) = delete;

  void cycle_started(cranium::TimeMs now);  // the CERA thread, around each cycle
  void cycle_ended();

 private:
  void watch();

  std::chrono::milliseconds timeout_;
  std::function<void(cranium::TimeMs)> on_hang_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool in_cycle_ = false;
  bool quit_ = false;                    // the only change the watch is woken for
  cranium::TimeMs cycle_ms_ = 0;         // the running (or last) cycle's simulated time
  std::chrono::steady_clock::time_point cycle_started_;  // and when it began
  std::thread thread_;                   // last: starts once the rest is ready
};

}  // namespace experiments::detail
