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
// Made once for many items (a commit, a context command's recompute): what the command
// weighs is looked at once. The common command weighs a place (euclidean) and nothing else;
// then an item's relevance is its nearest referent's, without the general case's lookups (the
// same numbers: weighted_distance() comes to nearest_euclidean() and location_only_distance()
// too). The command must outlive it.
class Relevance {
 public:
  Relevance(const std::optional<ContextCommand>& command, double neutral_relevance)
      : command_(command ? &*command : nullptr), neutral_(neutral_relevance) {
    if (command_ == nullptr) return;
    const ContextCommand& c = *command_;
    kernel_ = c.kernel;
    location_weight_ = c.weights.location;
    location_only_ = c.metric == LocationMetric::euclidean && c.weights.location > 0.0 && c.target.primary() &&
                     !(c.weights.time > 0.0 && c.target.time());
    for (const auto& [dimension, weight] : c.weights.dimensions) {
      if (weight > 0.0) location_only_ = false;
    }
    if (location_only_) target_ = *c.target.primary();
  }

  // dimension_of(Dimension) -> std::optional<double>; read only for commands with dimension
  // weights.
  template <class DimensionOf>
  [[gnu::always_inline]] double operator()(std::span<const Referent> referents, TimeMs time,
                                           DimensionOf&& dimension_of) const {
    if (command_ == nullptr) return neutral_;
    if (location_only_) {
      const std::optional<double> d = nearest_euclidean(referents, target_);
      return d ? kernel_value(kernel_, location_only_distance(location_weight_, *d)) : neutral_;
    }
    const std::optional<double> d = weighted_distance(referents, time, dimension_of, *command_);
    return d ? kernel_value(kernel_, *d) : neutral_;
  }

  // Calls f(relevance) with a function object called as this one is, that gives the same
  // numbers for this command: for the common command (a place alone) its kernel's shape and a
  // location weight of 1 are template parameters, so that a loop over many items (a context
  // command's recompute) made with it has no branch on them; else *this.
  template <class F>
  void specialized(F&& f) const {
    if (!location_only_) {
      f(*this);
      return;
    }
    const auto with_shape = [&]<bool UnitWeight>() {
      switch (kernel_.shape) {
        case Kernel::Shape::inverse: f(PlaceOnly<Kernel::Shape::inverse, UnitWeight>{*this}); return;
        case Kernel::Shape::gaussian: f(PlaceOnly<Kernel::Shape::gaussian, UnitWeight>{*this}); return;
        case Kernel::Shape::linear: f(PlaceOnly<Kernel::Shape::linear, UnitWeight>{*this}); return;
      }
      f(*this);
    };
    if (location_weight_ == 1.0) with_shape.template operator()<true>();
    else with_shape.template operator()<false>();
  }

 private:
  // operator()'s way for a command that weighs a place alone (location_only_)
  template <Kernel::Shape Shape, bool UnitWeight>
  struct PlaceOnly {
    // copies, not a reference to the Relevance: a recompute's stores to the items' doubles
    // could alias its fields, which then were loaded again for every item
    explicit PlaceOnly(const Relevance& r)
        : target(r.target_), scale(r.kernel_.scale), weight(r.location_weight_), neutral(r.neutral_) {}
    Referent target;
    double scale;
    double weight;
    double neutral;
    template <class DimensionOf>
    [[gnu::always_inline]] double operator()(std::span<const Referent> referents, TimeMs, DimensionOf&&) const {
      const std::optional<double> d = nearest_euclidean(referents, target);
      if (!d) return neutral;
      return kernel_value_of<Shape>(scale, location_only_distance(UnitWeight ? 1.0 : weight, *d));
    }
  };

  const ContextCommand* command_;
  double neutral_;
  bool location_only_ = false;
  double location_weight_ = 0.0;
  Referent target_{};
  Kernel kernel_{};
};

}  // namespace cranium::detail
