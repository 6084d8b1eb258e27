// OrderedQueue (src/cranium/src/ordered_queue.hpp), the free-running run queue, checked
// against a model (its live entries, searched for the first): priorities from a few values,
// so that ties are common and arrivals are both in and out of order, and entries going stale
// inside the queue as a re-queued processor's do.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include <cranium/random.hpp>

#include "ordered_queue.hpp"

namespace cranium::detail {
namespace {

struct Entry {
  int priority;
  std::uint64_t order;  // first in, first out among equals
  std::uint32_t id;
  bool operator<(const Entry& o) const {  // comes out first
    return priority > o.priority || (priority == o.priority && order < o.order);
  }
};

TEST(OrderedQueue, GivesTheFirstLiveEntryAsASortedModelDoes) {
  Random rng(23);
  OrderedQueue<Entry> queue;
  std::vector<Entry> model;          // the live entries
  std::vector<bool> live(1u << 20);  // by id
  std::uint64_t order = 0;
  std::uint32_t next_id = 0;
  const auto stale = [&](const Entry& e) { return !live[e.id]; };
  for (int step = 0; step < 100000; ++step) {
    const double u = rng.uniform();
    if (u < 0.5) {
      // mostly in order (the same priority as the last), sometimes out of order
      const int priority = rng.uniform() < 0.8 ? 1 : static_cast<int>(rng.uniform() * 4);
      const Entry e{priority, order++, next_id++};
      live[e.id] = true;
      queue.push(e);
      model.push_back(e);
    } else if (u < 0.6 && !model.empty()) {
      // an entry goes stale without leaving the queue (its processor was re-queued)
      const auto gone = model.begin() + static_cast<std::ptrdiff_t>(rng.uniform() * static_cast<double>(model.size()));
      live[gone->id] = false;
      model.erase(gone);
    } else {
      const auto first_live = std::min_element(model.begin(), model.end());
      const Entry* first = queue.first(stale);
      if (first_live == model.end()) {
        ASSERT_EQ(first, nullptr) << "step " << step;
        continue;
      }
      ASSERT_NE(first, nullptr) << "step " << step;
      ASSERT_EQ(first->id, first_live->id) << "step " << step;
      live[first->id] = false;
      queue.pop(first);
      model.erase(first_live);
    }
  }
}

}  // namespace
}  // namespace cranium::detail
