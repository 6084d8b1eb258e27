#include "item_store.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace cranium::detail {

void ItemStore::reserve_for_capacity(std::size_t capacity) {
  const std::size_t n = capacity < kMaxReserved ? capacity + 1 : kMaxReserved;
  if (n <= slots_.size()) return;
  slots_.resize(n);
  places_.resize(n);
  free_.reserve(n);
}

ItemRef ItemStore::insert(ItemPtr item, std::uint32_t type_index, double base, double growth) {
  std::uint32_t slot;
  if (!free_.empty()) {
    slot = free_.back();
    free_.pop_back();
  } else {
    if (used_ == slots_.size()) {
      slots_.emplace_back();
      places_.emplace_back();
    }
    slot = used_++;
  }
  Place& place = places_[slot];
  const auto referents = item->index.referents();
  place.count = static_cast<std::uint8_t>(referents.size());
  std::copy(referents.begin(), referents.end(), place.referents.begin());
  place.time = item->index.time().value_or(item->created_ms);

  StoredItem& s = slots_[slot];
  s.sequence = sequence_of(item->id);
  s.salience = item->salience;
  s.created_ms = item->created_ms;
  s.expires_ms = item->expires_ms;
  s.base = base;
  s.growth = growth;
  s.key = base * growth;
  s.type_index = type_index;
  s.won = false;
  s.all_position = all_.append(s.sequence, slot);
  s.type_position = by_type_[type_index].append(s.sequence, slot);
  by_activation_.push({s.key, s.sequence, slot, s.generation});
  by_expiry_.push({item->expires_ms, s.sequence, slot, s.generation});
  no_expiry_before_ = std::min(no_expiry_before_, item->expires_ms);
  s.item = std::move(item);
  ++size_;
  sweep_if_needed();
  return {slot, s.generation};
}

ItemPtr ItemStore::erase(std::uint32_t slot) {
  StoredItem& s = slots_[slot];
  all_.erase(s.all_position, [&](std::uint32_t moved, std::uint32_t to) { slots_[moved].all_position = to; });
  by_type_[s.type_index].erase(s.type_position, [&](std::uint32_t moved, std::uint32_t to) {
    slots_[moved].type_position = to;
  });
  ++s.generation;  // the heaps' entries for it are stale from now on
  --size_;
  free_.push_back(slot);
  return std::exchange(s.item, {});
}

std::uint32_t ItemStore::lowest() {
  return by_activation_.first([&](const Ranked& e) { return stale(e); })->slot;
}

std::optional<std::uint32_t> ItemStore::find_expired(TimeMs now) {
  const Expiring* e = by_expiry_.first([&](const Expiring& x) { return stale(x); });
  if (e == nullptr) {
    no_expiry_before_ = std::numeric_limits<TimeMs>::max();
    return std::nullopt;
  }
  if (e->expires > now) {
    no_expiry_before_ = e->expires;  // removals only raise the minimum; insert() lowers it
    return std::nullopt;
  }
  return e->slot;
}

void ItemStore::sweep_if_needed() {
  // stale entries are dropped as they reach the front; this bounds those that never do
  const std::size_t bound = 2 * size_ + 64;
  const auto is_stale = [&](const auto& e) { return stale(e); };
  // Evicted items (oldest first) leave stale entries at the front of the expiry order, which
  // is only read when something is due to expire: dropping them here, one or two per insert,
  // saves a sweep of the whole queue (a cache miss per entry) every capacity inserts.
  if (by_expiry_.size() > size_) by_expiry_.first(is_stale);
  if (by_activation_.size() > bound) by_activation_.sweep(is_stale);
  if (by_expiry_.size() > bound) by_expiry_.sweep(is_stale);
}

}  // namespace cranium::detail
