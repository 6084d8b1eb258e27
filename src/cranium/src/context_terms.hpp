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

// The kernel's value at distance d >= 0 (Kernel::operator() checks its arguments first).
inline double kernel_value(const Kernel& k, double d) {
  const double u = d / k.scale;
  switch (k.shape) {
    case Kernel::Shape::inverse: return 1.0 / (1.0 + u);
    case Kernel::Shape::gaussian: return std::exp(-0.5 * u * u);
    case Kernel::Shape::linear: return u < 1.0 ? 1.0 - u : 0.0;
  }
  return 0.0;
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
    // (euclidean: the root of the smallest square, the same number as the smallest root, as
    // the square root is correctly rounded and never decreasing)
    const Referent& t = *target.primary();
    std::optional<double> best;
    if (command.metric == LocationMetric::euclidean) {
      for (const Referent& r : referents) {
        const double d2 = squared_distance(r, t);
        if (!best || d2 < *best) best = d2;
      }
      if (best) best = std::sqrt(*best);
    } else {
      for (const Referent& r : referents) {
        const std::optional<double> d = bearing_distance(r, t);
        if (d && (!best || *d < *best)) best = d;
      }
    }
    if (best) {
      sum += w.location * *best * *best;
      any_term = true;
      location = best;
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
  // the common command, a place at weight 1: sum is 0 + 1 * b * b and its root is b itself
  // (in binary floating point sqrt(b * b) == b for b >= 0 whose square neither overflows nor
  // underflows), so the second root is not taken
  if (location && w.location == 1.0 && (*location == 0.0 || (*location >= 0x1p-500 && *location <= 0x1p500))) {
    return *location;
  }
  return std::sqrt(sum);
}

}  // namespace cranium::detail
