#include "cranium/executor.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace cranium {

void SequentialExecutor::run_batch(std::span<const Task> tasks) {
  // every task runs even when one throws, as on the pool; the first error is rethrown
  std::exception_ptr first_error;
  for (const Task& task : tasks) {
    try {
      task.owner->run_task(task.slot);
    } catch (...) {
      if (!first_error) first_error = std::current_exception();
    }
  }
  if (first_error) std::rethrow_exception(first_error);
}

namespace {

// A run_batch() call in progress: workers and the caller claim its tasks one by one.
struct Batch {
  std::span<const Task> tasks;
  std::size_t next = 0;  // the next unclaimed task
  std::size_t done = 0;
  std::exception_ptr first_error;
};

// A submitted task; ties in priority go first in, first out.
struct Queued {
  Task task;
  std::uint64_t order = 0;
};

bool runs_later(const Queued& a, const Queued& b) {
  if (a.task.priority != b.task.priority) return a.task.priority < b.task.priority;
  return a.order > b.order;
}

}  // namespace

struct ThreadPoolExecutor::State {
  std::mutex mutex;
  std::condition_variable work_ready;
  std::condition_variable batch_done;
  std::vector<Queued> queue;     // a max-heap by (priority, first in)
  std::vector<Batch*> batches;   // batches with unclaimed tasks, oldest first
  std::uint64_t submitted = 0;
  std::size_t idle_workers = 0;
  bool stopping = false;
  std::vector<std::thread> workers;

  // Claims and runs one task of the oldest open batch; the lock is held on entry and exit.
  void run_one_of(Batch& batch, std::unique_lock<std::mutex>& lock) {
    const Task& task = batch.tasks[batch.next++];
    if (batch.next == batch.tasks.size()) batches.erase(batches.begin());
    lock.unlock();
    std::exception_ptr error;
    try {
      task.owner->run_task(task.slot);
    } catch (...) {
      error = std::current_exception();
    }
    lock.lock();
    if (error && !batch.first_error) batch.first_error = error;
    if (++batch.done == batch.tasks.size()) batch_done.notify_all();
  }

  void work() {
    std::unique_lock lock(mutex);
    for (;;) {
      // batch tasks first: a caller is blocked on them
      if (!batches.empty()) {
        run_one_of(*batches.front(), lock);
        continue;
      }
      if (!queue.empty()) {
        std::pop_heap(queue.begin(), queue.end(), runs_later);
        const Task task = queue.back().task;
        queue.pop_back();
        lock.unlock();
        try {
          task.owner->run_task(task.slot);
        } catch (...) {
          // a submitted task's owner handles its own errors (Workspace does); nothing to do
        }
        lock.lock();
        continue;
      }
      if (stopping) return;
      ++idle_workers;
      work_ready.wait(lock);
      --idle_workers;
    }
  }
};

ThreadPoolExecutor::ThreadPoolExecutor(std::size_t workers) : state_(std::make_unique<State>()) {
  if (workers < 1) throw std::invalid_argument("ThreadPoolExecutor: needs at least 1 worker, got 0");
  state_->workers.reserve(workers);
  for (std::size_t i = 0; i < workers; ++i) state_->workers.emplace_back([s = state_.get()] { s->work(); });
}

ThreadPoolExecutor::~ThreadPoolExecutor() {
  {
    std::lock_guard lock(state_->mutex);
    state_->stopping = true;
  }
  state_->work_ready.notify_all();
  for (std::thread& t : state_->workers) t.join();
}

std::size_t ThreadPoolExecutor::worker_count() const { return state_->workers.size(); }

void ThreadPoolExecutor::run_batch(std::span<const Task> tasks) {
  if (tasks.empty()) return;
  Batch batch;
  batch.tasks = tasks;
  std::unique_lock lock(state_->mutex);
  state_->batches.push_back(&batch);
  // the caller takes one task itself: wake only as many workers as there are others (a wake-up
  // that finds nothing to do costs two context switches, and most rounds are one task)
  const std::size_t helpers = std::min(state_->idle_workers, tasks.size() - 1);
  for (std::size_t i = 0; i < helpers; ++i) state_->work_ready.notify_one();
  // the caller works too, so a batch finishes even when every worker is busy elsewhere
  while (batch.next < batch.tasks.size()) {
    if (state_->batches.front() == &batch) {
      state_->run_one_of(batch, lock);
    } else {
      // an older batch is open: help it first, ours comes next
      state_->run_one_of(*state_->batches.front(), lock);
    }
  }
  state_->batch_done.wait(lock, [&] { return batch.done == batch.tasks.size(); });
  lock.unlock();
  if (batch.first_error) std::rethrow_exception(batch.first_error);
}

bool ThreadPoolExecutor::submit(const Task& task) {
  {
    std::lock_guard lock(state_->mutex);
    state_->queue.push_back(Queued{task, state_->submitted++});
    std::push_heap(state_->queue.begin(), state_->queue.end(), runs_later);
    if (state_->idle_workers == 0) return true;  // a busy worker picks it up; no wake-up needed
  }
  state_->work_ready.notify_one();
  return true;
}

}  // namespace cranium
