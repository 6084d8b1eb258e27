#pragma once
// Memory for small payloads: each workspace has a pool of blocks that it recycles (as it does
// for its items), so that a processor posting an item per invocation does not call malloc
// for the payload. ProcessorContext::make_payload() (and post(T payload)) allocate there.
//
// A payload allocated there is like any other: it may be kept, copied and read after its
// workspace has gone (the pool frees its memory when the last of its blocks comes back), and
// freed on any thread. A payload whose control block does not fit a block, or a context
// without a workspace's pool, gets the ordinary allocator.
#include <cstddef>
#include <memory>

namespace cranium {
namespace detail {

template <std::size_t BlockSize>
class BlockPool;  // item_pool.hpp
// A control block (a vtable pointer, two counts and this allocator) with a payload of up to
// 104 bytes.
inline constexpr std::size_t kPayloadBlockSize = 128;
using PayloadPool = BlockPool<kPayloadBlockSize>;
inline constexpr std::size_t kPayloadBlockAlign = 64;

void* allocate_payload_block(PayloadPool* pool);
void deallocate_payload_block(PayloadPool* pool, void* block) noexcept;

}  // namespace detail

template <class T>
struct PayloadAllocator {
  using value_type = T;
  detail::PayloadPool* pool;  // null: the ordinary allocator

  explicit PayloadAllocator(detail::PayloadPool* p) noexcept : pool(p) {}
  template <class U>
  PayloadAllocator(const PayloadAllocator<U>& other) noexcept : pool(other.pool) {}

  static constexpr bool kFits = sizeof(T) <= detail::kPayloadBlockSize && alignof(T) <= detail::kPayloadBlockAlign;

  T* allocate(std::size_t n) {
    if (kFits && n == 1 && pool != nullptr) return static_cast<T*>(detail::allocate_payload_block(pool));
    return std::allocator<T>{}.allocate(n);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (kFits && n == 1 && pool != nullptr) detail::deallocate_payload_block(pool, p);
    else std::allocator<T>{}.deallocate(p, n);
  }
  template <class U>
  friend bool operator==(const PayloadAllocator& a, const PayloadAllocator<U>& b) noexcept {
    return a.pool == b.pool;
  }
};

}  // namespace cranium
