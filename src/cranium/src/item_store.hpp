#pragma once
// The live items of one workspace: slots with their activation bookkeeping, ordered three
// ways: by commit (newest-first reads, lookup by id, per type), by activation (the next item
// to evict) and by expiry time (the next item to expire). Every operation is O(1) or
// O(log n) amortised, and a context command's recompute walks contiguous memory. Not
// thread-safe: the workspace holds its lock around every call.
//
// Items mostly commit in activation and in expiry order (they share one ttl; with equal
// salience and relevance, later items have higher activation keys). Each of those two orders
// is a FIFO of the items that arrived in order (not before the last such one), which is the
// commit order read by a cursor that passes the others, and a LazyHeap of the others. So an
// insert touches neither order in the common case, and an erase only the commit orders. A
// context command's recompute leaves the activation order as a third part: the items'
// entries in blocks with a heap of the blocks (see rekey()).
//
// The competition asks each cycle for the highest keys among the competing types. The store
// keeps the best kTop of them as items come and go (a BestSet, best_set.hpp), and scans every
// item only when the set can no longer answer (more left it than remain, or a context command
// changed every key): at most one scan per competition, and in steady state none. The
// competition record (each competing type's best few and how many there are) is kept the same
// way, a BestSet per type.
#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <type_traits>
#include <vector>

#include "best_set.hpp"
#include "commit_order.hpp"
#include "cranium/item.hpp"
#include "ordered_queue.hpp"

namespace cranium::detail {

// The part of an item's index that a context command reads first, copied next to the other
// items' so that a recompute does not chase a pointer per item: one cache line, with room for
// two referents (an item with more is read from its index).
struct alignas(64) Place {
  static constexpr std::size_t kInline = 2;
  TimeMs time = 0;
  std::uint8_t count = 0;
  std::array<Referent, kInline> referents{};
};

// A recompute reads and writes only the first cache line of a slot (a recompute of many items
// is bound by memory traffic).
struct alignas(64) StoredItem {
  ItemPtr item;                  // empty when the slot is free
  double salience = 0.0;         // the item's, kept here for recomputes
  double base = 0.0;             // activation at age 0 under the context in force
  double growth = 1.0;           // see activation.hpp
  double key = 0.0;              // base * growth: the order of activations at any instant
  std::uint64_t sequence = 0;
  std::uint32_t generation = 0;  // changes when the slot is freed, so stale references miss
  bool won = false;              // has won the competition at least once
  bool in_top = false;           // in the store's set of best competing items
  // which part of the activation order it is in: the FIFO, the heap, or the last rekey's blocks
  enum class Order : std::uint8_t { heap, fifo, rekeyed };
  Order activation = Order::heap;
  bool expiry_fifo = false;      // in the expiry order's FIFO (else in its heap)
  // the second line
  TimeMs created_ms = 0;         // the item's, kept here so that reads need not follow item
  TimeMs expires_ms = 0;
  std::uint32_t type_index = 0;
  std::uint32_t all_position = 0;
  std::uint32_t type_position = 0;  // in its type's commit order, if that is kept
  bool in_type_top = false;         // in its type's set of best items (competing types)
};

// A reference that stays safe after its item is gone (get() then returns nullptr).
struct ItemRef {
  std::uint32_t slot = 0;
  std::uint32_t generation = 0;
};

class ItemStore {
 public:
  // competes[t]: whether items of type t take part in the competition
  explicit ItemStore(std::vector<bool> competes)
      : by_type_(competes.size()), type_kept_(competes.size(), 0), competes_(std::move(competes)),
        type_tops_(competes_.size()) {}

  // Makes the slots of a workspace of this capacity up front (it holds one more item for a
  // moment before evicting), so that slots are never moved and a commit, under the
  // workspace's lock, never waits for fresh memory (a page fault there stalls every worker).
  // Slots cost sizeof(StoredItem) + sizeof(Place), 192 bytes each. Past kMaxReserved
  // items the store grows as it goes. Scans stop at the highest slot ever used.
  void reserve_for_capacity(std::size_t capacity);
  static constexpr std::size_t kMaxReserved = std::size_t{1} << 17;
  ItemStore(const ItemStore&) = delete;
  ItemStore& operator=(const ItemStore&) = delete;

  ItemRef insert(ItemPtr item, std::uint32_t type_index, double base, double growth);
  // Frees the slot and hands back the item, so that the caller can let it go after
  // releasing its lock.
  ItemPtr erase(std::uint32_t slot);

  std::size_t size() const { return size_; }
  StoredItem& at(std::uint32_t slot) { return slots_[slot]; }
  const StoredItem& at(std::uint32_t slot) const { return slots_[slot]; }
  const StoredItem* get(ItemRef ref) const {
    const StoredItem& s = slots_[ref.slot];
    return s.item && s.generation == ref.generation ? &s : nullptr;
  }
  std::optional<std::uint32_t> find(std::uint64_t sequence) const { return all_.find(sequence); }

  // The lowest-activation item (ties: the oldest); the store must not be empty.
  std::uint32_t lowest();
  // Whether some item may have expired by now (when not, first_expired(now) is empty).
  bool may_expire(TimeMs now) const { return now >= no_expiry_before_; }
  // An item whose expiry time is at or before now, if any.
  std::optional<std::uint32_t> first_expired(TimeMs now) {
    if (!may_expire(now)) return std::nullopt;  // the common case: one comparison
    return find_expired(now);
  }

  // set(StoredItem&, std::span<const Referent>, TimeMs index_time) gives every item a new base
  // and growth; then the items are re-ordered by activation. The new order is not a heap of
  // every item (building one was as long as the pass itself): the pass notes the lowest item
  // of each block of kRekeyBlock slots as it goes, and only the blocks make a heap (see
  // first_rekeyed()); the items themselves are marked, and nothing else is written.
  template <class Set>
  void rekey(Set&& set_in) {
    // a copy of its own: the loop's stores to the slots' doubles could alias the caller's
    // object, whose fields would then be loaded again for every item
    std::decay_t<Set> set(set_in);
    // every item goes to the blocks; the FIFO and the heap start again empty
    activation_heap_.clear();
    const std::uint32_t used = used_;
    // written through a pointer (a push_back per block cost more than the block's minimum)
    rekeyed_blocks_.resize(used / kRekeyBlock + 1);
    RekeyedBlock* out = rekeyed_blocks_.data();
    StoredItem* const slots = slots_.data();
    const Place* const places = places_.data();
    for (std::uint32_t begin = 0; begin < used; begin += kRekeyBlock) {
      const std::uint32_t end = std::min<std::uint32_t>(begin + kRekeyBlock, used);
      // the pass waits on memory (the slots of a large store are not in cache): the lines a few
      // slots ahead are asked for now, so that several are on their way at once
      const bool ahead = end + kRekeyPrefetch <= used;
      // the block's lowest entry (Ranked's order), in registers
      double best_key = 0.0;
      std::uint64_t best_sequence = 0;
      std::uint32_t best_slot = 0;
      bool any = false;
      for (std::uint32_t slot = begin; slot < end; ++slot) {
        if (ahead) {
          __builtin_prefetch(&slots[slot + kRekeyPrefetch], 1);
          __builtin_prefetch(&places[slot + kRekeyPrefetch], 0);
        }
        StoredItem& s = slots[slot];
        if (!s.item) continue;
        const Place& place = places[slot];
        const std::span<const Referent> referents =
            place.count <= Place::kInline ? std::span<const Referent>(place.referents.data(), place.count)
                                          : s.item->index.referents();
        set(s, referents, place.time);
        const double key = s.base * s.growth;
        s.key = key;
        s.activation = StoredItem::Order::rekeyed;
        // without a branch on the key: it is known only at the end of the item's long chain of
        // arithmetic, so a mispredicted branch on it threw away the next items' work in flight
        // (GCC makes branches of plain ?: selects here: masks instead, opaque to it; the one
        // branch left is on a tie, which is rare and so predicted)
        bool take = !any | (key < best_key);
        if (key == best_key) [[unlikely]] take = take | (s.sequence < best_sequence);
        std::uint64_t mask = std::uint64_t{0} - take;
        asm("" : "+r"(mask));
        best_key = std::bit_cast<double>((std::bit_cast<std::uint64_t>(key) & mask) |
                                         (std::bit_cast<std::uint64_t>(best_key) & ~mask));
        best_sequence = (s.sequence & mask) | (best_sequence & ~mask);
        best_slot = (slot & static_cast<std::uint32_t>(mask)) | (best_slot & ~static_cast<std::uint32_t>(mask));
        any = true;
      }
      if (any) {
        const Ranked best{best_key, best_sequence, best_slot, slots[best_slot].generation};
        *out++ = RekeyedBlock{best, begin / static_cast<std::uint32_t>(kRekeyBlock)};
      }
    }
    rekeyed_blocks_.resize(static_cast<std::size_t>(out - rekeyed_blocks_.data()));
    rekeyed_used_ = used;
    std::make_heap(rekeyed_blocks_.begin(), rekeyed_blocks_.end(), BlockLater{});
    activation_fifo_.clear();
    all_.skip_all(kActivationCursor);
    top_.invalidate(in_top());  // every key has changed
    for (BestSet& t : type_tops_) t.invalidate(in_type_top());
  }

  // f(slot) for the k competing items with the highest keys (ties: the oldest first), best
  // first; fewer when fewer compete.
  template <class F>
  void best(std::size_t k, F&& f) {
    if (k == 0) return;
    if (k > kTop) {
      scan_wide(k);
      for (const BestEntry& b : wide_.best()) f(b.slot);
      return;
    }
    if (!top_.answers(k)) rebuild_top();
    const std::span<const BestEntry> best = top_.best();
    for (std::size_t i = 0; i < k && i < best.size(); ++i) f(best[i].slot);
  }

  // f(slot) for the k items of a competing type with the highest keys (ties: the oldest
  // first), best first; fewer when fewer are live. The sets (and each competing type's count)
  // are kept from the first call on (so that a workspace whose competition is not recorded
  // does not pay for them); one pass over the slots rebuilds every set that can no longer
  // answer.
  template <class F>
  void best_of_type(std::uint32_t type_index, std::size_t k, F&& f) {
    if (k == 0) return;
    if (!type_tops_kept_) keep_type_tops();
    if (k > type_top_size_) {
      type_top_size_ = k;
      for (BestSet& t : type_tops_) t.invalidate(in_type_top());
    }
    if (!type_tops_[type_index].answers(k)) rebuild_type_tops(k);
    const std::span<const BestEntry> best = type_tops_[type_index].best();
    for (std::size_t i = 0; i < k && i < best.size(); ++i) f(best[i].slot);
  }

  // How many live items of a competing type there are; only after a best_of_type().
  std::size_t live_of_type(std::uint32_t type_index) const { return type_tops_[type_index].live(); }

  template <class F>
  void newest_first(F&& f) const { all_.newest_first(f); }
  template <class F>
  void oldest_first(F&& f) const { all_.oldest_first(f); }
  // A type's own commit order is kept from the first read of the type on (most types of a busy
  // workspace are never read by type: keeping their orders would cost every commit and every
  // drop a visit to one more list). Logically const: the caller holds the workspace's lock.
  template <class F>
  void newest_first_of_type(std::uint32_t type_index, F&& f) const {
    if (!type_kept_[type_index]) const_cast<ItemStore*>(this)->keep_type(type_index);
    by_type_[type_index].newest_first(f);
  }

 private:
  struct Ranked {
    double key;
    std::uint64_t sequence;
    std::uint32_t slot;
    std::uint32_t generation;
    bool operator<(const Ranked& o) const {
      return key < o.key || (key == o.key && sequence < o.sequence);
    }
  };
  struct Expiring {
    TimeMs expires;
    std::uint64_t sequence;
    std::uint32_t slot;
    std::uint32_t generation;
    bool operator<(const Expiring& o) const {
      return expires < o.expires || (expires == o.expires && sequence < o.sequence);
    }
  };
  // A block of slots of the last rekey with its lowest item (at the time it was noted: it may
  // have gone since, and then the block's lowest item still marked rekeyed is found again).
  static constexpr std::size_t kRekeyBlock = 8;
  static constexpr std::uint32_t kRekeyPrefetch = 16;
  struct RekeyedBlock {
    // left uninitialised, so that rekey()'s resize() does not write the blocks twice
    RekeyedBlock() {}  // NOLINT(modernize-use-equals-default): = default would zero them
    RekeyedBlock(const Ranked& b, std::uint32_t i) : best(b), block(i) {}
    Ranked best;
    std::uint32_t block;
  };
  struct BlockLater {  // std::*_heap's order: the block with the lowest entry on top
    bool operator()(const RekeyedBlock& a, const RekeyedBlock& b) const { return b.best < a.best; }
  };
  // The lowest item of the last rekey's that is still in its blocks, if any is left.
  const Ranked* first_rekeyed();
  template <class Entry>
  bool stale(const Entry& e) const {
    const StoredItem& s = slots_[e.slot];
    return !s.item || s.generation != e.generation;
  }
  // The FIFO part of an order: how many live items it holds and the last that joined it.
  template <class Entry>
  struct Fifo {
    std::size_t live = 0;
    Entry last{};
    // whether an item with this entry joins the FIFO (it keeps the FIFO sorted)
    bool admits(const Entry& e) const { return live == 0 || !(e < last); }
    // Takes an inserted item's entry: into the FIFO if it keeps it sorted (true), else `heap`.
    bool join(const Entry& e, LazyHeap<Entry>& heap) {
      if (!admits(e)) {
        heap.push(e);
        return false;
      }
      ++live;
      last = e;
      return true;
    }
    void clear() { live = 0; }
  };
  static constexpr std::size_t kActivationCursor = 0;
  static constexpr std::size_t kExpiryCursor = 1;
  // The first of an order (FIFO front or heap top), if the store holds any of its items.
  template <class Entry, class Member, class EntryOf>
  std::optional<std::uint32_t> first_of(std::size_t cursor, Member&& member, EntryOf&& entry_of,
                                        LazyHeap<Entry>& heap) {
    const std::optional<std::uint32_t> in_fifo = all_.next(cursor, member);
    const Entry* top = heap.first([&](const Entry& e) { return stale(e); });
    if (!in_fifo) return top ? std::optional<std::uint32_t>(top->slot) : std::nullopt;
    if (top == nullptr || entry_of(*in_fifo) < *top) return in_fifo;
    return top->slot;
  }
  // stale heap entries are dropped as they reach the top; this bounds those that never do
  void sweep_if_needed() {
    const std::size_t bound = 2 * size_ + 64;
    if (activation_heap_.size() > bound || expiry_heap_.size() > bound) sweep(bound);
  }
  void sweep(std::size_t bound);
  std::optional<std::uint32_t> find_expired(TimeMs now);

  // the best competing items; what says whether a slot is in a set
  static constexpr std::size_t kTop = 64;
  auto in_top() {
    return [this](std::uint32_t slot) -> bool& { return slots_[slot].in_top; };
  }
  auto in_type_top() {
    return [this](std::uint32_t slot) -> bool& { return slots_[slot].in_type_top; };
  }
  BestEntry best_entry(std::uint32_t slot) const {
    const StoredItem& s = slots_[slot];
    return BestEntry{s.key, s.sequence, slot};
  }
  void keep_type_tops();  // counts the live items of each competing type
  // rebuilds every competing type's set that cannot answer for its best k (one pass)
  void rebuild_type_tops(std::size_t k);
  void rebuild_top();
  // the best k competing items into wide_ (one pass over the slots)
  void scan_wide(std::size_t k);
  void keep_type(std::uint32_t type_index);

  std::vector<StoredItem> slots_;  // made up front, see reserve_for_capacity()
  std::vector<Place> places_;      // by slot
  std::uint32_t used_ = 0;         // slots at and past it have never held an item
  std::vector<std::uint32_t> free_;
  std::size_t size_ = 0;
  CommitOrder all_;
  std::vector<CommitOrder> by_type_;      // of the kept types
  std::vector<std::uint8_t> type_kept_;  // by type index
  Fifo<Ranked> activation_fifo_;
  LazyHeap<Ranked> activation_heap_;  // items that joined since the last rekey, out of order
  std::uint32_t rekeyed_used_ = 0;    // the slots the last rekey went over (see rekey())
  std::vector<RekeyedBlock> rekeyed_blocks_;  // a heap (BlockLater) of its blocks that have items left
  Fifo<Expiring> expiry_fifo_;
  LazyHeap<Expiring> expiry_heap_;
  TimeMs no_expiry_before_ = 0;  // a lower bound of the live items' expiry times
  const std::vector<bool> competes_;  // by type index
  BestSet top_;  // of the competing items: valid only once the competition has asked
  BestSet wide_;  // scan_wide's answer for k > kTop (its slots' flags are not kept)
  bool wide_flag_ = false;
  std::vector<BestSet> type_tops_;  // by type index (live counts kept for competing types)
  bool type_tops_kept_ = false;     // from the first best_of_type() on
  std::size_t type_top_size_ = 8;   // the sets' limit: at least the largest k asked for
};

}  // namespace cranium::detail
