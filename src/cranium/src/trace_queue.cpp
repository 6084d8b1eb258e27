#include "cranium/trace_queue.hpp"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <stdexcept>

#include "cranium/json_writer.hpp"
#include "trace_records.hpp"

namespace cranium {

namespace {
// run() is woken when this many lines wait: one wake-up (a system call) per batch, not per
// line; a smaller queue wakes it when half full, before its writers find it full
constexpr std::size_t kBatch = 256;
}  // namespace

struct TraceQueue::State {
  State(TraceSink& o, std::size_t c) : out(o), capacity(c), wake_at(std::clamp<std::size_t>(c / 2, 1, kBatch)) {}

  TraceSink& out;
  const std::size_t capacity;
  const std::size_t wake_at;  // lines waiting that wake run()

  std::mutex mutex;              // guards what follows, up to `formatting`
  std::condition_variable wake;  // for run(): a batch waits, or the queue is closed
  detail::TraceRecords waiting;  // written, not yet taken for formatting
  bool closed = false;
  int sleepers = 0;              // run()s waiting on wake
  bool woken = false;            // wake notified since the waiting lines were last taken
  std::optional<std::string> error;
  std::atomic<bool> failed{false};

  // Held by whoever formats, from taking the waiting lines until they are in `out`: batches
  // are taken and written one at a time, so the lines reach `out` in order.
  std::mutex formatting;
  detail::TraceRecords batch;    // under formatting; its storage is swapped back into `waiting`
  JsonWriter line;               // under formatting

  void fail(std::string what) {
    std::lock_guard lock(mutex);
    if (!error) error = std::move(what);
    failed.store(true);
  }

  // The caller holds `formatting`.
  void format_waiting() {
    {
      std::lock_guard lock(mutex);
      batch.swap(waiting);
      // A notified run() that finds the lines taken (a writer formatted a full queue, or a
      // flush did) sleeps again: the next batch must wake it anew.
      woken = false;
    }
    if (!failed.load()) {
      try {
        batch.write_to(out, line);
      } catch (const std::exception& e) {
        fail(e.what());
      } catch (...) {
        fail("an exception not derived from std::exception");
      }
    }
    batch.clear();  // the items the posts kept are let go here, outside the queue's lock
  }

  // After a line was added (the lock held): wakes run() for a whole batch; a full queue is
  // formatted by its writer.
  void added(std::unique_lock<std::mutex>& lock) {
    const std::size_t n = waiting.size();
    if (n >= capacity) {
      lock.unlock();
      std::lock_guard f(formatting);
      format_waiting();
    } else if (n >= wake_at && sleepers > 0 && !woken) {
      woken = true;
      wake.notify_one();
    }
  }
};

TraceQueue::TraceQueue(TraceSink& out, std::size_t capacity)
    : state_(capacity > 0 ? std::make_unique<State>(out, capacity)
                          : throw std::invalid_argument("TraceQueue: capacity must be at least 1")) {}

TraceQueue::~TraceQueue() {
  try {
    close();
  } catch (...) {  // a lock that failed: nothing to tell it to
  }
}

void TraceQueue::write_line(std::string_view json_object) {
  State& s = *state_;
  std::unique_lock lock(s.mutex);
  if (s.closed || s.failed.load()) return;
  s.waiting.line(json_object);
  s.added(lock);
}

detail::TraceRecords* TraceQueue::begin_records() {
  State& s = *state_;
  s.mutex.lock();
  if (s.closed || s.failed.load()) {
    s.mutex.unlock();
    return nullptr;
  }
  return &s.waiting;
}

void TraceQueue::end_records() {
  std::unique_lock lock(state_->mutex, std::adopt_lock);
  state_->added(lock);
}

void TraceQueue::flush() {
  State& s = *state_;
  std::lock_guard f(s.formatting);
  s.format_waiting();
  if (s.failed.load()) throw std::runtime_error(*error());
  s.out.flush();
}

void TraceQueue::run() {
  State& s = *state_;
  for (;;) {
    {
      std::unique_lock lock(s.mutex);
      ++s.sleepers;
      s.wake.wait(lock, [&] { return s.closed || s.waiting.size() >= s.wake_at; });
      --s.sleepers;
      s.woken = false;
      if (s.closed) return;  // close() formats what waits
    }
    std::lock_guard f(s.formatting);
    s.format_waiting();
  }
}

void TraceQueue::close() {
  State& s = *state_;
  {
    std::lock_guard lock(s.mutex);
    s.closed = true;
  }
  s.wake.notify_all();
  std::lock_guard f(s.formatting);
  s.format_waiting();
}

std::optional<std::string> TraceQueue::error() const {
  std::lock_guard lock(state_->mutex);
  return state_->error;
}

bool TraceQueue::failed() const { return state_->failed.load(); }

}  // namespace cranium
