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

// The CERA thread only notes when its cycle began: no wake-up per cycle (thousands a second in
// lockstep). The watch sleeps until the running cycle's deadline, or for a whole timeout when no
// cycle runs (a cycle that starts meanwhile has its deadline later than that).
void CycleWatchdog::cycle_started(cranium::TimeMs now) {
  if (!thread_.joinable()) return;
  const auto started = std::chrono::steady_clock::now();
  std::lock_guard lock(mutex_);
  in_cycle_ = true;
  cycle_ms_ = now;
  cycle_started_ = started;
}

void CycleWatchdog::cycle_ended() {
  if (!thread_.joinable()) return;
  std::lock_guard lock(mutex_);
  in_cycle_ = false;
}

void CycleWatchdog::watch() {
  std::unique_lock lock(mutex_);
  while (!quit_) {
    const auto now = std::chrono::steady_clock::now();
    if (in_cycle_ && now - cycle_started_ >= timeout_) {
      const cranium::TimeMs at = cycle_ms_;
      lock.unlock();
      on_hang_(at);
      return;
    }
    changed_.wait_until(lock, in_cycle_ ? cycle_started_ + timeout_ : now + timeout_, [&] { return quit_; });
  }
}

}  // namespace experiments::detail
