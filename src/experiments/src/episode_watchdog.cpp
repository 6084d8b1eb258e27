#include "episode_watchdog.hpp"

namespace experiments::detail {

CycleWatchdog::CycleWatchdog(std::chrono::milliseconds timeout, std::function<void(cranium::TimeMs)> on_hang)
    : timeout_(timeout), on_hang_(std::move(on_hang)) {
  if (timeout_.count() > 0) thread_ = std::thread([this] { watch(); });
}

CycleWatchdog::~CycleWatchdog() {
  {
    std::lock_guard lock(mutex_);
    quit_ = true;
  }
  changed_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void CycleWatchdog::cycle_started(cranium::TimeMs now) {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    in_cycle_ = true;
    ++cycle_;
    cycle_ms_ = now;
  }
  changed_.notify_all();
}

void CycleWatchdog::cycle_ended() {
  if (!thread_.joinable()) return;
  std::lock_guard lock(mutex_);
  in_cycle_ = false;  // the watch notices at its deadline: no wake-up per cycle needed
}

void CycleWatchdog::watch() {
  std::unique_lock lock(mutex_);
  while (!quit_) {
    changed_.wait(lock, [&] { return quit_ || in_cycle_; });
    if (quit_) return;
    const std::uint64_t watched = cycle_;
    const auto deadline = std::chrono::steady_clock::now() + timeout_;
    // wake when the deadline passes or a later cycle starts; a cycle that ended is let go
    changed_.wait_until(lock, deadline, [&] { return quit_ || cycle_ != watched; });
    if (quit_) return;
    if (cycle_ == watched && in_cycle_ && std::chrono::steady_clock::now() >= deadline) {
      const cranium::TimeMs at = cycle_ms_;
      lock.unlock();
      on_hang_(at);
      return;
    }
    if (cycle_ == watched) changed_.wait(lock, [&] { return quit_ || cycle_ != watched; });
  }
}

}  // namespace experiments::detail
