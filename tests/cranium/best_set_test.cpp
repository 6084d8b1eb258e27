// BestSet (src/cranium/src/best_set.hpp), the item store's sets of best items, checked against
// a brute-force model: items come and go at random (keys from a few values, so that ties
// are common), the set is invalidated now and then and rebuilt when it cannot answer; after
// every step its entries, its flags and its answers must be the model's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <vector>

#include <cranium/random.hpp>

#include "best_set.hpp"

namespace cranium::detail {
namespace {

struct Live {
  double key;
  std::uint64_t sequence;
};

// The model's order: highest key first, ties oldest (lowest sequence) first.
std::vector<std::uint32_t> model_order(const std::map<std::uint32_t, Live>& live) {
  std::vector<std::uint32_t> slots;
  for (const auto& [slot, item] : live) slots.push_back(slot);
  std::sort(slots.begin(), slots.end(), [&](std::uint32_t a, std::uint32_t b) {
    const Live& x = live.at(a);
    const Live& y = live.at(b);
    return x.key > y.key || (x.key == y.key && x.sequence < y.sequence);
  });
  return slots;
}

std::vector<std::uint32_t> slots_of(std::span<const BestEntry> best) {
  std::vector<std::uint32_t> out;
  for (const BestEntry& b : best) out.push_back(b.slot);
  return out;
}

// partial: whether the run must meet a set holding fewer items than its limit while more exist
// (not with a limit of one, which is rebuilt whenever it empties, nor with room for every slot)
void run_against_model(std::uint64_t seed, std::size_t limit, std::size_t slots, int steps, bool partial = true) {
  Random rng(seed);
  BestSet set;
  bool flag_storage[4096] = {};
  ASSERT_LE(slots, std::size(flag_storage));
  const auto flag = [&](std::uint32_t slot) -> bool& { return flag_storage[slot]; };
  std::map<std::uint32_t, Live> live;
  std::vector<std::uint32_t> free_slots;
  for (std::uint32_t s = 0; s < slots; ++s) free_slots.push_back(static_cast<std::uint32_t>(slots - 1 - s));
  std::uint64_t sequence = 0;
  int rebuilds = 0, answered_without_rebuild = 0, fell_out = 0;

  for (int step = 0; step < steps; ++step) {
    const std::uint64_t op = rng.below(100);
    if (op < 55 && !free_slots.empty()) {
      // a newcomer; keys from five values, so that ties are common
      const std::uint32_t slot = free_slots.back();
      free_slots.pop_back();
      const Live item{static_cast<double>(rng.below(5)), ++sequence};
      live[slot] = item;
      set.insert(BestEntry{item.key, item.sequence, slot}, flag);
    } else if (op < 97 && !live.empty()) {
      // one leaves, the best more often than the others (they are what empties the set)
      std::uint32_t slot;
      if (rng.bernoulli(0.3)) {
        slot = model_order(live).front();
      } else {
        auto it = live.begin();
        std::advance(it, static_cast<std::ptrdiff_t>(rng.below(live.size())));
        slot = it->first;
      }
      live.erase(slot);
      free_slots.push_back(slot);
      set.erase(slot, flag);
    } else {
      set.invalidate(flag);  // a context command changed every key
    }

    // what a reader asks: the best k, rebuilding first when the set cannot answer
    const std::size_t k = 1 + rng.below(limit);
    if (set.answers(k)) {
      ++answered_without_rebuild;
    } else {
      ++rebuilds;
      set.begin_rebuild(limit, flag);
      // offered in any order: here a shuffled one
      std::vector<std::uint32_t> order;
      for (const auto& [slot, item] : live) order.push_back(slot);
      for (std::size_t i = order.size(); i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
      for (const std::uint32_t slot : order) set.offer(BestEntry{live[slot].key, live[slot].sequence, slot});
      set.end_rebuild(flag);
      ASSERT_TRUE(set.answers(k)) << "seed " << seed << ", step " << step;
      ASSERT_EQ(set.best().size(), std::min(limit, live.size())) << "a rebuild fills the set";
    }

    const std::vector<std::uint32_t> want = model_order(live);
    const std::vector<std::uint32_t> got = slots_of(set.best());
    ASSERT_EQ(set.live(), live.size()) << "seed " << seed << ", step " << step;
    ASSERT_LE(got.size(), limit);
    // the set is a prefix of the model's order: every item left out comes after its last
    ASSERT_TRUE(std::equal(got.begin(), got.end(), want.begin())) << "seed " << seed << ", step " << step;
    const std::size_t n = std::min(k, live.size());
    ASSERT_GE(got.size(), n) << "seed " << seed << ", step " << step << ": it answered for " << k;
    // the flags are exactly the set's members
    for (std::uint32_t s = 0; s < slots; ++s) {
      const bool member = std::find(got.begin(), got.end(), s) != got.end();
      ASSERT_EQ(flag_storage[s], member) << "seed " << seed << ", step " << step << ", slot " << s;
    }
    if (got.size() < want.size() && got.size() < limit) ++fell_out;  // answers with fewer than it could hold
  }
  // the run met every case: rebuilds, answers from the kept set, a set emptied below its limit
  EXPECT_GT(rebuilds, 10);
  EXPECT_GT(answered_without_rebuild, steps / 2);
  if (partial) {
    EXPECT_GT(fell_out, 0);
  }
}

TEST(BestSetModel, TheSetIsAlwaysThePrefixOfTheModelsOrderAndItsFlagsItsMembers) {
  for (std::uint64_t seed = 1; seed <= 8; ++seed) run_against_model(seed, 8, 64, 3000);
}

TEST(BestSetModel, ASetOfOneAndASetLargerThanTheItems) {
  for (std::uint64_t seed = 9; seed <= 12; ++seed) run_against_model(seed, 1, 32, 2000, false);
  for (std::uint64_t seed = 13; seed <= 16; ++seed) run_against_model(seed, 64, 40, 2000, false);
}

TEST(BestSet, ItCannotAnswerOnceMoreHaveLeftItThanRemain) {
  bool flags[10] = {};
  const auto flag = [&](std::uint32_t slot) -> bool& { return flags[slot]; };
  BestSet set;
  set.begin_rebuild(4, flag);
  set.end_rebuild(flag);
  for (std::uint32_t s = 0; s < 10; ++s) set.insert(BestEntry{static_cast<double>(s), s, s}, flag);
  // the four highest keys, highest first; the others are counted
  EXPECT_EQ(slots_of(set.best()), (std::vector<std::uint32_t>{9, 8, 7, 6}));
  EXPECT_EQ(set.live(), 10u);
  EXPECT_TRUE(flags[6] && !flags[5]);
  // one outside leaves: nothing changes; three of the best leave: it answers for one only
  set.erase(2, flag);
  for (const std::uint32_t s : {9u, 7u, 8u}) set.erase(s, flag);
  EXPECT_EQ(slots_of(set.best()), (std::vector<std::uint32_t>{6}));
  EXPECT_TRUE(set.answers(1));
  EXPECT_FALSE(set.answers(2));
  // a newcomer that beats the last enters even so; one that does not stays outside
  set.insert(BestEntry{3.5, 20, 9}, flag);
  set.insert(BestEntry{7.0, 21, 7}, flag);
  EXPECT_EQ(slots_of(set.best()), (std::vector<std::uint32_t>{7, 6}));
  EXPECT_FALSE(flags[9]);
  // ties: the older first
  set.insert(BestEntry{7.0, 19, 8}, flag);
  EXPECT_EQ(slots_of(set.best()), (std::vector<std::uint32_t>{8, 7, 6}));
  // invalidated, it answers for nothing and unmarks what it held, and keeps the count
  set.invalidate(flag);
  EXPECT_FALSE(set.answers(1));
  EXPECT_TRUE(set.best().empty());
  EXPECT_FALSE(flags[8] || flags[7] || flags[6]);
  EXPECT_EQ(set.live(), 9u);
}

TEST(BestSet, AnEmptyValidSetTakesNewcomersUntilItIsFull) {
  bool flags[4] = {};
  const auto flag = [&](std::uint32_t slot) -> bool& { return flags[slot]; };
  BestSet set;
  set.insert(BestEntry{1.0, 1, 0}, flag);  // invalid: counted only
  EXPECT_TRUE(set.best().empty());
  set.erase(0, flag);
  set.begin_rebuild(2, flag);
  set.end_rebuild(flag);
  EXPECT_TRUE(set.answers(2));  // it holds every item: none
  set.insert(BestEntry{1.0, 2, 1}, flag);
  set.insert(BestEntry{0.5, 3, 2}, flag);  // lower, but the set holds every item and has room
  set.insert(BestEntry{0.1, 4, 3}, flag);  // full: stays outside
  EXPECT_EQ(slots_of(set.best()), (std::vector<std::uint32_t>{1, 2}));
  EXPECT_TRUE(flags[1] && flags[2] && !flags[3]);
}

}  // namespace
}  // namespace cranium::detail
