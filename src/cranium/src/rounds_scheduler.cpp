// Rounds scheduling: what arrives between cycles waits in an inbox; run_cycle() applies it,
// then runs rounds (every ready processor once, on the executor) until none is ready or
// max_rounds_per_cycle is reached. A round's posts are committed at its end, in registration
// order then post order, so the outcome does not depend on the executor or its workers.
//
// A round whose work is small runs on the calling thread: handing tasks to another core
// costs a wake-up (microseconds when the worker sleeps) and moves the tasks' data between
// caches, more than a few short invocations take. The scheduler keeps an average of the
// time an invocation takes and runs a round on the executor's workers when the round's
// expected work reaches kParallelRoundNs. (A round on the caller alone is timed whole; a
// shared one task by task, as its wall time would count the workers' wake-up.)
#include <algorithm>
#include <atomic>
#include <chrono>
#include <span>
#include <utility>
#include <variant>
#include <vector>

#include "workspace_core.hpp"

namespace cranium::detail {

class RoundsScheduler final : public Scheduler {
 public:
  explicit RoundsScheduler(WorkspaceCore& ws) : ws_(ws) {}

  void submit(Submission s) override { keep(Entry(std::in_place_type<Submission>, std::move(s))); }
  void command(const ContextCommand& c) override { keep(Entry(c)); }
  void command(const ParameterCommand& c) override { keep(Entry(c)); }
  void posted(ProcessorSlot&) override {}   // committed at the round's end
  void reading(ProcessorSlot&) override {}  // a round's posts are not seen before its end
  void queue_locked(ProcessorSlot& p, double, Effects&) override { ready_.push_back(p.index); }
  void input_locked(ProcessorSlot&, double, Effects&) override {}  // a round takes them all
  void requeue_locked(ProcessorSlot&, double, Effects&) override {}
  void begin_cycle_locked(TimeMs now, Effects& fx) override;
  int run_cycle_locked(std::unique_lock<std::mutex>& lock, Effects& fx, std::exception_ptr& error) override;
  void wait_idle() override {}
  void stop_locked(std::unique_lock<std::mutex>&) override {}  // nothing runs outside run_cycle()
  void run_task(std::uint32_t slot) override;

 private:
  using Entry = std::variant<Submission, ContextCommand, ParameterCommand>;
  void keep(Entry e) {
    std::lock_guard lock(ws_.mutex_);
    inbox_.push_back(std::move(e));
  }

  static constexpr double kParallelRoundNs = 20000.0;
  // Runs the round's tasks, on the executor's workers when that pays.
  void run_round(std::span<const Task> tasks);

  WorkspaceCore& ws_;
  std::vector<Entry> inbox_;          // in the order received
  std::vector<std::uint32_t> ready_;  // processors to run in the next round
  double invocation_ns_ = 0.0;        // a moving average of an invocation's time
  // a shared round: its tasks time themselves (set before the executor has the tasks, read
  // after it has finished them)
  bool timing_ = false;
  std::atomic<std::int64_t> timed_ns_{0};
};

std::unique_ptr<Scheduler> make_rounds_scheduler(WorkspaceCore& ws) {
  return std::make_unique<RoundsScheduler>(ws);
}

void RoundsScheduler::begin_cycle_locked(TimeMs now, Effects& fx) {
  std::vector<Entry> inbox = std::exchange(inbox_, {});
  for (Entry& entry : inbox) {
    if (auto* s = std::get_if<Submission>(&entry)) {
      ws_.expire_locked(now, fx);
      ws_.commit_locked(*s, now, fx);
    } else if (const auto* c = std::get_if<ContextCommand>(&entry)) {
      ws_.apply_locked(*c, now, fx);
    } else {
      ws_.apply_locked(std::get<ParameterCommand>(entry), now, fx);
    }
  }
}

int RoundsScheduler::run_cycle_locked(std::unique_lock<std::mutex>& lock, Effects& fx,
                                      std::exception_ptr& error) {
  using RunState = ProcessorSlot::RunState;
  int rounds = 0;
  std::vector<std::pair<double, std::uint32_t>> dispatched;  // (activation, slot)
  std::vector<Task> tasks;
  while (rounds < ws_.params_.max_rounds_per_cycle && !ready_.empty()) {
    const TimeMs now = ws_.clock_.now();
    dispatched.clear();
    for (const std::uint32_t slot : ready_) {
      ProcessorSlot& p = *ws_.processors_[slot];
      if (const std::optional<double> a = ws_.take_inputs_locked(p, now)) {
        p.state = RunState::running;
        dispatched.emplace_back(*a, slot);
      } else {
        p.state = RunState::idle;
      }
    }
    ready_.clear();
    if (dispatched.empty()) break;

    // dispatch order: activation, then registration order
    std::sort(dispatched.begin(), dispatched.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
    tasks.clear();
    for (const auto& [activation, slot] : dispatched) {
      const ProcessorSlot& p = *ws_.processors_[slot];
      if (ws_.trace_.wants(kTraceDispatch)) ws_.trace_.dispatch(p.processor->name(), activation, p.inputs);
      tasks.push_back(Task{this, slot, activation});
    }
    ++rounds;

    lock.unlock();
    std::exception_ptr executor_error;
    try {
      run_round(tasks);
    } catch (...) {
      executor_error = std::current_exception();  // run_task does not throw; an executor might
    }
    lock.lock();

    // commit in registration order, then by post sequence, whatever order the tasks ran in
    std::sort(dispatched.begin(), dispatched.end(),
              [](const auto& a, const auto& b) { return a.second < b.second; });
    for (const auto& entry : dispatched) ws_.processors_[entry.second]->state = RunState::idle;
    const TimeMs commit_time = ws_.clock_.now();
    for (const auto& entry : dispatched) {
      ProcessorSlot& p = *ws_.processors_[entry.second];
      if (p.error) {
        ws_.record_error_locked(p, p.error);  // its partial output is dropped
        if (!error) error = p.error;
        p.error = nullptr;
      } else {
        for (Submission& s : p.outbox) ws_.commit_locked(s, commit_time, fx);
      }
      p.outbox.clear();
      p.inputs.clear();
    }
    if (!error) error = executor_error;
    if (error) break;
  }
  return rounds;
}

void RoundsScheduler::run_round(std::span<const Task> tasks) {
  using Clock = std::chrono::steady_clock;
  const std::size_t threads = std::min(ws_.executor_.worker_count(), tasks.size());
  const auto n = static_cast<double>(tasks.size());
  double ns = 0.0;
  if (threads > 1 && invocation_ns_ * n >= kParallelRoundNs) {
    timing_ = true;
    timed_ns_.store(0, std::memory_order_relaxed);
    struct EndTiming {
      bool& flag;
      ~EndTiming() { flag = false; }
    } end_timing{timing_};
    ws_.executor_.run_batch(tasks);
    ns = static_cast<double>(timed_ns_.load(std::memory_order_relaxed)) / n;
  } else {
    const Clock::time_point start = Clock::now();
    for (const Task& task : tasks) run_task(task.slot);
    ns = std::chrono::duration<double, std::nano>(Clock::now() - start).count() / n;
  }
  invocation_ns_ += (ns - invocation_ns_) / 4.0;
}

void RoundsScheduler::run_task(std::uint32_t slot) {
  using Clock = std::chrono::steady_clock;
  ProcessorSlot& p = *ws_.processors_[slot];
  const Clock::time_point start = timing_ ? Clock::now() : Clock::time_point{};
  try {
    p.processor->process(p, p.inputs);
  } catch (...) {
    p.error = std::current_exception();
  }
  if (timing_) {
    timed_ns_.fetch_add(std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now() - start).count(),
                        std::memory_order_relaxed);
  }
}

}  // namespace cranium::detail
