// Rounds scheduling: what arrives between cycles waits in an inbox; run_cycle() applies it,
// then runs rounds (every ready processor once, on the executor) until none is ready or
// max_rounds_per_cycle is reached. A round's posts are committed at its end, in registration
// order then post order, so the outcome does not depend on the executor or its workers.
//
// A round runs on the executor's workers only when that is expected to save kParallelGainNs:
// handing tasks to another core costs a wake-up (tens of microseconds when the worker
// sleeps) and moves the tasks' data between caches, more than a few short invocations take,
// and a round takes at least as long as its longest invocation. The expectation comes from
// each processor's average invocation time, timed in shared rounds and in every
// kTimedEvery-th round (timing every invocation would cost a short one a fifth of its time);
// a timing counts for at most kMaxRise times the processor's average (which so rises by 3/4
// at most a timing), so that one descheduled invocation does not make a processor look long.
// Shared rounds are watched too: when they have stopped saving time (their invocations' time
// less their wall time, on average: a worker descheduled by a busy machine holds up the round
// it took a task of), only every kProbeEvery-th round that qualifies is shared, to see whether
// sharing pays again.
#include <algorithm>
#include <chrono>
#include <span>
#include <utility>
#include <variant>
#include <vector>

#include "workspace_core.hpp"

namespace cranium::detail {

class RoundsScheduler final : public Scheduler {
 public:
  explicit RoundsScheduler(WorkspaceCore& ws)
      : ws_(ws), processor_ns_(ws.processors_.size(), -1.0), timed_ns_(ws.processors_.size(), 0.0) {}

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

  static constexpr double kParallelGainNs = 20000.0;
  static constexpr std::uint32_t kTimedEvery = 8;
  static constexpr std::uint32_t kProbeEvery = 16;
  static constexpr double kMaxRise = 4.0;
  // Runs the round's tasks, on the executor's workers when that pays.
  void run_round(std::span<const Task> tasks);

  WorkspaceCore& ws_;
  std::vector<Entry> inbox_;          // in the order received
  std::vector<std::uint32_t> ready_;  // processors to run in the next round
  // by processor: a moving average of its invocation's time (< 0: never timed)
  std::vector<double> processor_ns_;
  double invocation_ns_ = 0.0;  // over every processor's timed invocations, for the others
  std::uint32_t rounds_run_ = 0;
  double saving_ns_ = 0.0;       // a moving average over shared rounds of the time they saved
  std::uint32_t qualified_ = 0;  // rounds that qualified while sharing did not save
  // a timed round: each task writes its own entry of timed_ns_ (timing_ is set before the
  // executor has the tasks and read back after it has finished them)
  bool timing_ = false;
  std::vector<double> timed_ns_;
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
      if (ws_.trace_.wants(kTraceDispatch)) ws_.trace_.dispatch(p.producer, activation, p.inputs);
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
  // the round's expected time on the caller alone and shared (no shorter than its longest
  // invocation)
  const std::size_t threads = std::min(ws_.executor_.worker_count(), tasks.size());
  double total = 0.0, longest = 0.0;
  for (const Task& task : tasks) {
    const double ns = processor_ns_[task.slot] >= 0.0 ? processor_ns_[task.slot] : invocation_ns_;
    total += ns;
    longest = std::max(longest, ns);
  }
  const bool parallel = threads > 1 &&
                        total - std::max(longest, total / static_cast<double>(threads)) >= kParallelGainNs &&
                        (saving_ns_ >= 0.0 || qualified_++ % kProbeEvery == 0);
  timing_ = parallel || rounds_run_++ % kTimedEvery == 0;
  struct EndTiming {
    bool& flag;
    ~EndTiming() { flag = false; }
  } end_timing{timing_};
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  if (parallel) {
    ws_.executor_.run_batch(tasks);
  } else {
    for (const Task& task : tasks) run_task(task.slot);
  }
  if (!timing_) return;
  if (parallel) {
    double work = 0.0;
    for (const Task& task : tasks) work += timed_ns_[task.slot];
    const double wall = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
    saving_ns_ += (work - wall - saving_ns_) / 4.0;
  }
  for (const Task& task : tasks) {
    double& average = processor_ns_[task.slot];
    // a timing counts for at most kMaxRise times the average: a thread descheduled mid-task
    // (a busy machine) made a short invocation look long, and rounds of it worth sharing
    const double ns = average < 0.0 ? timed_ns_[task.slot] : std::min(timed_ns_[task.slot], kMaxRise * average);
    average = average < 0.0 ? ns : average + (ns - average) / 4.0;
    invocation_ns_ += (ns - invocation_ns_) / 16.0;
  }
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
  if (timing_) timed_ns_[slot] = std::chrono::duration<double, std::nano>(Clock::now() - start).count();
}

}  // namespace cranium::detail
