#pragma once
// The best few of a changing collection of items, kept as items come and go: the item store's
// set of the best competing items and its per-type sets of the competition record (see
// item_store.hpp). Items are slots of the store, ranked by key, highest first (ties: the lowest
// sequence, the oldest, first).
//
// The set counts every item of its collection (live()), and holds the best up to limit() of
// them while it is valid: every item left out comes after the set's last. A newcomer enters
// when it beats the last, or when the set holds every item and has room; one that leaves is
// taken out. Once more have left than remain, the set can no longer answer for the best k
// (answers(k) is false) and is rebuilt by one pass over the items: begin_rebuild(), offer()
// each item, end_rebuild().
//
// Each item says whether it is in the set: flag(slot) gives that bool (a field of the slot),
// which the set keeps, so that removing an item that is not in the set costs no search.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace cranium::detail {

struct BestEntry {
  double key;
  std::uint64_t sequence;
  std::uint32_t slot;
  bool operator<(const BestEntry& o) const {  // comes first
    return key > o.key || (key == o.key && sequence < o.sequence);
  }
};

class BestSet {
 public:
  // how many items the collection holds, in the set or not
  std::size_t live() const { return live_; }
  std::size_t limit() const { return limit_; }
  // the best items, best first (while valid, every other item comes after the last)
  std::span<const BestEntry> best() const { return best_; }
  // whether best() begins with the best min(k, live()) items
  bool answers(std::size_t k) const { return valid_ && (best_.size() >= k || best_.size() == live_); }

  // An item joins the collection (and the set, if it beats its last or the set holds every
  // item and has room; the set's last then leaves it when it is full).
  template <class Flag>
  void insert(const BestEntry& e, Flag&& flag) {
    const std::size_t outside = live_ - best_.size();  // before this one
    ++live_;
    if (!valid_) return;
    const bool joins = best_.empty() ? outside == 0 : e < best_.back() || (outside == 0 && best_.size() < limit_);
    if (!joins) return;
    best_.insert(std::upper_bound(best_.begin(), best_.end(), e), e);
    flag(e.slot) = true;
    if (best_.size() > limit_) {
      flag(best_.back().slot) = false;
      best_.pop_back();
    }
  }

  // An item of the collection leaves it.
  template <class Flag>
  void erase(std::uint32_t slot, Flag&& flag) {
    --live_;
    bool& in = flag(slot);
    if (!in) return;
    in = false;
    best_.erase(std::find_if(best_.begin(), best_.end(), [&](const BestEntry& b) { return b.slot == slot; }));
  }

  // The set can answer no more (every key has changed, or a larger limit is wanted): it is
  // emptied until the next rebuild; the count stays.
  template <class Flag>
  void invalidate(Flag&& flag) {
    for (const BestEntry& b : best_) flag(b.slot) = false;
    best_.clear();
    valid_ = false;
  }
  // The count, from a pass over the items.
  void set_live(std::size_t n) { live_ = n; }

  // A rebuild: the set emptied with its new limit, then offer() for each item of the
  // collection (in any order), then end_rebuild().
  template <class Flag>
  void begin_rebuild(std::size_t limit, Flag&& flag) {
    invalidate(flag);
    limit_ = limit;
  }
  void offer(const BestEntry& e) {
    if (limit_ == 0) return;
    // the limit is small, so the best so far are kept sorted in a short vector that is rarely touched
    if (best_.size() == limit_ && !(e < best_.back())) return;
    if (best_.size() == limit_) best_.pop_back();
    best_.insert(std::upper_bound(best_.begin(), best_.end(), e), e);
  }
  template <class Flag>
  void end_rebuild(Flag&& flag) {
    for (const BestEntry& b : best_) flag(b.slot) = true;
    valid_ = true;
  }

 private:
  std::vector<BestEntry> best_;  // sorted, best first
  std::size_t limit_ = 0;
  std::size_t live_ = 0;
  bool valid_ = false;
};

}  // namespace cranium::detail
