#pragma once
// The minimal baseline that the engine's dispatch is compared against: a mutex and a
// condition variable guarding a FIFO of std::function, run by N worker threads.
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace cranium::bench {

class BaselineQueue {
 public:
  explicit BaselineQueue(std::size_t workers);
  ~BaselineQueue();  // runs what is queued, then joins
  void push(std::function<void()> task);

 private:
  void work();
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<std::function<void()>> tasks_;
  bool stopping_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace cranium::bench
