#pragma once
// The weighted distance of context_distance() (context_index.hpp), written once for any view
// of an index: its referents, its time and a lookup of its named dimensions. The public
// function uses a ContextIndex; the workspace's recompute uses its compact copy (Place).
#include <cmath>
#include <optional>
#include <span>

#include "cranium/context_index.hpp"

namespace cranium::detail {

inline double squared_distance(const Referent& a, const Referent& b) {
  const double dx = a.x - b.x, dy = a.y - b.y, dz = a.z - b.z;
  return dx * dx + dy * dy + dz * dz;
}

// The angle between the directions of a and b seen from the origin, in [0, pi]; empty when
// either is the origin itself (it has no direction). atan2 of |a x b| and a . b stays
// accurate for nearly parallel directions, where acos does not.
inline std::optional<double> bearing_distance(const Referent& a, const Referent& b) {
  const bool a_at_origin = a.x == 0.0 && a.y == 0.0 && a.z == 0.0;
  const bool b_at_origin = b.x == 0.0 && b.y == 0.0 && b.z == 0.0;
  if (a_at_origin || b_at_origin) return std::nullopt;
  const double cx = a.y * b.z - a.z * b.y;
  const double cy = a.z * b.x - a.x * b.z;
  const double cz = a.x * b.y - a.y * b.x;
  return std::atan2(std::sqrt(cx * cx + cy * cy + cz * cz), a.x * b.x + a.y * b.y + a.z * b.z);
}

// The value of a kernel of this shape and scale at distance d >= 0.
template <Kernel::Shape Shape>
[[gnu::always_inline]] inline double kernel_value_of(double scale, double d) {
  const double u = d / scale;
  if constexpr (Shape == Kernel::Shape::inverse) {
    return 1.0 / (1.0 + u);
  } else if constexpr (Shape == Kernel::Shape::gaussian) {
    return std::exp(-0.5 * u * u);
  } else {
    static_assert(Shape == Kernel::Shape::linear);
    return u < 1.0 ? 1.0 - u : 0.0;
  }
}

// The kernel's value at distance d >= 0 (Kernel::operator() checks its arguments first).
inline double kernel_value(const Kernel& k, double d) {
  switch (k.shape) {
    case Kernel::Shape::inverse: return kernel_value_of<Kernel::Shape::inverse>(k.scale, d);
    case Kernel::Shape::gaussian: return kernel_value_of<Kernel::Shape::gaussian>(k.scale, d);
    case Kernel::Shape::linear: return kernel_value_of<Kernel::Shape::linear>(k.scale, d);
  }
  return 0.0;
}

// The smallest distance from `target` to any of the referents, if there are any: euclidean,
// the root of the smallest square (the same number as the smallest root, as the square root
// is correctly rounded and never decreasing). Inlined: it is most of a recompute's work.
[[gnu::always_inline]] inline std::optional<double> nearest_euclidean(std::span<const Referent> referents,
                                                                      const Referent& target) {
  if (referents.empty()) return std::nullopt;
  double best = squared_distance(referents[0], target);
  for (std::size_t i = 1; i < referents.size(); ++i) {
    const double d2 = squared_distance(referents[i], target);
    if (d2 < best) best = d2;
  }
  return std::sqrt(best);
}

// The same by bearing: referents at the origin have none.
inline std::optional<double> nearest_bearing(std::span<const Referent> referents, const Referent& target) {
  std::optional<double> best;
  for (const Referent& r : referents) {
    const std::optional<double> d = bearing_distance(r, target);
    if (d && (!best || *d < *best)) best = d;
  }
  return best;
}

// The weighted distance when the location term, at weight w and distance d, is the only one:
// sqrt(0 + w * d * d). At w = 1 that is d itself (in binary floating point sqrt(d * d) == d
// for d >= 0 whose square neither overflows nor underflows), and the root is not taken.
[[gnu::always_inline]] inline double location_only_distance(double w, double d) {
  if (w == 1.0 && (d == 0.0 || (d >= 0x1p-500 && d <= 0x1p500))) return d;
  return std::sqrt(0.0 + w * d * d);
}

// dimension_of(Dimension) -> std::optional<double>
template <class DimensionOf>
std::optional<double> weighted_distance(std::span<const Referent> referents,
                                        std::optional<TimeMs> time, DimensionOf&& dimension_of,
                                        const ContextCommand& command) {
  const ContextWeights& w = command.weights;
  const ContextIndex& target = command.target;
  double sum = 0.0;
  bool any_term = false;
  std::optional<double> location;  // the location term's distance, while it is the only term

  if (w.location > 0.0 && target.primary()) {
    // the smallest distance from the target's primary referent to any of the item's
    location = command.metric == LocationMetric::euclidean ? nearest_euclidean(referents, *target.primary())
                                                           : nearest_bearing(referents, *target.primary());
    if (location) {
      sum += w.location * *location * *location;
      any_term = true;
    }
  }
  if (w.time > 0.0 && time && target.time()) {
    const double d = static_cast<double>(*time - *target.time()) / 1000.0;
    sum += w.time * d * d;
    any_term = true;
    location.reset();
  }
  for (const auto& [dim, weight] : w.dimensions) {
    if (!(weight > 0.0)) continue;
    const std::optional<double> a = dimension_of(dim);
    const std::optional<double> b = target.get(dim);
    if (!a || !b) continue;
    const double d = *a - *b;
    sum += weight * d * d;
    any_term = true;
    location.reset();
  }
  if (!any_term) return std::nullopt;
  if (location) return location_only_distance(w.location, *location);  // the same number
  return std::sqrt(sum);
}

}  // namespace cranium::detail
