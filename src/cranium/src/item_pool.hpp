#pragma once
// Memory for the items of one workspace, and for their payloads: pools of blocks of one size
// (one pool for items, one for small payloads), recycled within the workspace, so that in
// steady state (an item made per item dropped) making, holding and dropping items neither
// calls malloc nor faults pages, and the block an item gets is the one the last dropped item
// has just left (in cache).
//
// Items are shared: a reader may hold one after the workspace has gone. So the pool is not
// owned by the workspace alone: the workspace closes it when it is destroyed, and the pool
// frees its memory when the last of its blocks comes back (at once if none is out).
//
//  - allocate(): any thread (processors post from the executor's workers, outside posts
//    from the caller's); a spin lock held for a few instructions.
//  - deallocate(): any thread, at any time until the last block is back (an item is freed
//    wherever its last reference goes); no lock: a push onto a lock-free stack of returned
//    blocks, which allocate() takes whole when its own free list is empty. Only pushes and
//    whole-stack takes touch that stack, so it has no ABA problem.
//  - A thread that makes and drops many items (a free-running drain, a rounds cycle) holds a
//    Cache of the pool meanwhile: blocks dropped on that thread go to it and blocks made there
//    come from it, with neither the lock nor an atomic operation (each was as long as the rest
//    of the allocation); an empty cache takes kRefill blocks at once, in one turn of the lock.
//    It gives its blocks back to the pool when it is released, before the workspace may go.
//  - close(): the owner's last call. It marks the returned stack closed, in the same atomic
//    step as taking what is on it, so a deallocation is either counted back by close() or
//    sees the mark and counts itself down; whoever brings the count of blocks out to zero
//    frees the pool.
//
// Memory comes in slabs of 64 KB from a stock that all pools of the process share: a closed
// pool's slabs go back to it (up to kMaxIdleSlabs of them), so that the next workspace (the
// next episode, typically) reuses memory already mapped instead of faulting in fresh pages.
// What a slab held does not matter to anyone: items get their ids and contents from their
// workspace, never from where they are.
//
// ItemAllocator is the allocator that std::allocate_shared takes: blocks of the pool for the
// one thing that fits (the shared pointer's control block with the item in it), the ordinary
// allocator for anything else. Payloads have theirs in cranium/payload_memory.hpp, with the
// same rule (ProcessorContext::make_payload).
#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <new>
#include <thread>
#include <type_traits>
#include <vector>

#include "cranium/item.hpp"
#include "cranium/payload_memory.hpp"
#include "spin_lock.hpp"

#if defined(__SANITIZE_ADDRESS__)
#include <sanitizer/asan_interface.h>
#define CRANIUM_POOL_POISON(p, n) ASAN_POISON_MEMORY_REGION(p, n)
#define CRANIUM_POOL_UNPOISON(p, n) ASAN_UNPOISON_MEMORY_REGION(p, n)
#else
#define CRANIUM_POOL_POISON(p, n) ((void)(p), (void)(n))
#define CRANIUM_POOL_UNPOISON(p, n) ((void)(p), (void)(n))
#endif

namespace cranium::detail {

// Slabs that closed pools gave back, for the pools made after them.
class SlabStock {
 public:
  static constexpr std::size_t kSlabBytes = std::size_t{64} << 10;
  static constexpr std::size_t kSlabAlign = 64;
  static constexpr std::size_t kMaxIdleSlabs = 1024;  // 64 MB; past it slabs are freed

  // The one stock of the process; never destroyed, as pools may close while it exits.
  static SlabStock& instance() {
    static SlabStock* const stock = new SlabStock();
    return *stock;
  }
  // Under AddressSanitizer an idle slab is poisoned whole: an item read after its pool has
  // gone is reported even though the memory is still allocated.
  std::byte* take() {
    {
      std::lock_guard lock(mutex_);
      if (!idle_.empty()) {
        std::byte* slab = idle_.back();
        idle_.pop_back();
        CRANIUM_POOL_UNPOISON(slab, kSlabBytes);
        return slab;
      }
    }
    return static_cast<std::byte*>(::operator new(kSlabBytes, std::align_val_t{kSlabAlign}));
  }
  void give(std::byte* slab) noexcept {
    {
      std::lock_guard lock(mutex_);
      if (idle_.size() < kMaxIdleSlabs && idle_.size() < idle_.capacity()) {
        CRANIUM_POOL_POISON(slab, kSlabBytes);
        idle_.push_back(slab);
        return;
      }
    }
    CRANIUM_POOL_UNPOISON(slab, kSlabBytes);
    ::operator delete(slab, std::align_val_t{kSlabAlign});
  }

 private:
  SlabStock() { idle_.reserve(kMaxIdleSlabs); }  // so that give() never allocates
  std::mutex mutex_;
  std::vector<std::byte*> idle_;
};

// Blocks of BlockSize bytes, aligned to kBlockAlign; larger requests are not served by a
// pool (its allocator gives them to the ordinary allocator).
template <std::size_t BlockSize>
class BlockPool {
 public:
  static constexpr std::size_t kBlockAlign = 64;
  static constexpr std::size_t kBlockSize = BlockSize;
  static constexpr std::size_t kBlocksPerSlab = SlabStock::kSlabBytes / kBlockSize;
  static_assert(kBlockSize % kBlockAlign == 0);
  static_assert(kBlocksPerSlab >= 1 && SlabStock::kSlabAlign % kBlockAlign == 0);

  static BlockPool* create() { return new BlockPool(); }
  BlockPool(const BlockPool&) = delete;
  BlockPool& operator=(const BlockPool&) = delete;

  // (the thread's cache first, inlined; the pool itself in a call of its own)
  void* allocate();
  void deallocate(void* block) noexcept;

  class Cache;
  // The owner is done: no allocate() after it. The pool is freed now if no block is out,
  // else by the deallocate() of the last one.
  void close() noexcept;

 private:
  struct FreeBlock {
    FreeBlock* next;
  };
  // allocate()'s lock: held for a few instructions (a slab's worth of blocks at most when a
  // slab is taken), so waiters spin, and yield in case its holder has been descheduled
  class Lock {
   public:
    void lock() noexcept {
      for (int spins = 0; locked_.exchange(true, std::memory_order_acquire); ++spins) {
        while (locked_.load(std::memory_order_relaxed)) {
          if (++spins < 200) cpu_relax();
          else std::this_thread::yield();
        }
      }
    }
    void unlock() noexcept { locked_.store(false, std::memory_order_release); }

   private:
    std::atomic<bool> locked_{false};
  };

  static constexpr std::size_t kMaxCached = 64;  // blocks a Cache holds at the most
  static constexpr std::size_t kRefill = 16;     // blocks an empty Cache takes from the pool
  static inline thread_local Cache* cache_ = nullptr;  // the calling thread's, if any

  BlockPool() = default;
  ~BlockPool();
  FreeBlock* closed_mark() noexcept { return &closed_mark_; }
  [[gnu::noinline]] void* allocate_from_pool();
  [[gnu::noinline]] void* refill(Cache& c);  // c is empty: one block for the caller, more in c
  void* take_locked();                        // a block from the free list or a slab
  [[gnu::noinline]] void deallocate_to_pool(void* block) noexcept;
  void* carve_locked();
  static void cache_block(Cache& c, void* p) noexcept;  // p, freed, onto c (poisoned past its link)

  Lock lock_;
  FreeBlock* free_ = nullptr;      // under lock_: blocks taken back, newest first
  std::vector<std::byte*> slabs_;  // under lock_: the memory, back to the stock with the pool
  std::byte* carve_ = nullptr;     // under lock_: the rest of the newest slab
  std::byte* carve_end_ = nullptr;
  std::size_t made_ = 0;           // under lock_: blocks carved from slabs
  std::atomic<FreeBlock*> returned_{nullptr};  // blocks given back since allocate() last took them
  std::atomic<std::size_t> out_after_close_{0};  // see close()
  FreeBlock closed_mark_{nullptr};  // returned_ holds its address once closed
};

// The calling thread's own stock of a pool's blocks while it exists (or until release()).
// Caches on one thread nest: the innermost is the thread's. The pool must outlive it.
template <std::size_t B>
class BlockPool<B>::Cache {
 public:
  explicit Cache(BlockPool* pool) noexcept : pool_(pool), outer_(cache_) { cache_ = this; }
  ~Cache() { release(); }
  Cache(const Cache&) = delete;
  Cache& operator=(const Cache&) = delete;
  // Gives the blocks back to the pool; the thread's blocks go to the pool itself from now on.
  void release() noexcept {
    if (!active_) return;
    active_ = false;
    cache_ = outer_;
    if (head_ == nullptr) return;
    std::lock_guard lock(pool_->lock_);
    tail_->next = pool_->free_;
    pool_->free_ = head_;
    head_ = nullptr;
    count_ = 0;
  }

 private:
  friend class BlockPool;
  BlockPool* const pool_;
  Cache* const outer_;
  FreeBlock* head_ = nullptr;  // newest first
  FreeBlock* tail_ = nullptr;
  std::size_t count_ = 0;
  bool active_ = true;
};

// A control block of std::allocate_shared (a vtable pointer, two counts and the allocator)
// with a ContentItem in it, rounded up to whole cache lines.
using ItemPool = BlockPool<(sizeof(ContentItem) + 3 * sizeof(void*) + 63) / 64 * 64>;
// kPayloadBlockSize: see cranium/payload_memory.hpp (declared there, for PayloadAllocator)
static_assert(std::is_same_v<PayloadPool, BlockPool<kPayloadBlockSize>>);

template <class T>
struct ItemAllocator {
  using value_type = T;
  ItemPool* pool;

  explicit ItemAllocator(ItemPool* p) noexcept : pool(p) {}
  template <class U>
  ItemAllocator(const ItemAllocator<U>& other) noexcept : pool(other.pool) {}

  static constexpr bool kPooled =
      sizeof(T) <= ItemPool::kBlockSize && alignof(T) <= ItemPool::kBlockAlign;

  T* allocate(std::size_t n) {
    if (kPooled && n == 1) return static_cast<T*>(pool->allocate());
    return std::allocator<T>{}.allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (kPooled && n == 1) pool->deallocate(p);
    else std::allocator<T>{}.deallocate(p, n);
  }
  template <class U>
  friend bool operator==(const ItemAllocator& a, const ItemAllocator<U>& b) noexcept {
    return a.pool == b.pool;
  }
};

// The workspace's hold on its pools: closes them when the workspace goes.
class ItemPoolHandle {
 public:
  ItemPoolHandle() : pool_(ItemPool::create()), payloads_(PayloadPool::create()) {}
  ~ItemPoolHandle() {
    pool_->close();
    payloads_->close();
  }
  ItemPoolHandle(const ItemPoolHandle&) = delete;
  ItemPoolHandle& operator=(const ItemPoolHandle&) = delete;
  ItemPool* get() const { return pool_; }
  PayloadPool* payloads() const { return payloads_; }

 private:
  ItemPool* pool_;
  PayloadPool* payloads_;
};

// --- the pool's operations ---------------------------------------------------------------
// A free block holds the link to the next one in its first bytes; under AddressSanitizer the
// rest of it is poisoned while it is free, so that reading an item through a dangling pointer
// is still reported.

template <std::size_t B>
inline void* BlockPool<B>::allocate() {
  if (Cache* c = cache_; c != nullptr && c->pool_ == this) {
    FreeBlock* block = c->head_;
    if (block == nullptr) return refill(*c);
    c->head_ = block->next;
    --c->count_;
    CRANIUM_POOL_UNPOISON(block, kBlockSize);
    return block;
  }
  return allocate_from_pool();
}

template <std::size_t B>
void* BlockPool<B>::allocate_from_pool() {
  std::lock_guard lock(lock_);
  return take_locked();
}

template <std::size_t B>
void* BlockPool<B>::refill(Cache& c) {
  std::lock_guard lock(lock_);
  void* first = take_locked();
  for (std::size_t i = 1; i < kRefill; ++i) {
    cache_block(c, take_locked());  // into the cache as a free block, as deallocate() leaves one
  }
  return first;
}

template <std::size_t B>
inline void* BlockPool<B>::take_locked() {
  // (the returned stack is looked at before it is taken: taking it is an atomic operation)
  if (free_ == nullptr && returned_.load(std::memory_order_relaxed) != nullptr) {
    free_ = returned_.exchange(nullptr, std::memory_order_acquire);
  }
  if (free_ == nullptr) return carve_locked();
  FreeBlock* block = free_;
  free_ = block->next;
  CRANIUM_POOL_UNPOISON(block, kBlockSize);
  return block;
}

template <std::size_t B>
inline void* BlockPool<B>::carve_locked() {
  if (carve_ == carve_end_) {
    slabs_.reserve(slabs_.size() + 1);  // so that the push below cannot throw
    std::byte* slab = SlabStock::instance().take();
    slabs_.push_back(slab);
    carve_ = slab;
    carve_end_ = slab + kBlocksPerSlab * kBlockSize;
  }
  void* block = carve_;
  carve_ += kBlockSize;
  ++made_;
  CRANIUM_POOL_UNPOISON(block, kBlockSize);  // a slab from the stock may have been poisoned
  return block;
}

template <std::size_t B>
inline void BlockPool<B>::deallocate(void* p) noexcept {
  if (Cache* c = cache_; c != nullptr && c->pool_ == this && c->count_ < kMaxCached) {
    cache_block(*c, p);
    return;
  }
  // before the push: once pushed, another thread may take the block at once
  CRANIUM_POOL_POISON(static_cast<std::byte*>(p) + sizeof(FreeBlock), kBlockSize - sizeof(FreeBlock));
  deallocate_to_pool(p);
}

template <std::size_t B>
inline void BlockPool<B>::cache_block(Cache& c, void* p) noexcept {
  CRANIUM_POOL_POISON(static_cast<std::byte*>(p) + sizeof(FreeBlock), kBlockSize - sizeof(FreeBlock));
  FreeBlock* block = ::new (p) FreeBlock{c.head_};
  if (c.head_ == nullptr) c.tail_ = block;
  c.head_ = block;
  ++c.count_;
}

template <std::size_t B>
void BlockPool<B>::deallocate_to_pool(void* p) noexcept {
  FreeBlock* head = returned_.load(std::memory_order_relaxed);
  for (;;) {
    if (head == closed_mark()) {
      // after close(): the last block back frees the pool
      if (out_after_close_.fetch_sub(1, std::memory_order_acq_rel) == 1) delete this;
      return;
    }
    FreeBlock* block = ::new (p) FreeBlock{head};
    if (returned_.compare_exchange_weak(head, block, std::memory_order_release,
                                        std::memory_order_relaxed)) {
      return;
    }
  }
}

template <std::size_t B>
inline void BlockPool<B>::close() noexcept {
  std::size_t out = 0;
  {
    std::lock_guard lock(lock_);
    std::size_t back = 0;
    for (FreeBlock* b = free_; b != nullptr; b = b->next) ++back;
    // from now on a deallocation counts itself down instead of pushing
    for (FreeBlock* b = returned_.exchange(closed_mark(), std::memory_order_acq_rel); b != nullptr;
         b = b->next) {
      ++back;
    }
    out = made_ - back;
  }
  // deallocations that saw the mark before this took the count below zero (modulo 2^64):
  // the sum reaches zero once, with the last block out
  if (out_after_close_.fetch_add(out, std::memory_order_acq_rel) + out == 0) delete this;
}

template <std::size_t B>
inline BlockPool<B>::~BlockPool() {
  for (std::byte* slab : slabs_) SlabStock::instance().give(slab);
}

}  // namespace cranium::detail
