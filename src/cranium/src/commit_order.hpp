#pragma once
// Slots in the order their items were committed (by sequence number), for newest-first reads
// and lookups by id. Each item knows its position, so removal is O(1): it leaves a tombstone,
// and the list is compacted (telling the survivors their new positions) when half of it is
// tombstones.
#include <algorithm>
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
    return static_cast<std::uint32_t>(order_.size() - 1);
  }

  // moved(slot, position) is told the new position of each item that compaction moves.
  template <class Moved>
  void erase(std::uint32_t position, Moved&& moved) {
    order_[position].second = kGone;
    if (++gone_ > 32 && 2 * gone_ > order_.size()) {
      std::erase_if(order_, [](const Entry& e) { return e.second == kGone; });
      gone_ = 0;
      for (std::uint32_t i = 0; i < order_.size(); ++i) moved(order_[i].second, i);
    }
  }

  std::optional<std::uint32_t> find(std::uint64_t sequence) const {
    const auto it = std::lower_bound(order_.begin(), order_.end(), sequence,
                                     [](const Entry& e, std::uint64_t s) { return e.first < s; });
    if (it == order_.end() || it->first != sequence || it->second == kGone) return std::nullopt;
    return it->second;
  }

  // f(slot) for each slot, newest first; stops when f returns false.
  template <class F>
  void newest_first(F&& f) const {
    for (auto it = order_.rbegin(); it != order_.rend(); ++it) {
      if (it->second != kGone && !f(it->second)) return;
    }
  }

  template <class F>
  void oldest_first(F&& f) const {
    for (const auto& [sequence, slot] : order_) {
      if (slot != kGone && !f(slot)) return;
    }
  }

 private:
  using Entry = std::pair<std::uint64_t, std::uint32_t>;
  static constexpr std::uint32_t kGone = std::numeric_limits<std::uint32_t>::max();
  std::vector<Entry> order_;
  std::size_t gone_ = 0;
};

}  // namespace cranium::detail
