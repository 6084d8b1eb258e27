#include "cranium/item.hpp"

#include "item_pool.hpp"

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

namespace detail {

void* allocate_payload_block(PayloadPool* pool) { return pool->allocate(); }
void deallocate_payload_block(PayloadPool* pool, void* block) noexcept { pool->deallocate(block); }

}  // namespace detail
}  // namespace cranium
