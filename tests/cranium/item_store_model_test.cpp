// The item store's orders (src/cranium/src/item_store.cpp), checked through the public
// interface against a brute-force model of the rules in workspace.hpp: after every cycle the
// live items must be exactly the model's, with the model's activations.
#include <cranium/cranium.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

#include "test_support.hpp"

namespace cranium {
namespace {

using namespace cranium::testing;

// The rules, written the slow and obvious way.
class Model {
 public:
  struct Item {
    double x, y, salience, base;
    TimeMs created, expires;
    bool competes;
  };
  explicit Model(WorkspaceParams p) : p_(p) {}

  void post(std::uint64_t sequence, double x, double y, double salience, TimeMs ttl, TimeMs now,
            bool competes = true) {
    expire(now);
    items_[sequence] = Item{x, y, salience, base(x, y, salience, now), now, now + ttl, competes};
    while (items_.size() > p_.capacity) {
      auto lowest = items_.begin();  // ties: the oldest, which comes first in the map
      for (auto it = items_.begin(); it != items_.end(); ++it) {
        if (activation(it->second, now) < activation(lowest->second, now)) lowest = it;
      }
      items_.erase(lowest);
    }
  }
  void focus(const ContextCommand& c, TimeMs now) {
    context_ = c;
    for (auto& [seq, item] : items_) item.base = base(item.x, item.y, item.salience, now);
  }
  void expire(TimeMs now) {
    std::erase_if(items_, [&](const auto& e) { return e.second.expires <= now; });
  }
  double activation(const Item& i, TimeMs now) const {
    return i.base * std::exp(-p_.decay_rate_per_s * (now - i.created) / 1000.0);
  }
  const std::map<std::uint64_t, Item>& items() const { return items_; }
  // The competition: the k most active competing items at or above the item threshold,
  // ties oldest first.
  std::vector<std::uint64_t> winners(std::size_t k, TimeMs now) const {
    std::vector<std::pair<double, std::uint64_t>> ranked;
    for (const auto& [seq, item] : items_) {
      const double a = activation(item, now);
      if (item.competes && a >= p_.item_threshold) ranked.emplace_back(-a, seq);
    }
    std::sort(ranked.begin(), ranked.end());
    std::vector<std::uint64_t> out;
    for (std::size_t i = 0; i < k && i < ranked.size(); ++i) out.push_back(ranked[i].second);
    return out;
  }
  // The competition record's candidates of the competing type: how many there are, and the
  // n most active of them whatever the threshold, ties oldest first.
  std::pair<std::size_t, std::vector<std::uint64_t>> candidates(std::size_t n, TimeMs now) const {
    std::vector<std::pair<double, std::uint64_t>> ranked;
    for (const auto& [seq, item] : items_) {
      if (item.competes) ranked.emplace_back(-activation(item, now), seq);
    }
    std::sort(ranked.begin(), ranked.end());
    std::vector<std::uint64_t> out;
    for (std::size_t i = 0; i < n && i < ranked.size(); ++i) out.push_back(ranked[i].second);
    return {ranked.size(), out};
  }

 private:
  double base(double x, double y, double salience, TimeMs now) const {
    double r = p_.neutral_relevance;
    if (context_) {
      ContextIndex index = at(x, y);
      index.set_time(now);
      if (const auto d = context_distance(index, *context_)) r = context_->kernel(*d);
    }
    return p_.salience_weight * salience + (1 - p_.salience_weight) * r;
  }
  WorkspaceParams p_;
  std::optional<ContextCommand> context_;
  std::map<std::uint64_t, Item> items_;
};

// Random posts of two types (Ping competes, Pong does not), context commands and changes of
// winners_per_cycle; after every cycle the live items, their activations, the winners and the
// competition record's candidates must be the model's.
void run_against_model(std::uint64_t seed, std::size_t capacity, double decay, int steps = 300,
                       std::uint64_t max_posts = 5) {
  AgentClock clock;
  SequentialExecutor executor;
  WorkspaceParams p;
  p.capacity = capacity;
  p.decay_rate_per_s = decay;
  p.item_ttl_ms = 700;
  MemoryTraceSink sink;
  auto ws = WorkspaceBuilder("physical", clock, executor)
                .set_params(p)
                .set_trace(&sink, kTraceCompetition)
                .accept_external<Ping>()
                .accept_external<Pong>()
                .compete_over({type_of<Ping>()})
                .build();
  Model model(p);
  std::size_t winners_per_cycle = p.winners_per_cycle;
  Random reads(seed + 1000);
  const int first_typed_read = static_cast<int>(reads.below(static_cast<std::uint64_t>(steps)));
  Random rng(seed);
  std::uint64_t sequence = 0;
  for (int step = 0; step < steps; ++step) {
    clock.advance_by(static_cast<TimeMs>(rng.below(60)));
    const TimeMs now = clock.now();
    const int posts = static_cast<int>(rng.below(max_posts + 1));
    for (int k = 0; k < posts; ++k) {
      const double x = rng.uniform(-5, 5), y = rng.uniform(-5, 5), s = rng.uniform();
      // mostly the default ttl (in order), sometimes a shorter or longer one (out of order)
      const TimeMs ttl = rng.bernoulli(0.7) ? 700 : static_cast<TimeMs>(1 + rng.below(1500));
      PostOptions o = located(x, y);
      o.salience = s;
      o.ttl_ms = ttl;
      const bool competes = rng.bernoulli(0.8);
      if (competes) ws->post(Ping(static_cast<int>(sequence)), o);
      else ws->post(Pong(static_cast<int>(sequence)), o);
      model.post(++sequence, x, y, s, ttl, now, competes);
    }
    if (step % 40 == 13) {
      // few winners, many, and more than the store keeps ready
      const std::size_t choices[] = {1, 3, 7, 64, 65, 200};
      winners_per_cycle = choices[rng.below(6)];
      ParameterCommand c;
      c.winners_per_cycle = winners_per_cycle;
      ws->command(c);
    }
    if (step % 25 == 24) {
      const ContextCommand c = focus_on(rng.uniform(-5, 5), rng.uniform(-5, 5),
                                        Kernel{Kernel::Shape::gaussian, rng.uniform(0.5, 4)});
      ws->command(c);
      model.focus(c, now);
    }
    const CycleReport report = ws->run_cycle();
    model.expire(now);
    std::vector<std::uint64_t> winners;
    for (const ItemView& v : report.winners) winners.push_back(sequence_of(v->id));
    ASSERT_EQ(winners, model.winners(winners_per_cycle, now)) << "seed " << seed << ", step " << step;
    {
      // the record lists the best two pings, more when more of them won, and how many there are
      const std::vector<std::string> lines = sink.lines();
      ASSERT_FALSE(lines.empty());
      const nlohmann::json record = nlohmann::json::parse(lines.back());
      ASSERT_EQ(record["ev"], "competition");
      sink.clear();
      const auto [n, best] = model.candidates(std::max<std::size_t>(2, winners.size()), now);
      if (n == 0 || winners_per_cycle == 0) {
        ASSERT_FALSE(record["candidates"].contains("ping")) << "seed " << seed << ", step " << step;
      } else {
        const nlohmann::json& pings = record["candidates"]["ping"];
        ASSERT_EQ(pings["n"].get<std::size_t>(), n) << "seed " << seed << ", step " << step;
        std::vector<std::uint64_t> listed;
        for (const nlohmann::json& e : pings["best"]) listed.push_back(sequence_of(e[0].get<ItemId>()));
        ASSERT_EQ(listed, best) << "seed " << seed << ", step " << step;
      }
      ASSERT_FALSE(record["candidates"].contains("pong")) << "pongs do not compete";
    }

    std::vector<std::uint64_t> live;
    for (const ItemView& v : ws->items()) live.push_back(sequence_of(v->id));
    ASSERT_TRUE(std::is_sorted(live.rbegin(), live.rend())) << "items() is newest first";
    std::sort(live.begin(), live.end());
    // lookups by id find exactly the live items (the commit order drops and compacts); every
    // id ever posted each tenth step, the most recent 1,500 (more than can live) otherwise
    const std::uint64_t from = step % 10 == 0 || sequence <= 1500 ? 1 : sequence - 1500;
    for (std::uint64_t seq = from; seq <= sequence; ++seq) {
      ASSERT_EQ(ws->find(seq).has_value(), std::binary_search(live.begin(), live.end(), seq))
          << "seed " << seed << ", step " << step << ", item " << seq;
    }
    std::vector<std::uint64_t> expected;
    for (const auto& [seq, item] : model.items()) expected.push_back(seq);
    ASSERT_EQ(live, expected) << "seed " << seed << ", step " << step;
    // reads by type, from a step on (the store keeps a type's own order from its first read)
    if (step >= first_typed_read) {
      for (const bool pings : {true, false}) {
        std::vector<std::uint64_t> of_type;
        for (const ItemView& v : ws->items(pings ? type_of<Ping>() : type_of<Pong>())) of_type.push_back(sequence_of(v->id));
        ASSERT_TRUE(std::is_sorted(of_type.rbegin(), of_type.rend())) << "items(type) is newest first";
        std::vector<std::uint64_t> want;
        for (const auto& [seq, item] : model.items()) {
          if (item.competes == pings) want.push_back(seq);
        }
        std::sort(of_type.begin(), of_type.end());
        ASSERT_EQ(of_type, want) << "seed " << seed << ", step " << step << (pings ? ", pings" : ", pongs");
      }
    }
    for (const ItemView& v : ws->items()) {
      const double want = model.activation(model.items().at(sequence_of(v->id)), now);
      ASSERT_NEAR(v.activation, want, 1e-12) << "seed " << seed << ", step " << step;
    }
  }
  EXPECT_GT(ws->stats().evicted, 0u);
  EXPECT_GT(ws->stats().expired, 0u);
}

TEST(ItemStoreModel, EvictionAndExpiryMatchTheRulesUnderRandomTraffic) {
  for (std::uint64_t seed = 1; seed <= 6; ++seed) run_against_model(seed, 40, 0.3);
}

TEST(ItemStoreModel, TightCapacityWithoutDecay) {
  for (std::uint64_t seed = 7; seed <= 10; ++seed) run_against_model(seed, 5, 0.0);
}

TEST(ItemStoreModel, MoreItemsThanTheStoreKeepsReadyForTheCompetition) {
  // capacity past the store's set of best items: winners leave it by expiry and eviction
  for (std::uint64_t seed = 11; seed <= 13; ++seed) run_against_model(seed, 300, 0.3, 120, 30);
  run_against_model(14, 300, 0.0, 120, 30);  // no decay: the most salient win until they expire
}

// A workspace of pings alone, with no threshold on items.
struct Pings {
  Pings(std::size_t capacity, double decay_rate_per_s, TimeMs ttl_ms) {
    WorkspaceParams p;
    p.capacity = capacity;
    p.decay_rate_per_s = decay_rate_per_s;
    p.item_ttl_ms = ttl_ms;
    p.item_threshold = 0.0;
    ws = WorkspaceBuilder("physical", clock, executor).set_params(p).accept_external<Ping>().build();
  }
  AgentClock clock;
  SequentialExecutor executor;
  std::unique_ptr<Workspace> ws;
};

TEST(ItemStoreModel, FastDecayOverALongRunMovesTheEpochSafely) {
  // 50 per second over minutes of agent time: growth would overflow without epoch moves
  Pings pings(3, 50.0, 1'000'000);
  AgentClock& clock = pings.clock;
  Workspace* ws = pings.ws.get();
  for (int n = 0; n < 200; ++n) {
    ws->post(Ping(n), with_salience(n % 2 ? 1.0 : 0.0));
    ws->run_cycle();
    clock.advance_by(1000);  // 50 e-folds per step
  }
  // the three newest survive: older ones are e^-50 per second lower, whatever their salience
  std::vector<int> left;
  for (const ItemView& v : ws->items()) {
    left.push_back(v->as<Ping>().n);
    EXPECT_TRUE(std::isfinite(v.activation));
  }
  EXPECT_EQ(left, (std::vector<int>{199, 198, 197}));
  ws->post(Ping(1000), with_salience(1.0));
  ws->run_cycle();
  EXPECT_DOUBLE_EQ(ws->items().at(0).activation, 0.75);
}

TEST(ItemStoreModel, EqualActivationsAfterAContextCommandGoOldestFirst) {
  // Freed slots are used again newest first, so the store's first slots come to hold newer
  // items than the next ones; with every activation equal, a context command's re-ordering
  // (by blocks of slots, each with its lowest item) must still evict the oldest first.
  Pings pings(16, 0.0, 100000);
  Workspace& ws = *pings.ws;
  const auto post = [&](int n, TimeMs ttl) {
    PostOptions o = located(1.0, 1.0);
    o.salience = 0.5;
    o.ttl_ms = ttl;
    ws.post(Ping(n), o);
  };
  for (int n = 0; n < 4; ++n) post(n, 10);        // the first slots, soon free again
  for (int n = 4; n < 16; ++n) post(n, 100000);
  pings.clock.advance_by(20);
  ws.run_cycle();                                 // 0..3 expire
  for (int n = 16; n < 20; ++n) post(n, 100000);  // into the first slots
  ws.command(focus_on(0.0, 0.0, Kernel{Kernel::Shape::inverse, 2.0}));
  for (int n = 20; n < 24; ++n) post(n, 100000);  // each evicts the oldest: 4, 5, 6, 7
  ws.run_cycle();
  std::vector<int> left;
  for (const ItemView& v : ws.items()) left.push_back(v->as<Ping>().n);
  std::sort(left.begin(), left.end());
  std::vector<int> expected;
  for (int n = 8; n < 24; ++n) expected.push_back(n);
  EXPECT_EQ(left, expected);
}

}  // namespace
}  // namespace cranium
