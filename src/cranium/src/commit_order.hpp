#pragma once
// Slots in the order their items were committed (by sequence number), for newest-first reads
// and lookups by id. Each item knows its position, so removal is O(1): it leaves a tombstone.
//
// Items mostly leave oldest first (expiry, eviction of the least active), so tombstones gather
// at the front. Positions are logical (the physical index plus the number of entries ever
// dropped from the front), so dropping a run of front tombstones moves no survivor and tells
// none of them anything. Only when tombstones in the middle make up half of the list is it
// compacted, telling the survivors their new positions.
//
// Cursors walk the list forwards for orders that follow commit order (see item_store.hpp):
// next() moves a cursor to the first live entry at or after it that belongs to the order,
// passing entries that do not (which never come to belong). Compaction keeps cursors on the
// same entries.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <utility>
#include <vector>

namespace cranium::detail {

class CommitOrder {
 public:
  // Sequence numbers must arrive in increasing order. Returns the item's position.
  std::uint32_t append(std::uint64_t sequence, std::uint32_t slot) {
    order_.push_back({sequence, slot});
    return static_cast<std::uint32_t>(dropped_ + order_.size() - 1);
  }

  // moved(slot, position) is told the new position of each item that compaction moves.
  template <class Moved>
  void erase(std::uint32_t position, Moved&& moved) {
    const std::size_t at = position - dropped_;
    order_[at].second = kGone;
    ++gone_;
    if (at == front_) {
      while (front_ < order_.size() && order_[front_].second == kGone) {
        ++front_;
        --gone_;
      }
      // drop the front run once it is as long as what is left (amortised O(1) per erase)
      if (front_ > 32 && 2 * front_ >= order_.size()) {
        order_.erase(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(front_));
        dropped_ += front_;
        front_ = 0;
      }
    }
    // compacting also starts positions again from 0, long before they could overflow
    if ((gone_ > 32 && 2 * gone_ > order_.size() - front_) || dropped_ > kMaxDropped) compact(moved);
  }

  static constexpr std::size_t kCursors = 2;

  // The slot of the first live entry at or after cursor c for which member(slot) holds, if
  // any; the cursor moves on to it.
  template <class Member>
  std::optional<std::uint32_t> next(std::size_t c, Member&& member) {
    std::size_t i = static_cast<std::size_t>(std::max<std::uint64_t>(cursors_[c], dropped_ + front_) - dropped_);
    while (i < order_.size() && (order_[i].second == kGone || !member(order_[i].second))) ++i;
    cursors_[c] = dropped_ + i;
    if (i == order_.size()) return std::nullopt;
    return order_[i].second;
  }
  // Moves cursor c past every entry there is now.
  void skip_all(std::size_t c) { cursors_[c] = dropped_ + order_.size(); }

  std::optional<std::uint32_t> find(std::uint64_t sequence) const {
    const auto begin = order_.begin() + static_cast<std::ptrdiff_t>(front_);
    const auto it = std::lower_bound(begin, order_.end(), sequence,
                                     [](const Entry& e, std::uint64_t s) { return e.first < s; });
    if (it == order_.end() || it->first != sequence || it->second == kGone) return std::nullopt;
    return it->second;
  }

  // f(slot) for each slot, newest first; stops when f returns false.
  template <class F>
  void newest_first(F&& f) const {
    for (std::size_t i = order_.size(); i > front_; --i) {
      const std::uint32_t slot = order_[i - 1].second;
      if (slot != kGone && !f(slot)) return;
    }
  }

  template <class F>
  void oldest_first(F&& f) const {
    for (std::size_t i = front_; i < order_.size(); ++i) {
      const std::uint32_t slot = order_[i].second;
      if (slot != kGone && !f(slot)) return;
    }
  }

 private:
  using Entry = std::pair<std::uint64_t, std::uint32_t>;
  static constexpr std::uint32_t kGone = std::numeric_limits<std::uint32_t>::max();
  static constexpr std::uint64_t kMaxDropped = std::uint64_t{1} << 31;

  template <class Moved>
  void compact(Moved&& moved) {
    std::array<std::size_t, kCursors> at{};  // the cursors' physical indexes, then their new ones
    for (std::size_t c = 0; c < kCursors; ++c) {
      at[c] = static_cast<std::size_t>(std::max<std::uint64_t>(cursors_[c], dropped_) - dropped_);
    }
    std::size_t kept = 0;
    for (std::size_t i = 0; i < order_.size(); ++i) {
      for (std::size_t& a : at) {
        if (a == i) a = kept;  // (kept <= i: a cursor is never moved twice)
      }
      if (order_[i].second != kGone) order_[kept++] = order_[i];
    }
    for (std::size_t& a : at) a = std::min(a, kept);  // a cursor at the end stays at the end
    order_.resize(kept);
    for (std::size_t c = 0; c < kCursors; ++c) cursors_[c] = at[c];
    dropped_ = 0;  // positions start again from 0: every survivor is told its new one
    front_ = 0;
    gone_ = 0;
    for (std::uint32_t i = 0; i < order_.size(); ++i) moved(order_[i].second, i);
  }

  std::vector<Entry> order_;
  std::size_t front_ = 0;    // entries before it are all tombstones
  std::size_t gone_ = 0;     // tombstones at or after front_
  std::uint64_t dropped_ = 0;  // entries dropped from the front since the last compaction
  std::array<std::uint64_t, kCursors> cursors_{};  // logical positions
};

}  // namespace cranium::detail
