#include "cranium/executor.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "spin_lock.hpp"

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

// A run_batch() call in progress: the caller and the workers that join it claim its tasks
// without a lock (see run_tasks_of()).
struct Batch {
  std::span<const Task> tasks;
  std::size_t helpers_wanted = 0;       // under the pool's mutex: workers that may still join
  std::size_t threads = 1;              // that may run its tasks, the caller among them
  std::atomic<std::size_t> next{0};     // the next unclaimed task
  std::atomic<std::size_t> helping{0};  // workers that joined and have not left
  bool caller_waits = false;            // under the pool's mutex
  std::exception_ptr first_error;       // under the pool's mutex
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

// How long an idle worker keeps looking for work before it sleeps: a worker woken through the
// kernel costs several microseconds (two context switches), more than many batches' work, and
// rounds come back to back.
constexpr auto kSpinBeforeSleep = std::chrono::microseconds(50);

}  // namespace

struct ThreadPoolExecutor::State {
  std::mutex mutex;
  std::condition_variable work_ready;
  std::condition_variable batch_done;
  std::vector<Queued> queue;     // a max-heap by (priority, first in)
  std::vector<Batch*> batches;   // batches that want helpers, oldest first
  std::uint64_t submitted = 0;
  std::size_t sleeping = 0;      // workers waiting on work_ready
  // Under the mutex: by worker, whether it is spinning for work (spin_for_work()) and not yet
  // counted on to take something published; `spinners` of them. A publication counts on
  // spinners before it wakes sleepers: waking one when a spinner takes the work cost the
  // publisher a system call, and the woken worker found nothing and spun on a core that the
  // others wanted (in rounds with 2 workers, each batch wakes the worker it does not need).
  std::vector<char> spinning;
  std::size_t spinners = 0;
  std::atomic<std::uint64_t> published{0};  // raised with each batch or task made available
  std::atomic<std::size_t> waiting{0};      // queue.size(), for has_waiting_tasks()
  bool stopping = false;
  std::vector<std::thread> workers;

  // Claims and runs tasks of `batch` until none is left; returns the first error. Tasks are
  // claimed a share of what is left at a time (guided: a 1/(2 * threads) share, at least one),
  // so that the claims, each a cache line taken from the other threads, are few in a batch of
  // many short tasks, while the last claims, of one task each, keep the threads' ends together.
  static std::exception_ptr run_tasks_of(Batch& batch) {
    std::exception_ptr first;
    const std::size_t n = batch.tasks.size();
    const std::size_t divisor = 2 * batch.threads;
    std::size_t i = batch.next.load(std::memory_order_relaxed);
    for (;;) {
      std::size_t take = 0;
      do {
        if (i >= n) return first;
        take = std::max<std::size_t>(1, (n - i) / divisor);
      } while (!batch.next.compare_exchange_weak(i, i + take, std::memory_order_relaxed));
      for (const std::size_t end = i + take; i < end; ++i) {
        try {
          batch.tasks[i].owner->run_task(batch.tasks[i].slot);
        } catch (...) {
          if (!first) first = std::current_exception();
        }
      }
      i = batch.next.load(std::memory_order_relaxed);
    }
  }

  void help(Batch& batch, std::unique_lock<std::mutex>& lock) {
    if (--batch.helpers_wanted == 0) std::erase(batches, &batch);
    batch.helping.fetch_add(1, std::memory_order_relaxed);  // under the mutex, as the caller's erase
    lock.unlock();
    std::exception_ptr error = run_tasks_of(batch);
    lock.lock();
    if (error && !batch.first_error) batch.first_error = error;
    const bool caller_waits = batch.caller_waits;
    // the caller may return (and the batch go) as soon as the count reaches zero: the batch
    // is not touched after it
    batch.helping.fetch_sub(1, std::memory_order_release);
    if (caller_waits) batch_done.notify_all();
  }

  // Looks for work without the lock for a while; true when some may have been published.
  bool spin_for_work(std::uint64_t seen) {
    const auto until = std::chrono::steady_clock::now() + kSpinBeforeSleep;
    for (int i = 0;; ++i) {
      if (published.load(std::memory_order_acquire) != seen) return true;
      detail::cpu_relax();
      if (i % 64 == 63 && std::chrono::steady_clock::now() > until) return false;
    }
  }

  void work(std::size_t self) {
    std::unique_lock lock(mutex);
    for (;;) {
      // batch tasks first: a caller is blocked on them
      if (!batches.empty()) {
        help(*batches.front(), lock);
        continue;
      }
      if (!queue.empty()) {
        std::pop_heap(queue.begin(), queue.end(), runs_later);
        const Task task = queue.back().task;
        queue.pop_back();
        waiting.store(queue.size(), std::memory_order_relaxed);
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
      const std::uint64_t seen = published.load(std::memory_order_acquire);
      spinning[self] = 1;
      ++spinners;
      lock.unlock();
      const bool maybe = spin_for_work(seen);
      lock.lock();
      // not counted on by a publication (its work, if any, is taken by whoever comes first:
      // each worker looks again under the mutex before it sleeps)
      if (spinning[self]) {
        spinning[self] = 0;
        --spinners;
      }
      if (maybe || !batches.empty() || !queue.empty() || stopping) continue;
      ++sleeping;
      work_ready.wait(lock);
      --sleeping;
    }
  }

  // Under the lock: something new for n workers; counts on spinning ones first, then wakes
  // sleeping ones for the rest.
  void publish_locked(std::size_t n) {
    published.fetch_add(1, std::memory_order_release);
    for (std::size_t w = 0; w < spinning.size() && n > 0 && spinners > 0; ++w) {
      if (!spinning[w]) continue;
      spinning[w] = 0;
      --spinners;
      --n;
    }
    for (std::size_t i = 0; i < n && i < sleeping; ++i) work_ready.notify_one();
  }
};

ThreadPoolExecutor::ThreadPoolExecutor(std::size_t workers) : state_(std::make_unique<State>()) {
  if (workers < 1) throw std::invalid_argument("ThreadPoolExecutor: needs at least 1 worker, got 0");
  state_->workers.reserve(workers);
  state_->spinning.assign(workers, 0);
  for (std::size_t i = 0; i < workers; ++i) state_->workers.emplace_back([s = state_.get(), i] { s->work(i); });
}

ThreadPoolExecutor::~ThreadPoolExecutor() {
  {
    std::lock_guard lock(state_->mutex);
    state_->stopping = true;
    state_->publish_locked(state_->workers.size());
  }
  state_->work_ready.notify_all();
  for (std::thread& t : state_->workers) t.join();
}

std::size_t ThreadPoolExecutor::worker_count() const { return state_->workers.size(); }

void ThreadPoolExecutor::run_batch(std::span<const Task> tasks) {
  if (tasks.empty()) return;
  Batch batch;
  batch.tasks = tasks;
  // the caller is one of the worker_count() threads that run a batch
  const std::size_t helpers = std::min(state_->workers.size(), tasks.size()) - 1;
  batch.helpers_wanted = helpers;
  batch.threads = helpers + 1;
  if (helpers > 0) {
    std::lock_guard lock(state_->mutex);
    state_->batches.push_back(&batch);
    state_->publish_locked(helpers);
  }
  std::exception_ptr error = State::run_tasks_of(batch);
  if (helpers > 0) {
    {
      std::lock_guard lock(state_->mutex);
      std::erase(state_->batches, &batch);  // no worker joins from now on
    }
    // the helpers are finishing their last tasks: usually a moment, so spin first
    const auto until = std::chrono::steady_clock::now() + kSpinBeforeSleep;
    for (int i = 0; batch.helping.load(std::memory_order_acquire) > 0; ++i) {
      detail::cpu_relax();
      if (i % 64 == 63 && std::chrono::steady_clock::now() > until) {
        // a helper leaves under the mutex, so it sees caller_waits or has left before
        std::unique_lock lock(state_->mutex);
        batch.caller_waits = true;
        state_->batch_done.wait(lock, [&] { return batch.helping.load(std::memory_order_acquire) == 0; });
        break;
      }
    }
    // a helper's error was stored before it left (its release, which the loads above saw)
    if (!error) error = batch.first_error;
  }
  if (error) std::rethrow_exception(error);
}

bool ThreadPoolExecutor::submit(const Task& task) {
  std::lock_guard lock(state_->mutex);
  state_->queue.push_back(Queued{task, state_->submitted++});
  std::push_heap(state_->queue.begin(), state_->queue.end(), runs_later);
  state_->waiting.store(state_->queue.size(), std::memory_order_relaxed);
  state_->publish_locked(1);  // a spinning worker picks it up without a wake-up
  return true;
}

bool ThreadPoolExecutor::has_waiting_tasks() const {
  return state_->waiting.load(std::memory_order_relaxed) > 0;
}

}  // namespace cranium
