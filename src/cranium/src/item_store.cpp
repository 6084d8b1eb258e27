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
  s.activation_fifo = activation_fifo_.join(Ranked{s.key, s.sequence, slot, s.generation}, activation_heap_);
  s.expiry_fifo = expiry_fifo_.join(Expiring{item->expires_ms, s.sequence, slot, s.generation}, expiry_heap_);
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
  if (s.activation_fifo) --activation_fifo_.live;
  if (s.expiry_fifo) --expiry_fifo_.live;
  ++s.generation;  // the heaps' entries for it are stale from now on
  --size_;
  free_.push_back(slot);
  return std::exchange(s.item, {});
}

std::uint32_t ItemStore::lowest() {
  return *first_of(
      kActivationCursor, [&](std::uint32_t slot) { return slots_[slot].activation_fifo; },
      [&](std::uint32_t slot) {
        const StoredItem& s = slots_[slot];
        return Ranked{s.key, s.sequence, slot, s.generation};
      },
      activation_heap_);
}

std::optional<std::uint32_t> ItemStore::find_expired(TimeMs now) {
  const std::optional<std::uint32_t> slot = first_of(
      kExpiryCursor, [&](std::uint32_t i) { return slots_[i].expiry_fifo; },
      [&](std::uint32_t i) {
        const StoredItem& s = slots_[i];
        return Expiring{s.expires_ms, s.sequence, i, s.generation};
      },
      expiry_heap_);
  if (!slot) {
    no_expiry_before_ = std::numeric_limits<TimeMs>::max();
    return std::nullopt;
  }
  const TimeMs expires = slots_[*slot].expires_ms;
  if (expires > now) {
    no_expiry_before_ = expires;  // removals only raise the minimum; insert() lowers it
    return std::nullopt;
  }
  return slot;
}

void ItemStore::sweep(std::size_t bound) {
  const auto is_stale = [&](const auto& e) { return stale(e); };
  if (activation_heap_.size() > bound) activation_heap_.sweep(is_stale);
  if (expiry_heap_.size() > bound) expiry_heap_.sweep(is_stale);
}

}  // namespace cranium::detail
