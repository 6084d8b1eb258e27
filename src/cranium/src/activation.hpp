#pragma once
// The activation formula of workspace.hpp, in one place:
//   a(t) = base * exp(-decay_rate_per_s * age_s),   base = w * salience + (1 - w) * relevance
// Every item decays at the same rate, so writing
//   a(t) = base * growth * exp(-decay_rate_per_s * (t - epoch)),
//   growth = exp(decay_rate_per_s * (created - epoch))
// shows that key = base * growth orders items by activation at every instant. growth is fixed
// per item, so a context command re-keys with one multiplication per item; only a change of
// decay rate, or moving the epoch before growth would overflow, recomputes growth.
#include <cmath>
#include <optional>
#include <span>

#include "context_terms.hpp"
#include "cranium/clock.hpp"
#include "cranium/context_index.hpp"

namespace cranium::detail {

inline double base_activation(double salience, double relevance, double salience_weight) {
  return salience_weight * salience + (1.0 - salience_weight) * relevance;
}

inline double activation_at(double base, TimeMs created, TimeMs now, double decay_rate_per_s) {
  if (now <= created || decay_rate_per_s == 0.0) return base;
  return base * std::exp(-decay_rate_per_s * AgentClock::to_seconds(now - created));
}

inline double growth_since(TimeMs epoch, TimeMs created, double decay_rate_per_s) {
  return std::exp(decay_rate_per_s * AgentClock::to_seconds(created - epoch));
}

// exp(700) is near the largest double: the epoch moves on well before growth gets there.
constexpr double kMaxGrowthExponent = 300.0;

// Contextual relevance in [0, 1] under the command in force (neutral when there is none or
// it says nothing about the item). The command's kernel was checked when it was received.
// dimension_of(Dimension) -> std::optional<double>.
template <class DimensionOf>
double relevance(std::span<const Referent> referents, TimeMs time, DimensionOf&& dimension_of,
                 const std::optional<ContextCommand>& command, double neutral_relevance) {
  if (!command) return neutral_relevance;
  const std::optional<double> d = weighted_distance(referents, time, dimension_of, *command);
  return d ? kernel_value(command->kernel, *d) : neutral_relevance;
}

}  // namespace cranium::detail
