// Context and parameter commands: workspace modulation (paper section 2.5).
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "activation.hpp"
#include "checks.hpp"
#include "workspace_core.hpp"

namespace cranium::detail {

namespace {

void check_in_unit_range(double v, const char* field, const std::string& workspace) {
  if (!(v >= 0.0 && v <= 1.0)) {
    throw std::invalid_argument("workspace '" + workspace + "': parameter " + field + " = " +
                                std::to_string(v) + " is outside [0, 1]");
  }
}

}  // namespace

void check_params(const WorkspaceParams& p, const std::string& workspace) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument("workspace '" + workspace + "': parameter " + what);
  };
  check_in_unit_range(p.item_threshold, "item_threshold", workspace);
  check_in_unit_range(p.processor_threshold, "processor_threshold", workspace);
  check_in_unit_range(p.default_salience, "default_salience", workspace);
  check_in_unit_range(p.signal_salience, "signal_salience", workspace);
  check_in_unit_range(p.salience_weight, "salience_weight", workspace);
  check_in_unit_range(p.neutral_relevance, "neutral_relevance", workspace);
  if (!(p.decay_rate_per_s >= 0.0) || !std::isfinite(p.decay_rate_per_s)) {
    fail("decay_rate_per_s = " + std::to_string(p.decay_rate_per_s) + "; expected a finite rate >= 0");
  }
  if (p.capacity < 1) fail("capacity = 0; expected at least 1");
  if (p.item_ttl_ms <= 0) fail("item_ttl_ms = " + std::to_string(p.item_ttl_ms) + "; expected > 0");
  if (p.max_rounds_per_cycle < 1) {
    fail("max_rounds_per_cycle = " + std::to_string(p.max_rounds_per_cycle) + "; expected >= 1");
  }
}

WorkspaceParams with_command(WorkspaceParams p, const ParameterCommand& c) {
  if (c.item_threshold) p.item_threshold = *c.item_threshold;
  if (c.processor_threshold) p.processor_threshold = *c.processor_threshold;
  if (c.decay_rate_per_s) p.decay_rate_per_s = *c.decay_rate_per_s;
  if (c.capacity) p.capacity = *c.capacity;
  if (c.winners_per_cycle) p.winners_per_cycle = *c.winners_per_cycle;
  if (c.item_ttl_ms) p.item_ttl_ms = *c.item_ttl_ms;
  return p;
}

void WorkspaceCore::command(const ContextCommand& command) {
  if (!(command.kernel.scale > 0.0) || !std::isfinite(command.kernel.scale)) {
    throw std::invalid_argument("workspace '" + name_ + "': context command kernel scale " +
                                std::to_string(command.kernel.scale) + "; expected a finite scale > 0");
  }
  if (!is_finite(command.target)) {
    throw std::invalid_argument("workspace '" + name_ +
                                "': context command target has a NaN or infinite value");
  }
  scheduler_->command(command);
}

void WorkspaceCore::command(const ParameterCommand& command) {
  {
    // every constraint is on one field, so checking against the current values is enough
    std::lock_guard lock(mutex_);
    check_params(with_command(params_, command), name_);
  }
  scheduler_->command(command);
}

void WorkspaceCore::apply_locked(const ContextCommand& command, TimeMs now, Effects& fx) {
  context_ = command;
  ++stats_.context_commands;
  if (trace_.wants(kTraceCommand)) trace_.context(command);
  rekey_locked(true, false);
  if (trace_.wants(kTraceActivation)) {
    std::vector<std::pair<ItemId, double>> activations;
    activations.reserve(store_.size());
    store_.oldest_first([&](std::uint32_t slot) {
      const StoredItem& s = store_.at(slot);
      activations.emplace_back(s.item->id, activation_locked(s, now));
      return true;
    });
    trace_.activations(activations);
  }
  reschedule_all_locked(now, fx);  // a processor's input may have risen above threshold
}

void WorkspaceCore::apply_locked(const ParameterCommand& command, TimeMs now, Effects& fx) {
  ++stats_.parameter_commands;
  if (trace_.wants(kTraceCommand)) trace_.parameters(command);
  const bool decay_changed =
      command.decay_rate_per_s && *command.decay_rate_per_s != params_.decay_rate_per_s;
  params_ = with_command(params_, command);
  if (command.capacity) store_.reserve_for_capacity(params_.capacity);
  if (decay_changed) rekey_locked(false, true);
  evict_to_capacity_locked(now, fx);  // the capacity may have shrunk
  reschedule_all_locked(now, fx);     // thresholds or the decay rate may have changed
}

void WorkspaceCore::rekey_locked(bool relevance_changed, bool growth_changed) {
  const double weight = params_.salience_weight;
  const double decay = params_.decay_rate_per_s;
  if (growth_changed) growth_memo_valid_ = false;  // it used the old rate or epoch
  if (!relevance_changed) {
    store_.rekey([&](StoredItem& s, std::span<const Referent>, TimeMs) {
      s.growth = growth_since(epoch_, s.created_ms, decay);
    });
    return;
  }
  // a pass made for the command (Relevance::specialized)
  Relevance(context_, params_.neutral_relevance).specialized([&](const auto& relevance) {
    const auto rekey = [&]<bool Growth>() {
      // by value: the store works on a copy, whose fields stay in registers (see rekey())
      const TimeMs epoch = epoch_;
      store_.rekey([relevance, weight, epoch, decay](StoredItem& s, std::span<const Referent> referents,
                                                     TimeMs index_time) __attribute__((always_inline)) {
        // only a command with dimension weights reads the item itself
        const double r = relevance(referents, index_time, [&](Dimension d) { return s.item->index.get(d); });
        s.base = base_activation(s.salience, r, weight);
        if constexpr (Growth) s.growth = growth_since(epoch, s.created_ms, decay);
      });
    };
    if (growth_changed) rekey.template operator()<true>();
    else rekey.template operator()<false>();
  });
}

}  // namespace cranium::detail
