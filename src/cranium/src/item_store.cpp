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
  std::copy_n(referents.begin(), std::min(referents.size(), Place::kInline), place.referents.begin());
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
  if (type_kept_[type_index]) s.type_position = by_type_[type_index].append(s.sequence, slot);
  s.activation = activation_fifo_.join(Ranked{s.key, s.sequence, slot, s.generation}, activation_heap_)
                     ? StoredItem::Order::fifo
                     : StoredItem::Order::heap;
  s.expiry_fifo = expiry_fifo_.join(Expiring{item->expires_ms, s.sequence, slot, s.generation}, expiry_heap_);
  no_expiry_before_ = std::min(no_expiry_before_, item->expires_ms);
  s.item = std::move(item);
  s.in_top = false;
  s.in_type_top = false;
  ++size_;
  if (competes_[type_index]) {
    const BestEntry entry{s.key, s.sequence, slot};
    top_.insert(entry, in_top());
    if (type_tops_kept_) type_tops_[type_index].insert(entry, in_type_top());
  }
  sweep_if_needed();
  return {slot, s.generation};
}

ItemPtr ItemStore::erase(std::uint32_t slot) {
  StoredItem& s = slots_[slot];
  all_.erase(s.all_position, [&](std::uint32_t moved, std::uint32_t to) { slots_[moved].all_position = to; });
  if (type_kept_[s.type_index]) {
    by_type_[s.type_index].erase(s.type_position, [&](std::uint32_t moved, std::uint32_t to) {
      slots_[moved].type_position = to;
    });
  }
  if (s.activation == StoredItem::Order::fifo) --activation_fifo_.live;
  if (s.expiry_fifo) --expiry_fifo_.live;
  if (competes_[s.type_index]) {
    top_.erase(slot, in_top());
    if (type_tops_kept_) type_tops_[s.type_index].erase(slot, in_type_top());
  }
  ++s.generation;  // the heaps' entries for it are stale from now on
  --size_;
  free_.push_back(slot);
  return std::exchange(s.item, {});
}

std::uint32_t ItemStore::lowest() {
  // the lowest of three: the FIFO's, the heap's and the last rekey's
  std::optional<std::uint32_t> slot = first_of(
      kActivationCursor, [&](std::uint32_t i) { return slots_[i].activation == StoredItem::Order::fifo; },
      [&](std::uint32_t i) {
        const StoredItem& s = slots_[i];
        return Ranked{s.key, s.sequence, i, s.generation};
      },
      activation_heap_);
  const Ranked* rekeyed = rekeyed_blocks_.empty() ? nullptr : first_rekeyed();
  if (rekeyed == nullptr) return *slot;
  if (slot) {
    const StoredItem& s = slots_[*slot];
    if (Ranked{s.key, s.sequence, *slot, s.generation} < *rekeyed) return *slot;
  }
  return rekeyed->slot;
}

const ItemStore::Ranked* ItemStore::first_rekeyed() {
  while (!rekeyed_blocks_.empty()) {
    RekeyedBlock& top = rekeyed_blocks_.front();
    if (!stale(top.best)) return &top.best;  // no item of the block is lower, nor of the others
    // its lowest has gone: the block's lowest item left from the rekey takes its place (keys
    // change only in a rekey; a slot freed and used again holds an item of the FIFO or the
    // heap), or the block goes
    const std::uint32_t begin = top.block * static_cast<std::uint32_t>(kRekeyBlock);
    const std::uint32_t end = std::min<std::uint32_t>(begin + kRekeyBlock, rekeyed_used_);
    std::optional<Ranked> best;
    for (std::uint32_t slot = begin; slot < end; ++slot) {
      const StoredItem& s = slots_[slot];
      if (!s.item || s.activation != StoredItem::Order::rekeyed) continue;
      const Ranked e{s.key, s.sequence, slot, s.generation};
      if (!best || e < *best) best = e;
    }
    std::pop_heap(rekeyed_blocks_.begin(), rekeyed_blocks_.end(), BlockLater{});
    if (best) {
      rekeyed_blocks_.back().best = *best;
      std::push_heap(rekeyed_blocks_.begin(), rekeyed_blocks_.end(), BlockLater{});
    } else {
      rekeyed_blocks_.pop_back();
    }
  }
  rekeyed_used_ = 0;  // every item has gone
  return nullptr;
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

void ItemStore::keep_type_tops() {
  type_tops_kept_ = true;
  std::vector<std::size_t> live(type_tops_.size(), 0);
  for (std::uint32_t slot = 0; slot < used_; ++slot) {
    const StoredItem& s = slots_[slot];
    if (s.item && competes_[s.type_index]) ++live[s.type_index];
  }
  for (std::size_t i = 0; i < type_tops_.size(); ++i) type_tops_[i].set_live(live[i]);
}

void ItemStore::rebuild_type_tops(std::size_t k) {
  std::vector<std::uint8_t> rebuild(type_tops_.size(), 0);
  for (std::size_t i = 0; i < type_tops_.size(); ++i) {
    if (!competes_[i] || type_tops_[i].answers(k)) continue;
    rebuild[i] = 1;
    type_tops_[i].begin_rebuild(type_top_size_, in_type_top());
  }
  // one pass for every set rebuilt
  for (std::uint32_t slot = 0; slot < used_; ++slot) {
    const StoredItem& s = slots_[slot];
    if (s.item && rebuild[s.type_index]) type_tops_[s.type_index].offer(best_entry(slot));
  }
  for (std::size_t i = 0; i < type_tops_.size(); ++i) {
    if (rebuild[i]) type_tops_[i].end_rebuild(in_type_top());
  }
}

void ItemStore::rebuild_top() {
  top_.begin_rebuild(kTop, in_top());
  for (std::uint32_t slot = 0; slot < used_; ++slot) {
    const StoredItem& s = slots_[slot];
    if (s.item && competes_[s.type_index]) top_.offer(best_entry(slot));
  }
  top_.end_rebuild(in_top());
}

void ItemStore::scan_wide(std::size_t k) {
  const auto no_flag = [this](std::uint32_t) -> bool& { return wide_flag_; };
  wide_.begin_rebuild(k, no_flag);
  for (std::uint32_t slot = 0; slot < used_; ++slot) {
    const StoredItem& s = slots_[slot];
    if (s.item && competes_[s.type_index]) wide_.offer(best_entry(slot));
  }
}

void ItemStore::keep_type(std::uint32_t type_index) {
  CommitOrder& order = by_type_[type_index];
  all_.oldest_first([&](std::uint32_t slot) {
    StoredItem& s = slots_[slot];
    if (s.type_index == type_index) s.type_position = order.append(s.sequence, slot);
    return true;
  });
  type_kept_[type_index] = 1;
}

void ItemStore::sweep(std::size_t bound) {
  const auto is_stale = [&](const auto& e) { return stale(e); };
  if (activation_heap_.size() > bound) activation_heap_.sweep(is_stale);
  if (expiry_heap_.size() > bound) expiry_heap_.sweep(is_stale);
}

}  // namespace cranium::detail
