#include "episode_watchdog.hpp"

#include <algorithm>

namespace experiments::detail {

CycleWatchdog::Clock::duration CycleWatchdog::tick_of(std::chrono::milliseconds timeout) {
  const Clock::duration eighth = std::chrono::duration_cast<Clock::duration>(timeout) / 8;
  return std::clamp<Clock::duration>(eighth, std::chrono::milliseconds(1), std::chrono::milliseconds(250));
}

CycleWatchdog::CycleWatchdog(std::chrono::milliseconds timeout, std::function<void(cranium::TimeMs)> on_hang)
    : timeout_(timeout), tick_(tick_of(timeout)), on_hang_(std::move(on_hang)) {
  if (timeout_.count() > 0) thread_ = std::thread([this] { watch(); });
}

CycleWatchdog::~CycleWatchdog() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return held_ == 0; });  // a held cycle_ended() still uses the lock
}

// The CERA thread only notes that a cycle began and when: no wake-up per cycle (thousands a
// second in lockstep).
void CycleWatchdog::cycle_started(cranium::TimeMs now) {
  if (!thread_.joinable()) return;
  const Clock::time_point started = Clock::now();
  std::lock_guard lock(mutex_);
  in_cycle_ = true;
  ++cycle_;
  cycle_ms_ = now;
  cycle_started_ = started;
}

void CycleWatchdog::cycle_ended() {
  if (!thread_.joinable()) return;
  std::unique_lock lock(mutex_);
  if (fired_) {  // on_hang has the episode now
    ++held_;
    changed_.wait(lock, [&] { return quit_; });
    --held_;
    changed_.notify_all();
  }
  in_cycle_ = false;
}

void CycleWatchdog::watch() {
  const Clock::duration credit = 2 * tick_;  // the most one interval between wake-ups counts
  std::unique_lock lock(mutex_);
  Clock::time_point last_wake = Clock::now();
  Clock::duration seen{0};                   // the time the watch ran to see, so far
  std::uint64_t watched = 0;                 // the cycle being timed
  Clock::duration watched_from{0};           // `seen` when it began
  while (!quit_) {
    if (changed_.wait_until(lock, last_wake + tick_, [&] { return quit_; })) break;
    const Clock::time_point now = Clock::now();
    const Clock::duration seen_before = seen;
    seen += std::min(now - last_wake, credit);
    if (in_cycle_ && cycle_ != watched) {
      // begun since the last wake-up (at most a tick's worth of it counts as already run)
      watched = cycle_;
      watched_from = seen_before + std::clamp(cycle_started_ - last_wake, Clock::duration{0}, credit);
      watched_from = std::min(watched_from, seen);
    }
    last_wake = now;
    if (in_cycle_ && cycle_ == watched && seen - watched_from >= timeout_) {
      const cranium::TimeMs at = cycle_ms_;
      fired_ = true;  // decided under the lock that cycle_ended() takes: the cycle is held from here
      lock.unlock();
      on_hang_(at);
      return;
    }
  }
}

}  // namespace experiments::detail
