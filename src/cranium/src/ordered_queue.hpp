#pragma once
// The item store's orders (by activation, by expiry) and the free-running run queue. They
// never search: an entry names a
// slot and the slot's generation, and an entry whose slot has since been freed or reused is
// stale. Stale entries are skipped when they reach the front and swept out when they
// outnumber the live ones, so removing an item costs nothing here.
//
// Entries mostly arrive in order (items share one ttl; with equal salience and relevance,
// later items have higher activation keys; processors of equal activation run first in,
// first out), so an OrderedQueue keeps in-order arrivals in a FIFO, O(1) each, and only the
// others in a binary heap.
#include <algorithm>
#include <cstddef>
#include <deque>
#include <utility>
#include <vector>

namespace cranium::detail {

// Entry: a value type with operator< meaning "comes out first".
template <class Entry>
class OrderedQueue {
 public:
  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  void push(const Entry& e) {
    ++size_;
    if (in_order_.empty() || !(e < in_order_.back())) {
      in_order_.push_back(e);
    } else {
      heap_.push_back(e);
      std::push_heap(heap_.begin(), heap_.end(), Later{});
    }
  }

  // The first live entry, if any; stale entries met on the way are dropped.
  template <class IsStale>
  const Entry* first(IsStale&& stale) {
    while (!in_order_.empty() && stale(in_order_.front())) {
      in_order_.pop_front();
      --size_;
    }
    while (!heap_.empty() && stale(heap_.front())) {
      std::pop_heap(heap_.begin(), heap_.end(), Later{});
      heap_.pop_back();
      --size_;
    }
    if (in_order_.empty()) return heap_.empty() ? nullptr : &heap_.front();
    if (heap_.empty() || in_order_.front() < heap_.front()) return &in_order_.front();
    return &heap_.front();
  }

  template <class IsStale>
  void sweep(IsStale&& stale) {
    std::erase_if(in_order_, stale);
    std::erase_if(heap_, stale);
    std::make_heap(heap_.begin(), heap_.end(), Later{});
    size_ = in_order_.size() + heap_.size();
  }

  // Replaces the contents with what fill(std::vector<Entry>&) appends, in O(n); the heap's
  // storage is reused, so a rebuild does not allocate.
  template <class Fill>
  void rebuild(Fill&& fill) {
    in_order_.clear();
    heap_.clear();
    fill(heap_);
    std::make_heap(heap_.begin(), heap_.end(), Later{});
    size_ = heap_.size();
  }

 private:
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const { return b < a; }
  };
  std::deque<Entry> in_order_;  // sorted: pushes that were not before the last one
  std::vector<Entry> heap_;     // a min-heap of the others
  std::size_t size_ = 0;
};

}  // namespace cranium::detail
