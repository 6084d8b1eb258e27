#pragma once
// Taking the workspace's lock on the hot paths. Its critical sections last a few hundred
// nanoseconds, so when another worker holds it a short spin usually gets it sooner than
// sleeping in the kernel and being woken up (measured: with two workers, std::mutex alone
// spent a third of the time in futex calls).
#include <mutex>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#endif

namespace cranium::detail {

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  _mm_pause();
#endif
}

// Locks `lock` (which must be unlocked), spinning briefly before blocking.
inline void lock_soon(std::unique_lock<std::mutex>& lock) {
  for (int i = 0; i < 200; ++i) {
    if (lock.try_lock()) return;
    cpu_relax();
  }
  lock.lock();
}

inline std::unique_lock<std::mutex> lock_soon(std::mutex& m) {
  std::unique_lock<std::mutex> lock(m, std::defer_lock);
  lock_soon(lock);
  return lock;
}

}  // namespace cranium::detail
