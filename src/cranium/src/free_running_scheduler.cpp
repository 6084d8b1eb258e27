// Free-running scheduling: posts and commands take effect at once; queued processors wait in
// a priority queue (highest activation first, first in first out among equals) and drain
// tasks on the executor (at most one per worker) run them.
//
// A drain takes the highest queued processors, up to kMaxTake and no more than its share
// ((queued + running) processors over drains), runs them one after another outside the lock,
// then, in one critical section, commits what they posted, ends their invocations and takes
// the next ones. An invocation thus costs a fraction of a lock acquisition and no executor
// traffic. After kDrainBatch invocations or kDrainSlice a drain re-submits itself when other
// tasks wait on the executor, so that other workspaces sharing it get their turn by priority.
//
// A second drain pays only when invocations take long enough: with short ones the work is
// mostly the critical section, which drains take in turn, and each turn moves the
// workspace's data to the other core's cache. The drains time their batches and judge an
// invocation's time by the last kTimings timed batches: the mean of their times per
// invocation, less the two longest. More than one drain runs at once only while it is at
// least kParallelInvocationNs, and a drain beyond that number stops at the end of its batch.
// A batch can look longer than its work (its thread descheduled by a busy machine, its data
// in the other core's cache after a drain moved), never shorter: leaving the longest out,
// such spikes do not start a second drain (a moving average of every batch did, often, with
// short invocations on two workers: each time the drains took the lock in turn and moved the
// data between caches), while batches long for their work (a mix of short and long
// invocations) still count, and invocations that have become long start it within
// kTimings - 2 timed batches. While invocations are short, one batch in kTimedBatches is
// timed (reading the clock cost as much as a short invocation), and the drain's time slice is
// judged from the last timed batch.
#include <algorithm>
#include <array>
#include <chrono>
#include <condition_variable>
#include <utility>
#include <vector>

#include "ordered_queue.hpp"
#include "spin_lock.hpp"
#include "workspace_core.hpp"

namespace cranium::detail {

class FreeRunningScheduler final : public Scheduler {
 public:
  explicit FreeRunningScheduler(WorkspaceCore& ws);

  void submit(Submission s) override;
  void command(const ContextCommand& c) override { apply(c); }
  void command(const ParameterCommand& c) override { apply(c); }
  void posted(ProcessorSlot& p) override {
    if (p.outbox.size() >= kMaxOutbox) commit_outbox(p);
  }
  void reading(ProcessorSlot& p) override { commit_outbox(p); }  // it sees its own posts
  void queue_locked(ProcessorSlot& p, double activation, Effects& fx) override {
    ++queued_;
    make_runnable_locked(p, activation, fx);
  }
  void input_locked(ProcessorSlot& p, double activation, Effects& fx) override {
    if (activation > queue_state_[p.index].activation) make_runnable_locked(p, activation, fx);
  }
  void requeue_locked(ProcessorSlot& p, double activation, Effects& fx) override {
    if (activation != queue_state_[p.index].activation) make_runnable_locked(p, activation, fx);
  }
  void begin_cycle_locked(TimeMs, Effects&) override {}
  int run_cycle_locked(std::unique_lock<std::mutex>&, Effects&, std::exception_ptr&) override { return 0; }
  void wait_idle() override;
  void stop_locked(std::unique_lock<std::mutex>& lock) override {
    idle_.wait(lock, [&] { return drains_ == 0; });
  }
  void run_task(std::uint32_t) override { run_drain(); }

 private:
  // A processor's posts are committed together when its invocation ends, or when this many
  // are waiting.
  static constexpr std::size_t kMaxOutbox = 64;
  static constexpr int kDrainBatch = 64;
  static constexpr std::chrono::milliseconds kDrainSlice{1};
  static constexpr std::size_t kMaxTake = 8;
  static constexpr double kParallelInvocationNs = 1000.0;
  static constexpr std::size_t kTimings = 8;
  static constexpr double kTimeEveryBatchNs = kParallelInvocationNs / 2;
  static constexpr unsigned kTimedBatches = 4;

  struct Runnable {
    double activation;
    std::uint64_t order;  // first in, first out among equals
    std::uint32_t slot;
    std::uint32_t ticket;
    bool operator<(const Runnable& o) const {  // runs first
      return activation > o.activation || (activation == o.activation && order < o.order);
    }
  };
  // per processor (what queueing reads and writes, four to a cache line)
  struct QueueState {
    std::uint32_t ticket = 0;  // which runnable_ entry is current (a re-queue makes a new one)
    double activation = 0.0;   // the priority it is queued with
  };

  template <class Command>
  void apply(const Command& c) {
    Effects fx;
    {
      std::lock_guard lock(ws_.mutex_);
      ws_.apply_locked(c, ws_.clock_.now(), fx);
    }
    ws_.flush(fx);
  }
  // Commits what the processor has posted so far in this invocation.
  void commit_outbox(ProcessorSlot& p);
  void make_runnable_locked(ProcessorSlot& p, double activation, Effects& fx);
  const Runnable* first_runnable_locked();  // the next processor to run, if any
  std::size_t drain_limit_locked() const {
    return invocation_ns_ >= kParallelInvocationNs ? max_drains_ : 1;
  }
  void run_drain();

  WorkspaceCore& ws_;
  std::vector<QueueState> queue_state_;  // by processor slot
  std::vector<Effects> invocation_effects_;  // by processor slot: of commits made during an invocation
  OrderedQueue<Runnable> runnable_;
  std::uint64_t order_ = 0;
  std::size_t queued_ = 0;   // processors in the queued state
  std::size_t running_ = 0;  // processors taken by drains, not yet finished
  std::size_t drains_ = 0;   // drain tasks submitted or running
  const std::size_t max_drains_;
  // an invocation's time (see the top): from the last kTimings timed batches' times per
  // invocation (timings_, the oldest at next_timing_; at first, kParallelInvocationNs)
  double invocation_ns_ = kParallelInvocationNs;
  std::array<double, kTimings> timings_{};
  std::size_t next_timing_ = 0;
  std::condition_variable idle_;  // drains_ reached 0
};

std::unique_ptr<Scheduler> make_free_running_scheduler(WorkspaceCore& ws) {
  return std::make_unique<FreeRunningScheduler>(ws);
}

FreeRunningScheduler::FreeRunningScheduler(WorkspaceCore& ws)
    : ws_(ws),
      queue_state_(ws.processors_.size()),
      invocation_effects_(ws.processors_.size()),
      max_drains_(std::max<std::size_t>(1, ws.executor_.worker_count())) {
  timings_.fill(kParallelInvocationNs);
}

void FreeRunningScheduler::submit(Submission s) {
  Effects fx;
  {
    const auto lock = lock_soon(ws_.mutex_);
    const TimeMs now = ws_.clock_.now();
    ws_.expire_locked(now, fx);
    ws_.commit_locked(s, now, fx);
  }
  ws_.flush(fx);
}

void FreeRunningScheduler::wait_idle() {
  std::unique_lock lock(ws_.mutex_);
  idle_.wait(lock, [&] { return drains_ == 0; });
}

void FreeRunningScheduler::commit_outbox(ProcessorSlot& p) {
  if (p.outbox.empty()) return;
  Effects& fx = invocation_effects_[p.index];
  {
    const auto lock = lock_soon(ws_.mutex_);
    ws_.commit_outbox_locked(p, ws_.clock_.now(), fx);
  }
  ws_.flush(fx);
}

void FreeRunningScheduler::make_runnable_locked(ProcessorSlot& p, double activation, Effects& fx) {
  QueueState& q = queue_state_[p.index];
  q.activation = activation;
  runnable_.push(Runnable{activation, order_++, p.index, ++q.ticket});
  if (drains_ < drain_limit_locked()) {
    ++drains_;
    fx.tasks.push_back(Task{this, 0, activation});
  }
}

const FreeRunningScheduler::Runnable* FreeRunningScheduler::first_runnable_locked() {
  // entries of processors no longer queued, or queued again with another priority, are stale
  return runnable_.first([&](const Runnable& r) {
    return ws_.processors_[r.slot]->state != ProcessorSlot::RunState::queued ||
           queue_state_[r.slot].ticket != r.ticket;
  });
}

void FreeRunningScheduler::run_drain() {
  using Clock = std::chrono::steady_clock;
  Clock::time_point started = Clock::now();
  Clock::time_point batch_ended = started;
  // the items and payloads that the drain's processors make and its flushes drop (see item_pool.hpp)
  ItemPool::Cache item_blocks(ws_.pool_.get());
  PayloadPool::Cache payload_blocks(ws_.pool_.payloads());
  Effects fx;  // what the critical sections leave to do outside the lock: tasks, dropped items
  std::vector<ProcessorSlot*> batch;  // the processors taken, in the order they run
  batch.reserve(kMaxTake);
  // the forwards and observers of the last batch's posts, one Effects a processor that has
  // some: what they throw has no caller to reach on a drain, so it is that processor's error,
  // as when its posts are committed during its invocation (commit_outbox)
  std::array<Effects, kMaxTake> posted;
  std::array<ProcessorSlot*, kMaxTake> posters{};
  std::size_t posters_count = 0;
  const auto pending = [&] { return !fx.empty() || posters_count > 0; };
  // carries out fx and the posts' effects, without the lock
  const auto carry_out = [&] {
    ws_.flush(fx);  // first the tasks, so that other drains start sooner
    for (std::size_t i = 0; i < posters_count; ++i) {
      try {
        ws_.flush(posted[i]);
      } catch (...) {
        const std::lock_guard error_lock(ws_.mutex_);
        ws_.record_error_locked(*posters[i], std::current_exception());
      }
    }
    posters_count = 0;
  };
  int invocations = 0;
  int next_time_check = 8;
  unsigned untimed = 0;  // batches since the last timed one (see below)
  std::unique_lock lock = lock_soon(ws_.mutex_);
  for (;;) {
    // the last batch's posts, in the order they ran, then the end of their invocations
    // (input that arrived meanwhile, from outside or from one another, queues them again)
    if (!batch.empty()) {
      const TimeMs now = ws_.clock_.now();
      for (ProcessorSlot* p : batch) {
        ws_.commit_outbox_locked(*p, now, fx);
        // (fx held no forward or observation before: the batch before's were carried out before
        // this batch ran, and each processor's are moved out here)
        if (!fx.forwards.empty() || !fx.observations.empty()) {
          Effects& mine = posted[posters_count];
          mine.forwards.swap(fx.forwards);
          mine.observations.swap(fx.observations);
          posters[posters_count++] = p;
        }
      }
      for (ProcessorSlot* p : batch) ws_.finish_locked(*p, now, fx);
      running_ -= batch.size();
      batch.clear();
    }
    if (drains_ > drain_limit_locked()) {
      // invocations have become short: one drain fewer (another one is counted, so this is
      // not the last; it leaves with nothing left to do outside the lock)
      if (!pending()) break;
      lock.unlock();
      carry_out();
      lock_soon(lock);
      continue;
    }
    const Runnable* next = ws_.closing_ ? nullptr : first_runnable_locked();
    if (next == nullptr) {
      if (!pending()) break;
      // forwards, observers and releases run outside the lock; then look again
      lock.unlock();
      carry_out();
      lock_soon(lock);
      continue;
    }
    if (invocations >= kDrainBatch || (invocations >= next_time_check && batch_ended - started > kDrainSlice)) {
      if (ws_.executor_.has_waiting_tasks()) {
        // let other work on the executor have its turn; this drain stays counted, by the task,
        // submitted last: once it is, the workspace may go when that drain ends
        const Task again{this, 0, next->activation};
        Executor& executor = ws_.executor_;
        lock.unlock();
        carry_out();
        item_blocks.release();
        payload_blocks.release();
        executor.submit(again);
        return;
      }
      invocations = 0;  // nothing else waits: carry on
      next_time_check = 8;
      started = batch_ended;
    }
    if (invocations >= next_time_check) next_time_check = invocations + 8;

    // the highest queued processors, up to this drain's share of the work in hand (what is
    // queued and what the other drains are running)
    const std::size_t drains = std::min(drain_limit_locked(), max_drains_);
    const std::size_t share = std::clamp<std::size_t>((queued_ + running_ + drains - 1) / drains, 1, kMaxTake);
    while (next != nullptr && batch.size() < share) {
      ProcessorSlot& p = *ws_.processors_[next->slot];
      runnable_.pop(next);  // (it is no longer queued: its entry would be stale from now on)
      --queued_;
      if (const std::optional<double> activation = ws_.take_inputs_locked(p, ws_.clock_.now())) {
        p.state = ProcessorSlot::RunState::running;
        if (ws_.trace_.wants(kTraceDispatch)) ws_.trace_.dispatch(p.producer, *activation, p.inputs);
        batch.push_back(&p);
        ++running_;
      } else {
        p.state = ProcessorSlot::RunState::idle;
      }
      next = first_runnable_locked();
    }
    if (batch.empty()) continue;
    // the batch is timed (two clock reads, each as long as a short invocation) every batch while
    // invocations are long enough for the reads not to matter, else every kTimedBatches-th
    const bool timed = invocation_ns_ >= kTimeEveryBatchNs || ++untimed % kTimedBatches == 0;
    lock.unlock();

    carry_out();
    const Clock::time_point batch_started = timed ? Clock::now() : Clock::time_point{};
    for (ProcessorSlot* p : batch) {
      try {
        p->processor->process(*p, p->inputs);
      } catch (...) {
        p->error = std::current_exception();
      }
      p->inputs.clear();
      ++invocations;
    }
    if (!timed) {
      lock_soon(lock);
      continue;
    }
    batch_ended = Clock::now();
    const double ns = std::chrono::duration<double, std::nano>(batch_ended - batch_started).count() /
                      static_cast<double>(batch.size());
    lock_soon(lock);
    timings_[next_timing_] = ns;
    next_timing_ = (next_timing_ + 1) % kTimings;
    // the mean without the two longest, in one pass (a sort of the eight was dearer)
    double sum = 0.0, longest = 0.0, second = 0.0;
    for (const double t : timings_) {
      sum += t;
      second = std::max(second, std::min(t, longest));
      longest = std::max(longest, t);
    }
    invocation_ns_ = (sum - longest - second) / static_cast<double>(kTimings - 2);
  }
  // fx is empty and nothing is running: the workspace may be destroyed once drains_ is 0
  item_blocks.release();
  payload_blocks.release();
  if (--drains_ == 0) idle_.notify_all();
}  // the unlock: nothing touches *this after it

}  // namespace cranium::detail
