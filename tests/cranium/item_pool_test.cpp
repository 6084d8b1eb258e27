// The workspace's block pools (src/cranium/src/item_pool.hpp): what a thread's Cache keeps to
// itself and what it gives back, and payloads made in a workspace's memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <cranium/cranium.hpp>
#include <thread>
#include <vector>

#include "item_pool.hpp"
#include "test_support.hpp"

namespace cranium::detail {
namespace {

using Pool = BlockPool<128>;

// A block allocated on another thread (which holds no cache of the pool).
void* allocate_elsewhere(Pool* pool) {
  void* block = nullptr;
  std::thread([&] { block = pool->allocate(); }).join();
  return block;
}

TEST(BlockPoolCache, BlocksDroppedOnAThreadWithACacheAreItsOwnUntilReleased) {
  Pool* pool = Pool::create();
  void* a = pool->allocate();
  void* b = pool->allocate();
  {
    Pool::Cache cache(pool);
    pool->deallocate(a);
    // another thread does not get it: it is in this thread's cache
    void* c = allocate_elsewhere(pool);
    EXPECT_NE(c, a);
    // this thread does, without the pool
    EXPECT_EQ(pool->allocate(), a);
    pool->deallocate(a);
    pool->deallocate(b);
    pool->deallocate(c);
    cache.release();
    // released, the blocks are the pool's: newest first, to any thread
    EXPECT_EQ(allocate_elsewhere(pool), c);
    pool->deallocate(c);
  }
  pool->close();  // (every block is back: the pool frees itself)
}

TEST(BlockPoolCache, ACacheHoldsAtMostItsLimitAndTheRestGoesToThePool) {
  Pool* pool = Pool::create();
  std::vector<void*> blocks;
  for (int i = 0; i < 70; ++i) blocks.push_back(pool->allocate());
  {
    Pool::Cache cache(pool);
    for (void* block : blocks) pool->deallocate(block);
    // the first 64 went to the cache, the last six to the pool, where another thread finds them
    std::vector<void*> elsewhere;
    for (int i = 0; i < 6; ++i) elsewhere.push_back(allocate_elsewhere(pool));
    for (int i = 0; i < 6; ++i) {
      EXPECT_NE(std::find(blocks.begin() + 64, blocks.end(), elsewhere[i]), blocks.end()) << i;
    }
    for (void* block : elsewhere) pool->deallocate(block);  // into the pool: the cache is full
  }
  pool->close();
}

TEST(BlockPoolCache, CachesNestAndTheOuterOneResumesAfterTheInner) {
  Pool* pool = Pool::create();
  void* a = pool->allocate();
  void* b = pool->allocate();
  {
    Pool::Cache outer(pool);
    pool->deallocate(a);  // outer's
    {
      Pool::Cache inner(pool);
      pool->deallocate(b);  // inner's
      EXPECT_EQ(pool->allocate(), b);
      void* fresh = pool->allocate();
      EXPECT_NE(fresh, a) << "the outer cache is not the thread's while the inner one is";
      pool->deallocate(fresh);  // inner's
    }
    EXPECT_EQ(pool->allocate(), a);
    pool->deallocate(a);
    pool->deallocate(b);
  }
  pool->close();
}

TEST(PayloadMemory, PayloadsMadeByAProcessorLiveOnAfterTheirWorkspace) {
  using namespace cranium::testing;
  AgentClock clock;
  SequentialExecutor executor;
  std::shared_ptr<const Ping> kept;
  struct Maker final : SpecializedProcessor {
    std::shared_ptr<const Ping>* out;
    explicit Maker(std::shared_ptr<const Ping>* o) : SpecializedProcessor("maker"), out(o) {}
    Ports ports() const override { return {.inputs = {type_of<Pong>()}, .queries = {}, .outputs = {type_of<Ping>()}}; }
    void process(ProcessorContext& ctx, std::span<const ItemView>) override {
      *out = ctx.make_payload<Ping>(41);
      ctx.post(type_of<Ping>(), *out, {});
      ctx.post(Ping(42));  // the template: also in the workspace's memory
    }
  };
  {
    auto ws = WorkspaceBuilder("physical", clock, executor)
                  .accept_external<Pong>()
                  .add(std::make_unique<Maker>(&kept))
                  .build();
    ws->post(Pong(1));
    ws->run_cycle();
    ws->run_cycle();
    std::vector<int> posted;
    for (const ItemView& v : ws->items(type_of<Ping>())) posted.push_back(v->as<Ping>().n);
    EXPECT_EQ(posted, (std::vector<int>{42, 41}));
  }
  ASSERT_NE(kept, nullptr);
  EXPECT_EQ(kept->n, 41);  // its pool is closed, and keeps the block while it is held
}

}  // namespace
}  // namespace cranium::detail
