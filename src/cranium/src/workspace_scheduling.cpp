// Scheduling processors: pending input, processor activation, rounds and free running.
//
// A processor is idle, queued (waiting to run) or running. New input makes an idle processor
// queued when the input's activation reaches processor_threshold (its activation is the
// highest among its pending input, and input below the threshold cannot have queued it, so
// the new item decides). Commands can raise pending input, so they re-examine every idle
// processor. A processor that gets input while it runs is re-examined when it finishes, so it
// never runs on two threads at once.
//
// Free running keeps the queued processors in a priority queue of the workspace (highest
// activation first, first in first out among equals) and at most one drain task per worker
// in the executor. A drain takes the highest queued processors, up to kMaxTake and no more
// than its share ((queued + running) processors over drains), runs them one after another outside the
// lock, then, in one critical section, commits what they posted, ends their invocations and
// takes the next ones. An invocation thus costs a fraction of a lock acquisition and no
// executor traffic. After kDrainBatch invocations or kDrainSlice a drain re-submits itself,
// so that other workspaces sharing the executor get their turn by priority.
#include <algorithm>
#include <chrono>
#include <limits>
#include <utility>

#include "activation.hpp"
#include "spin_lock.hpp"
#include "workspace_core.hpp"

namespace cranium::detail {

namespace {
constexpr std::uint32_t kDrainSlot = std::numeric_limits<std::uint32_t>::max();
constexpr int kDrainBatch = 64;
constexpr auto kDrainSlice = std::chrono::milliseconds(1);
constexpr std::size_t kMaxTake = 8;
}  // namespace

void WorkspaceCore::offer_locked(std::uint32_t processor, ItemRef item, double activation,
                                 Effects& fx) {
  ProcessorSlot& p = *processors_[processor];
  p.pending.push_back(item);
  if (p.pending.size() >= p.compact_pending_at) {
    // input of a processor kept under threshold: forget what has gone from the workspace
    std::erase_if(p.pending, [&](ItemRef r) { return store_.get(r) == nullptr; });
    p.compact_pending_at = std::max<std::size_t>(16, 2 * p.pending.size());
  }
  if (activation < params_.processor_threshold) return;
  if (p.state == ProcessorSlot::RunState::idle) {
    schedule_locked(p, activation, fx);
  } else if (p.state == ProcessorSlot::RunState::queued && scheduling_ == Scheduling::free_running &&
             activation > p.queued_activation) {
    make_runnable_locked(p, activation, fx);  // its priority rises; the old entry goes stale
  }
}

void WorkspaceCore::schedule_locked(ProcessorSlot& p, double activation, Effects& fx) {
  if (closing_) return;
  p.state = ProcessorSlot::RunState::queued;
  if (scheduling_ == Scheduling::rounds) {
    ready_.push_back(p.index);
  } else {
    ++queued_;
    make_runnable_locked(p, activation, fx);
  }
}

void WorkspaceCore::make_runnable_locked(ProcessorSlot& p, double activation, Effects& fx) {
  p.queued_activation = activation;
  runnable_.push(Runnable{activation, runnable_order_++, p.index, ++p.ticket});
  if (drains_ < max_drains_) {
    ++drains_;
    fx.tasks.push_back(Task{this, kDrainSlot, activation});
  }
}

void WorkspaceCore::reschedule_all_locked(TimeMs now, Effects& fx) {
  for (const auto& slot : processors_) {
    ProcessorSlot& p = *slot;
    if (p.pending.empty()) continue;
    if (p.state == ProcessorSlot::RunState::running) continue;  // examined when it finishes
    const double a = pending_activation_locked(p, now);
    if (p.pending.empty()) continue;
    if (p.state == ProcessorSlot::RunState::idle) {
      if (a >= params_.processor_threshold) schedule_locked(p, a, fx);
    } else if (scheduling_ == Scheduling::free_running && a != p.queued_activation) {
      make_runnable_locked(p, a, fx);  // re-prioritised; the old entry goes stale
    }
  }
}

double WorkspaceCore::pending_activation_locked(ProcessorSlot& p, TimeMs now) {
  double best = 0.0;
  std::erase_if(p.pending, [&](ItemRef r) {
    const StoredItem* s = store_.get(r);
    if (s == nullptr || s->expires_ms <= now) return true;
    best = std::max(best, activation_locked(*s, now));
    return false;
  });
  return best;
}

std::optional<double> WorkspaceCore::take_inputs_locked(ProcessorSlot& p, TimeMs now) {
  p.inputs.clear();
  if (p.pending.size() == 1) {
    // the common case, the same rules without the sort and the searches
    const StoredItem* s = store_.get(p.pending.front());
    if (s == nullptr || s->expires_ms <= now) {
      p.pending.clear();
      return std::nullopt;
    }
    const double a = activation_locked(*s, now);
    if (a < params_.processor_threshold) return std::nullopt;  // stays pending
    p.pending.clear();
    if (a < params_.item_threshold) {
      ++stats_.below_threshold;
      return std::nullopt;
    }
    p.inputs.push_back(ItemView{s->item, a});
    ++stats_.invocations;
    ++stats_.delivered;
    return a;
  }
  double best = 0.0;
  std::erase_if(p.pending, [&](ItemRef r) {
    const StoredItem* s = store_.get(r);
    if (s == nullptr || s->expires_ms <= now) return true;
    const double a = activation_locked(*s, now);
    best = std::max(best, a);
    p.inputs.push_back(ItemView{s->item, a});
    return false;
  });
  if (p.inputs.empty() || best < params_.processor_threshold) {
    p.inputs.clear();  // not scheduled: the input stays pending for a later command to raise
    return std::nullopt;
  }
  p.pending.clear();
  // highest activation first, ties oldest first; what is under item_threshold is not handed over
  if (p.inputs.size() > 1) {
    std::sort(p.inputs.begin(), p.inputs.end(), [](const ItemView& a, const ItemView& b) {
      return a.activation > b.activation || (a.activation == b.activation && a->id < b->id);
    });
  }
  const auto below = std::find_if(p.inputs.begin(), p.inputs.end(), [&](const ItemView& v) {
    return v.activation < params_.item_threshold;
  });
  stats_.below_threshold += static_cast<std::uint64_t>(p.inputs.end() - below);
  p.inputs.erase(below, p.inputs.end());
  if (p.inputs.empty()) return std::nullopt;
  ++stats_.invocations;
  stats_.delivered += p.inputs.size();
  return best;
}

void WorkspaceCore::record_error_locked(ProcessorSlot& p, std::exception_ptr error) {
  ++stats_.processor_errors;
  if (trace_.wants(kTraceError)) trace_.error(p.processor->name(), describe_exception(error));
}

void WorkspaceCore::run_task(std::uint32_t slot) {
  if (slot == kDrainSlot) run_drain();
  else run_round_task(*processors_[slot]);
}

// --- rounds -----------------------------------------------------------------------------

int WorkspaceCore::run_rounds(std::unique_lock<std::mutex>& lock, Effects& fx,
                              std::exception_ptr& error) {
  using RunState = ProcessorSlot::RunState;
  int rounds = 0;
  std::vector<std::pair<double, std::uint32_t>> dispatched;  // (activation, slot)
  std::vector<Task> tasks;
  while (rounds < params_.max_rounds_per_cycle && !ready_.empty()) {
    const TimeMs now = clock_.now();
    dispatched.clear();
    for (const std::uint32_t slot : ready_) {
      ProcessorSlot& p = *processors_[slot];
      if (const std::optional<double> a = take_inputs_locked(p, now)) {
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
      const ProcessorSlot& p = *processors_[slot];
      if (trace_.wants(kTraceDispatch)) trace_.dispatch(p.processor->name(), activation, p.inputs);
      tasks.push_back(Task{this, slot, activation});
    }
    ++rounds;

    lock.unlock();
    std::exception_ptr executor_error;
    try {
      executor_.run_batch(tasks);
    } catch (...) {
      executor_error = std::current_exception();  // run_task does not throw; an executor might
    }
    lock.lock();

    // commit in registration order, then by post sequence, whatever order the tasks ran in
    std::sort(dispatched.begin(), dispatched.end(),
              [](const auto& a, const auto& b) { return a.second < b.second; });
    for (const auto& entry : dispatched) processors_[entry.second]->state = RunState::idle;
    const TimeMs commit_time = clock_.now();
    for (const auto& entry : dispatched) {
      ProcessorSlot& p = *processors_[entry.second];
      if (p.error) {
        record_error_locked(p, p.error);  // its partial output is dropped
        if (!error) error = p.error;
        p.error = nullptr;
      } else {
        for (Submission& s : p.outbox) commit_locked(s, commit_time, fx);
      }
      p.outbox.clear();
      p.inputs.clear();
    }
    if (!error) error = executor_error;
    if (error) break;
  }
  return rounds;
}

void WorkspaceCore::run_round_task(ProcessorSlot& p) {
  try {
    p.processor->process(p, p.inputs);
  } catch (...) {
    p.error = std::current_exception();
  }
}

// --- free running -----------------------------------------------------------------------

void WorkspaceCore::finish_locked(ProcessorSlot& p, std::exception_ptr error, TimeMs now,
                                  Effects& fx) {
  if (error) record_error_locked(p, error);
  p.state = ProcessorSlot::RunState::idle;
  // input that arrived while it ran: queue it again
  if (!p.pending.empty()) {
    const double a = pending_activation_locked(p, now);
    if (!p.pending.empty() && a >= params_.processor_threshold) schedule_locked(p, a, fx);
  }
}

const WorkspaceCore::Runnable* WorkspaceCore::first_runnable_locked() {
  // entries of processors no longer queued, or queued again with another priority, are stale
  return runnable_.first([&](const Runnable& r) {
    const ProcessorSlot& q = *processors_[r.slot];
    return q.state != ProcessorSlot::RunState::queued || q.ticket != r.ticket;
  });
}

void WorkspaceCore::run_drain() {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point started = Clock::now();
  Effects fx;  // what the critical sections leave to do outside the lock
  std::vector<ProcessorSlot*> batch;  // the processors taken, in the order they run
  batch.reserve(kMaxTake);
  int invocations = 0;
  int next_time_check = 8;
  std::unique_lock lock = lock_soon(mutex_);
  for (;;) {
    // the last batch's posts, in the order they ran, then the end of their invocations
    // (input that arrived meanwhile, from outside or from one another, queues them again)
    if (!batch.empty()) {
      const TimeMs now = clock_.now();
      for (ProcessorSlot* p : batch) commit_outbox_locked(*p, now, fx);
      for (ProcessorSlot* p : batch) finish_locked(*p, std::exchange(p->error, nullptr), now, fx);
      running_ -= batch.size();
      batch.clear();
    }
    const Runnable* next = closing_ ? nullptr : first_runnable_locked();
    if (next == nullptr) {
      if (fx.empty()) break;
      // forwards, observers and releases run outside the lock; then look again
      lock.unlock();
      flush(fx);
      lock_soon(lock);
      continue;
    }
    if (invocations >= kDrainBatch ||
        (invocations >= next_time_check && Clock::now() - started > kDrainSlice)) {
      // let other work on the executor have its turn; this drain stays counted
      fx.tasks.push_back(Task{this, kDrainSlot, next->activation});
      lock.unlock();
      flush(fx);
      return;
    }
    if (invocations >= next_time_check) next_time_check = invocations + 8;

    // the highest queued processors, up to this drain's share of the work in hand (what is
    // queued and what the other drains are running)
    const std::size_t share =
        std::clamp<std::size_t>((queued_ + running_ + max_drains_ - 1) / max_drains_, 1, kMaxTake);
    while (next != nullptr && batch.size() < share) {
      ProcessorSlot& p = *processors_[next->slot];
      --queued_;
      if (const std::optional<double> activation = take_inputs_locked(p, clock_.now())) {
        p.state = ProcessorSlot::RunState::running;
        if (trace_.wants(kTraceDispatch)) trace_.dispatch(p.processor->name(), *activation, p.inputs);
        batch.push_back(&p);
        ++running_;
      } else {
        p.state = ProcessorSlot::RunState::idle;
      }
      next = first_runnable_locked();
    }
    if (batch.empty()) continue;
    lock.unlock();

    flush(fx);
    for (ProcessorSlot* p : batch) {
      try {
        p->processor->process(*p, p->inputs);
      } catch (...) {
        p->error = std::current_exception();
      }
      p->inputs.clear();
      ++invocations;
    }
    lock_soon(lock);
  }
  // fx is empty and nothing is running: the workspace may be destroyed once drains_ is 0
  if (--drains_ == 0) idle_.notify_all();
}  // the unlock: nothing touches *this after it

}  // namespace cranium::detail
