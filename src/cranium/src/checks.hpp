#pragma once
// Small helpers shared by the checks of posts, commands and wiring.
#include <cmath>
#include <string>

#include "cranium/context_index.hpp"
#include "cranium/item.hpp"

namespace cranium::detail {

inline bool is_finite(const ContextIndex& index) {
  for (const Referent& r : index.referents()) {
    if (!std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z)) return false;
  }
  for (std::size_t i = 0; i < index.dimension_count(); ++i) {
    if (!std::isfinite(index.dimension(i).second)) return false;
  }
  return true;
}

// A type's name for error messages.
inline std::string type_name(ItemType type) { return type ? std::string(type->name) : "<null type>"; }

}  // namespace cranium::detail
