// Pending input and the processors' state, what every scheduling policy shares (the policies
// themselves are in rounds_scheduler.cpp and free_running_scheduler.cpp).
//
// A processor is idle, queued (waiting to run) or running. New input makes an idle processor
// queued when the input's activation reaches processor_threshold (its activation is the
// highest among its pending input, and input below the threshold cannot have queued it, so
// the new item decides). Commands can raise pending input, so they re-examine every idle
// processor. A processor that gets input while it runs is re-examined when it finishes, so it
// never runs on two threads at once.
#include <algorithm>
#include <utility>

#include "activation.hpp"
#include "workspace_core.hpp"

namespace cranium::detail {

void WorkspaceCore::compact_pending_locked(ProcessorSlot& p) {
  std::erase_if(p.pending, [&](ItemRef r) { return store_.get(r) == nullptr; });
  p.compact_pending_at = std::max<std::size_t>(16, 2 * p.pending.size());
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
    } else {
      scheduler_->requeue_locked(p, a, fx);  // queued: the command may have re-prioritised it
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

std::optional<double> WorkspaceCore::take_several_inputs_locked(ProcessorSlot& p, TimeMs now) {
  p.inputs.clear();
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

void WorkspaceCore::requeue_pending_locked(ProcessorSlot& p, TimeMs now, Effects& fx) {
  const double a = pending_activation_locked(p, now);
  if (!p.pending.empty() && a >= params_.processor_threshold) schedule_locked(p, a, fx);
}

}  // namespace cranium::detail
