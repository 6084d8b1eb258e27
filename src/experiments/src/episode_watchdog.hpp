#pragma once
// The watchdog on CERA cycles: a thread that times each cycle and, when one runs longer than the
// timeout, calls `on_hang` (once, on its own thread) with the cycle's simulated time. A hung
// cycle cannot be taken back from its thread: on_hang is expected to save what it can and end
// the process.
//
// What is timed is the time the watchdog itself ran to see, not the wall clock: it wakes every
// tick (a fraction of the timeout) and counts each wake-up's interval, but never more than two
// ticks of it. A stopped process (SIGTSTP, SIGSTOP, a suspended Slurm job, a frozen cgroup, a
// debugger) stops the watchdog's thread with the rest, so its stop shows as one long interval
// and counts as at most two ticks: it never trips the watchdog. A model that blocks (a sleep, a
// lock) or spins leaves the watchdog's thread running, ticking, and ends as model_hung after
// the timeout (and at most a tick more). Under a load that keeps the watchdog's thread from
// running for more than two ticks it errs the same way: later, never sooner.
//
// The watchdog's decision and the cycle's end are one hand-over, under the watchdog's lock:
// once on_hang has been called for a cycle, that cycle's cycle_ended() does not return (until
// the watchdog is destroyed), so a cycle that ends just after the timeout cannot run on beside
// the on_hang that is saving the episode as of the cycle before it.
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
  using Clock = std::chrono::steady_clock;

  // A zero timeout watches nothing (no thread).
  CycleWatchdog(std::chrono::milliseconds timeout, std::function<void(cranium::TimeMs cycle_ms)> on_hang);
  ~CycleWatchdog();
  CycleWatchdog(const CycleWatchdog&) = delete;
  CycleWatchdog& operator=(const CycleWatchdog&) = delete;

  void cycle_started(cranium::TimeMs now);  // the CERA thread, around each cycle
  // Blocks, once on_hang has been called for this cycle, until the watchdog is destroyed (on_hang
  // is expected to end the process first). Call it holding no lock that on_hang takes.
  void cycle_ended();

  // The interval between wake-ups, and the most of one interval that counts.
  static Clock::duration tick_of(std::chrono::milliseconds timeout);

 private:
  void watch();

  std::chrono::milliseconds timeout_;
  Clock::duration tick_;
  std::function<void(cranium::TimeMs)> on_hang_;
  std::mutex mutex_;
  std::condition_variable changed_;
  bool quit_ = false;                    // the only change the watch is woken for
  bool in_cycle_ = false;
  bool fired_ = false;                   // on_hang was called for the running cycle
  int held_ = 0;                         // cycle_ended() calls waiting for the end
  std::uint64_t cycle_ = 0;              // cycles started so far
  cranium::TimeMs cycle_ms_ = 0;         // the running (or last) cycle's simulated time
  Clock::time_point cycle_started_;      // and when it began
  std::thread thread_;                   // last: starts once the rest is ready
};

}  // namespace experiments::detail
