#include "cranium/item.hpp"

namespace cranium {

std::string_view to_string(Signal s) {
  switch (s) {
    case Signal::none: return "none";
    case Signal::match: return "match";
    case Signal::mismatch: return "mismatch";
    case Signal::novelty: return "novelty";
  }
  return "unknown";
}

}  // namespace cranium
