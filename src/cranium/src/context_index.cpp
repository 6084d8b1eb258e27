#include "cranium/context_index.hpp"

#include "context_terms.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cranium {

ContextIndex& ContextIndex::add_referent(Referent r) {
  if (referent_count_ >= kMaxReferents) {
    throw std::length_error("ContextIndex::add_referent: an index holds at most " +
                            std::to_string(kMaxReferents) + " j-referents");
  }
  referents_.at[referent_count_++] = r;
  return *this;
}

ContextIndex& ContextIndex::set(Dimension d, double value) {
  for (std::size_t i = 0; i < dimension_count_; ++i) {
    if (dimensions_.at[i].dim == d) {
      dimensions_.at[i].value = value;
      return *this;
    }
  }
  if (dimension_count_ >= kMaxDimensions) {
    throw std::length_error("ContextIndex::set: dimension '" + std::string(d.name()) +
                            "' does not fit; an index holds at most " +
                            std::to_string(kMaxDimensions) + " named dimensions");
  }
  dimensions_.at[dimension_count_++] = NamedValue{d, value};
  return *this;
}

std::optional<double> ContextIndex::get(Dimension d) const {
  for (std::size_t i = 0; i < dimension_count_; ++i) {
    if (dimensions_.at[i].dim == d) return dimensions_.at[i].value;
  }
  return std::nullopt;
}

std::pair<Dimension, double> ContextIndex::dimension(std::size_t i) const {
  if (i >= dimension_count_) {
    throw std::out_of_range("ContextIndex::dimension: index " + std::to_string(i) +
                            " past the " + std::to_string(dimension_count_) +
                            " named dimensions");
  }
  return {dimensions_.at[i].dim, dimensions_.at[i].value};
}

double Kernel::operator()(double distance) const {
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw std::invalid_argument("Kernel: scale must be a finite number > 0, not " +
                                std::to_string(scale));
  }
  if (!(distance >= 0.0)) {
    throw std::invalid_argument("Kernel: distance must be >= 0, not " + std::to_string(distance));
  }
  return detail::kernel_value(*this, distance);
}

std::optional<double> context_distance(const ContextIndex& item, const ContextCommand& command) {
  return detail::weighted_distance(item.referents(), item.time(),
                                   [&](Dimension d) { return item.get(d); }, command);
}

}  // namespace cranium
