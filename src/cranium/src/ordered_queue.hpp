#pragma once
// Priority queues that never search: an entry names a slot and the slot's generation (or
// ticket), and an entry whose slot has since been freed or reused is stale. Stale entries are
// skipped when they reach the front and swept out when they outnumber the live ones, so
// removing an entry costs nothing here.
//
// Entries mostly arrive in order (processors of equal activation run first in, first out),
// so an OrderedQueue (the free-running run queue) keeps in-order arrivals in a FIFO, O(1)
// each, and only the others in a LazyHeap. The item store does the same with its orders by
// activation and by expiry, with its commit order as the FIFO (see item_store.hpp).
#include <algorithm>
#include <cstddef>
#include <deque>
#include <utility>
#include <vector>

namespace cranium::detail {

// Entry: a value type with operator< meaning "comes out first". A binary heap whose stale
// entries are dropped when they reach the top (and swept out by the owner's call).
template <class Entry>
class LazyHeap {
 public:
  std::size_t size() const { return heap_.size(); }
  bool empty() const { return heap_.empty(); }
  void push(const Entry& e) {
    heap_.push_back(e);
    std::push_heap(heap_.begin(), heap_.end(), Later{});
  }
  template <class IsStale>
  const Entry* first(IsStale&& stale) {
    while (!heap_.empty() && stale(heap_.front())) {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      heap_.pop_back();
    }
    return heap_.empty() ? nullptr : &heap_.front();
  }
  void pop() {
    std::pop_heap(heap_.begin(), heap_.end(), Later{});
    heap_.pop_back();
  }
  template <class IsStale>
  void sweep(IsStale&& stale) {
    std::erase_if(heap_, stale);
    std::make_heap(heap_.begin(), heap_.end(), Later{});
  }
  void clear() { heap_.clear(); }

 private:
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const { return b < a; }
  };
  std::vector<Entry> heap_;
};

// Entry: a value type with operator< meaning "comes out first".
template <class Entry>
class OrderedQueue {
 public:
  std::size_t size() const { return in_order_.size() + heap_.size(); }
  bool empty() const { return in_order_.empty() && heap_.empty(); }

  void push(const Entry& e) {
    if (in_order_.empty() || !(e < in_order_.back())) {
      in_order_.push_back(e);
    } else {
      heap_.push(e);
    }
  }

  // The first live entry, if any; stale entries met on the way are dropped.
  template <class IsStale>
  const Entry* first(IsStale&& stale) {
    while (!in_order_.empty() && stale(in_order_.front())) in_order_.pop_front();
    const Entry* top = heap_.first(stale);
    if (in_order_.empty()) return top;
    if (top == nullptr || in_order_.front() < *top) return &in_order_.front();
    return top;
  }
  // Removes the entry that first() has just returned.
  void pop(const Entry* first) {
    if (!in_order_.empty() && first == &in_order_.front()) in_order_.pop_front();
    else heap_.pop();
  }

 private:
  std::deque<Entry> in_order_;  // sorted: pushes that were not before the last one
  LazyHeap<Entry> heap_;        // the others
};

}  // namespace cranium::detail
