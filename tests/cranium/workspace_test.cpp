// Posting, activation, decay, thresholds, expiry, eviction, commands, ports and reads
// (src/cranium/src/workspace.cpp, workspace_commands.cpp), in rounds scheduling on the
// deterministic executor.
#include <cranium/cranium.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "test_support.hpp"

namespace cranium {
namespace {

using namespace cranium::testing;

// Default parameters: salience weight 0.5, neutral relevance 0.5, decay 0.1 per second.
double expected_activation(double salience, double relevance, double age_s, double decay = 0.1) {
  return std::exp(-decay * age_s) * (0.5 * salience + 0.5 * relevance);
}

class WorkspaceTest : public ::testing::Test {
 protected:
  AgentClock clock;
  SequentialExecutor executor;

  WorkspaceBuilder builder(const std::string& name = "physical") {
    return WorkspaceBuilder(name, clock, executor);
  }
  // A workspace that accepts pings and has no processors.
  std::unique_ptr<Workspace> pings(WorkspaceParams params = {}) {
    return builder().set_id(1).set_params(params).accept_external<Ping>("sonar").build();
  }
  static ItemView only(const Workspace& ws) {
    const auto all = ws.items();
    EXPECT_EQ(all.size(), 1u);
    return all.at(0);
  }
  static double activation_of(const Workspace& ws, ItemId id) {
    const auto v = ws.find(id);
    EXPECT_TRUE(v) << "item " << id << " is not live";
    return v ? v->activation : -1.0;
  }
};

// --- posting --------------------------------------------------------------------------

TEST_F(WorkspaceTest, CommittedItemGetsIdTimeProducerAndDefaultSalience) {
  auto ws = pings();
  clock.advance_to(1500);
  ws->post(Ping(7));
  ws->run_cycle();
  const ItemView v = only(*ws);
  EXPECT_EQ(workspace_of(v->id), 1);
  EXPECT_EQ(sequence_of(v->id), 1u);
  EXPECT_EQ(v->created_ms, 1500);
  EXPECT_EQ(v->index.time(), 1500);  // the index's time defaults to creation
  EXPECT_EQ(v->expires_ms, 1500 + 10000);
  EXPECT_EQ(v->producer, "sonar");
  EXPECT_EQ(v->salience, 0.5);
  EXPECT_EQ(v->signal, Signal::none);
  EXPECT_EQ(v->as<Ping>().n, 7);
  EXPECT_DOUBLE_EQ(v.activation, expected_activation(0.5, 0.5, 0.0));
}

TEST_F(WorkspaceTest, ExplicitIndexTimeAndTtlAreKept) {
  auto ws = pings();
  clock.advance_to(900);
  PostOptions o = located(1, 2);
  o.index.set_time(400);
  o.ttl_ms = 50;
  ws->post(Ping(), o);
  ws->run_cycle();
  const ItemView v = only(*ws);
  EXPECT_EQ(v->index.time(), 400);
  EXPECT_EQ(v->created_ms, 900);
  EXPECT_EQ(v->expires_ms, 950);
  EXPECT_EQ(*v->index.primary(), (Referent{1, 2, 0}));
}

TEST_F(WorkspaceTest, RoundsPostsWaitInTheInboxUntilTheNextCycle) {
  auto ws = pings();
  ws->post(Ping(1));
  ws->post(Ping(2));
  EXPECT_TRUE(ws->items().empty());
  EXPECT_EQ(ws->stats().posted, 0u);
  const CycleReport report = ws->run_cycle();
  EXPECT_EQ(report.committed, 2u);
  const auto all = ws->items();  // newest first
  ASSERT_EQ(all.size(), 2u);
  EXPECT_EQ(all[0]->as<Ping>().n, 2);
  EXPECT_EQ(all[1]->as<Ping>().n, 1);
  EXPECT_LT(all[1]->id, all[0]->id);
  EXPECT_EQ(ws->stats().posted, 2u);
  EXPECT_EQ(ws->stats().live_items, 2u);
}

TEST_F(WorkspaceTest, PostingATypeNotAcceptedFromOutsideIsAWiringError) {
  auto ws = pings();
  try {
    ws->post(Pong(1));
    FAIL() << "posting an unaccepted type did not throw";
  } catch (const WiringError& e) {
    EXPECT_NE(std::string(e.what()).find("'pong'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'physical'"), std::string::npos) << e.what();
  }
}

TEST_F(WorkspaceTest, BadPostsAreRejectedWithTheReason) {
  auto ws = pings();
  const auto rejected_for = [](auto post, const std::string& reason) {
    try {
      post();
      ADD_FAILURE() << "accepted; expected a rejection for: " << reason;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(reason), std::string::npos) << e.what();
    }
  };
  rejected_for([&] { ws->post(type_of<Ping>(), nullptr); }, "has no payload");
  rejected_for([&] { ws->post(Ping(), with_salience(1.5)); }, "expected a value in [0, 1]");
  rejected_for([&] { ws->post(Ping(), with_salience(-0.1)); }, "expected a value in [0, 1]");
  rejected_for([&] { ws->post(Ping(), with_salience(NAN)); }, "expected a value in [0, 1]");
  PostOptions zero_ttl;
  zero_ttl.ttl_ms = 0;
  rejected_for([&] { ws->post(Ping(), zero_ttl); }, "has ttl 0 ms; expected a ttl > 0");
  rejected_for([&] { ws->post(Ping(), located(NAN, 0)); }, "context index with a NaN or infinite value");
  PostOptions two_wrongs = with_salience(2.0);  // the first problem is the one told
  two_wrongs.ttl_ms = -1;
  rejected_for([&] { ws->post(Ping(), two_wrongs); }, "has salience 2");
  ws->run_cycle();
  EXPECT_EQ(ws->stats().posted, 0u);
}

TEST_F(WorkspaceTest, FindReturnsLiveItemsOfThisWorkspaceOnly) {
  auto ws = pings();
  ws->post(Ping(3));
  ws->run_cycle();
  const ItemId id = only(*ws)->id;
  ASSERT_TRUE(ws->find(id));
  EXPECT_EQ(ws->find(id)->item->as<Ping>().n, 3);
  EXPECT_FALSE(ws->find(id + 1));
  EXPECT_FALSE(ws->find((ItemId{2} << 48) | sequence_of(id)));  // another workspace's id
}

// --- activation -----------------------------------------------------------------------

TEST_F(WorkspaceTest, ContextCommandRaisesNearItemsAndLowersFarOnes) {
  auto ws = pings();
  for (const double x : {1.0, 5.0, 20.0}) ws->post(Ping(static_cast<int>(x)), located(x, 0));
  ws->run_cycle();
  std::vector<ItemId> ids;
  for (const ItemView& v : ws->items()) ids.insert(ids.begin(), v->id);  // oldest first
  const double before = expected_activation(0.5, 0.5, 0.0);
  for (const ItemId id : ids) EXPECT_DOUBLE_EQ(activation_of(*ws, id), before);

  clock.advance_to(1000);
  ws->command(focus_on(0, 0, Kernel{Kernel::Shape::inverse, 2.0}));
  EXPECT_FALSE(ws->context());  // rounds: applied at the next cycle
  ws->run_cycle();
  ASSERT_TRUE(ws->context());
  const double neutral_now = expected_activation(0.5, 0.5, 1.0);
  const double near = activation_of(*ws, ids[0]);
  const double mid = activation_of(*ws, ids[1]);
  const double far = activation_of(*ws, ids[2]);
  EXPECT_DOUBLE_EQ(near, expected_activation(0.5, 1.0 / (1.0 + 1.0 / 2.0), 1.0));
  EXPECT_DOUBLE_EQ(mid, expected_activation(0.5, 1.0 / (1.0 + 5.0 / 2.0), 1.0));
  EXPECT_DOUBLE_EQ(far, expected_activation(0.5, 1.0 / (1.0 + 20.0 / 2.0), 1.0));
  EXPECT_GT(near, neutral_now);
  EXPECT_LT(mid, neutral_now);
  EXPECT_LT(far, mid);
  EXPECT_EQ(ws->stats().context_commands, 1u);
}

// The recompute after a command (with its passes made for a command that weighs a place
// alone, by kernel shape and for a location weight of 1) gives an item exactly the activation
// that a commit under the command gives its twin: for items with no referent, one, two and
// more than the store copies for the recompute (three), under each kernel, at location
// weight 1 and another, and under the same command with a dimension weight no item has
// (which takes the recompute's general way).
TEST_F(WorkspaceTest, ARecomputeGivesTheActivationACommitUnderTheCommandGives) {
  Random rng(17);
  for (const Kernel::Shape shape : {Kernel::Shape::inverse, Kernel::Shape::gaussian, Kernel::Shape::linear}) {
    for (const int way : {0, 1, 2}) {  // a place at weight 1, at another weight, the general way
      const bool general = way == 2;
      auto ws = pings();
      std::vector<PostOptions> places;
      for (int i = 0; i < 40; ++i) {
        PostOptions o;
        for (int k = 0; k < i % 4; ++k) o.index.add_referent({rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-1, 1)});
        o.salience = rng.uniform();
        places.push_back(o);
      }
      for (int i = 0; i < 40; ++i) ws->post(Ping(i), places[static_cast<std::size_t>(i)]);
      ws->run_cycle();  // the first forty committed with no context
      ContextCommand c = focus_on(rng.uniform(-5, 5), rng.uniform(-5, 5), Kernel{shape, rng.uniform(0.5, 4)});
      // (weight 1 is where more ways of reckoning agree; the default)
      if (way != 0) c.weights.location = rng.uniform(0.2, 3);
      if (general) c.weights.dimensions.push_back({Dimension("absent"), 1.0});
      ws->command(c);
      for (int i = 0; i < 40; ++i) ws->post(Ping(100 + i), places[static_cast<std::size_t>(i)]);
      ws->run_cycle();  // the command, then their twins, committed under it
      std::vector<std::optional<double>> recomputed(40), committed(40);
      for (const ItemView& v : ws->items()) {
        const int n = v->as<Ping>().n;
        (n < 100 ? recomputed[static_cast<std::size_t>(n)] : committed[static_cast<std::size_t>(n - 100)]) = v.activation;
      }
      for (std::size_t i = 0; i < 40; ++i) {
        ASSERT_TRUE(recomputed[i] && committed[i]) << i;
        EXPECT_EQ(*recomputed[i], *committed[i]) << "item " << i << ", kernel " << static_cast<int>(shape)
                                                 << (way == 0 ? ", weight 1" : general ? ", general way" : "");
      }
    }
  }
}

TEST_F(WorkspaceTest, ItemsCommittedUnderAContextGetTheirRelevanceAtOnce) {
  auto ws = pings();
  ws->command(focus_on(0, 0, Kernel{Kernel::Shape::gaussian, 1.0}));
  ws->post(Ping(), located(0, 2));  // after the command in the inbox: judged by it
  ws->run_cycle();
  EXPECT_DOUBLE_EQ(only(*ws).activation, expected_activation(0.5, std::exp(-2.0), 0.0));
}

TEST_F(WorkspaceTest, ItemsTheCommandSaysNothingAboutKeepNeutralRelevance) {
  auto ws = pings();
  ws->post(Ping());  // no referents: the location term has nothing to compare
  ws->command(focus_on(0, 0));
  ws->run_cycle();
  EXPECT_DOUBLE_EQ(only(*ws).activation, expected_activation(0.5, 0.5, 0.0));
}

TEST_F(WorkspaceTest, ActivationDecaysExponentiallyWithAge) {
  auto ws = pings();
  ws->post(Ping(), with_salience(0.8));
  ws->run_cycle();
  const ItemId id = only(*ws)->id;
  for (const TimeMs t : {0, 500, 2000, 7250}) {
    clock.advance_to(t);
    EXPECT_DOUBLE_EQ(activation_of(*ws, id), expected_activation(0.8, 0.5, t / 1000.0)) << t;
  }
}

TEST_F(WorkspaceTest, DecayRateCommandChangesHowFastActivationFalls) {
  auto ws = pings();
  ws->post(Ping());
  ws->run_cycle();
  const ItemId id = only(*ws)->id;
  clock.advance_to(3000);
  ParameterCommand faster;
  faster.decay_rate_per_s = 0.5;
  ws->command(faster);
  ws->run_cycle();
  EXPECT_DOUBLE_EQ(activation_of(*ws, id), expected_activation(0.5, 0.5, 3.0, 0.5));
  EXPECT_EQ(ws->params().decay_rate_per_s, 0.5);
  EXPECT_EQ(ws->stats().parameter_commands, 1u);
}

TEST_F(WorkspaceTest, MismatchAndNoveltyStartAtSignalSalience) {
  WorkspaceParams p;
  p.signal_salience = 0.9;
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .accept_external<Mismatch>()
                .accept_external<Novelty>()
                .accept_external<Match>()
                .build();
  ws->post(Mismatch());
  ws->post(Novelty());
  ws->post(Match());
  PostOptions flagged;
  flagged.signal = Signal::novelty;  // a per-item signal on an ordinary type
  ws->post(Ping(), flagged);
  ws->post(Ping());
  ws->run_cycle();
  const auto check = [&](ItemType type, Signal signal, double salience, std::size_t index = 0) {
    const auto v = ws->items(type).at(index);
    EXPECT_EQ(v->signal, signal) << type->name;
    EXPECT_EQ(v->salience, salience) << type->name;
    EXPECT_DOUBLE_EQ(v.activation, expected_activation(salience, 0.5, 0.0)) << type->name;
  };
  check(type_of<Mismatch>(), Signal::mismatch, 0.9);
  check(type_of<Novelty>(), Signal::novelty, 0.9);
  check(type_of<Match>(), Signal::match, 0.5);
  check(type_of<Ping>(), Signal::none, 0.5, 0);
  check(type_of<Ping>(), Signal::novelty, 0.9, 1);
  EXPECT_GT(ws->items(type_of<Mismatch>())[0].activation, ws->items(type_of<Match>())[0].activation);
}

// --- expiry and eviction --------------------------------------------------------------

TEST_F(WorkspaceTest, ItemsExpireAfterTheirTtl) {
  WorkspaceParams p;
  p.item_ttl_ms = 1000;
  MemoryTraceSink sink;
  auto ws = builder().set_params(p).set_trace(&sink, kTraceDrop).accept_external<Ping>().build();
  ws->post(Ping(1));
  PostOptions longer;
  longer.ttl_ms = 5000;
  ws->post(Ping(2), longer);
  ws->run_cycle();
  clock.advance_to(999);
  ws->run_cycle();
  EXPECT_EQ(ws->items().size(), 2u);
  clock.advance_to(1000);
  EXPECT_EQ(ws->items().size(), 1u);  // reads leave expired items out at once
  ws->run_cycle();
  EXPECT_EQ(ws->stats().expired, 1u);
  EXPECT_EQ(ws->stats().live_items, 1u);
  EXPECT_EQ(only(*ws)->as<Ping>().n, 2);
  ASSERT_EQ(sink.lines().size(), 1u);
  EXPECT_NE(sink.lines()[0].find(R"("ev":"expire")"), std::string::npos);
  clock.advance_to(5000);
  ws->run_cycle();
  EXPECT_TRUE(ws->items().empty());
  EXPECT_EQ(ws->stats().expired, 2u);
}

TEST_F(WorkspaceTest, ItemsExpireInTtlOrderWhateverTheOrderTheyCameIn) {
  MemoryTraceSink sink;
  auto ws = builder().set_trace(&sink, kTraceDrop).accept_external<Ping>().build();
  for (const auto& [n, ttl] : std::vector<std::pair<int, TimeMs>>{{1, 900}, {2, 100}, {3, 500}, {4, 300}}) {
    PostOptions o;
    o.ttl_ms = ttl;
    ws->post(Ping(n), o);
  }
  ws->run_cycle();
  std::vector<std::vector<int>> left;
  for (const TimeMs t : {100, 300, 500, 900}) {
    clock.advance_to(t);
    ws->run_cycle();
    left.emplace_back();
    for (const ItemView& v : ws->items()) left.back().push_back(v->as<Ping>().n);
  }
  EXPECT_EQ(left, (std::vector<std::vector<int>>{{4, 3, 1}, {3, 1}, {1}, {}}));
  EXPECT_EQ(sink.lines().size(), 4u);
}

TEST_F(WorkspaceTest, TtlCommandAppliesToItemsCommittedAfterIt) {
  auto ws = pings();
  ws->post(Ping(1));
  ws->run_cycle();
  ParameterCommand shorter;
  shorter.item_ttl_ms = 100;
  ws->command(shorter);
  ws->post(Ping(2));
  ws->run_cycle();
  EXPECT_EQ(ws->params().item_ttl_ms, 100);
  clock.advance_to(100);
  ws->run_cycle();
  EXPECT_EQ(only(*ws)->as<Ping>().n, 1);  // the older item keeps the ttl it was given
}

TEST_F(WorkspaceTest, PastCapacityTheLowestActivationItemIsEvictedFirst) {
  WorkspaceParams p;
  p.capacity = 3;
  MemoryTraceSink sink;
  auto ws = builder().set_params(p).set_trace(&sink, kTraceDrop).accept_external<Ping>().build();
  for (const auto& [n, s] : std::vector<std::pair<int, double>>{{1, 0.9}, {2, 0.2}, {3, 0.5}}) {
    ws->post(Ping(n), with_salience(s));
  }
  ws->run_cycle();
  EXPECT_EQ(ws->stats().evicted, 0u);
  ws->post(Ping(4), with_salience(0.7));  // evicts 2 (0.2)
  ws->post(Ping(5), with_salience(0.1));  // the lowest itself: evicted on arrival
  ws->post(Ping(6), with_salience(0.6));  // evicts 3 (0.5)
  ws->run_cycle();
  std::vector<int> left;
  for (const ItemView& v : ws->items()) left.push_back(v->as<Ping>().n);
  EXPECT_EQ(left, (std::vector<int>{6, 4, 1}));
  EXPECT_EQ(ws->stats().evicted, 3u);
  EXPECT_EQ(ws->stats().live_items, 3u);
  std::vector<std::uint64_t> evicted;
  for (const std::string& line : sink.lines()) {
    ASSERT_NE(line.find(R"("ev":"evict")"), std::string::npos) << line;
    evicted.push_back(sequence_of(std::stoull(line.substr(line.find(R"("id":)") + 5))));
  }
  EXPECT_EQ(evicted, (std::vector<std::uint64_t>{2, 5, 3}));
}

TEST_F(WorkspaceTest, EvictionTiesGoToTheOldestItem) {
  WorkspaceParams p;
  p.capacity = 2;
  p.decay_rate_per_s = 0.0;  // same activation for all, whatever their age
  auto ws = pings(p);
  for (int n = 1; n <= 4; ++n) {
    ws->post(Ping(n));
    clock.advance_by(10);
    ws->run_cycle();
  }
  std::vector<int> left;
  for (const ItemView& v : ws->items()) left.push_back(v->as<Ping>().n);
  EXPECT_EQ(left, (std::vector<int>{4, 3}));
}

TEST_F(WorkspaceTest, OlderItemsDecayedFurtherAreEvictedFirst) {
  WorkspaceParams p;
  p.capacity = 2;
  auto ws = pings(p);
  ws->post(Ping(1), with_salience(0.6));
  ws->run_cycle();
  clock.advance_to(5000);  // 1 has decayed to below 0.5
  ws->post(Ping(2), with_salience(0.5));
  ws->post(Ping(3), with_salience(0.5));
  ws->run_cycle();
  std::vector<int> left;
  for (const ItemView& v : ws->items()) left.push_back(v->as<Ping>().n);
  EXPECT_EQ(left, (std::vector<int>{3, 2}));
}

TEST_F(WorkspaceTest, EvictionOrderFollowsTheContextInForce) {
  WorkspaceParams p;
  p.capacity = 3;
  auto ws = pings(p);
  ws->post(Ping(1), located(0, 0));
  ws->post(Ping(2), located(50, 0));
  ws->post(Ping(3), located(100, 0));
  ws->run_cycle();
  ws->command(focus_on(100, 0));  // 1 becomes the least relevant
  ws->post(Ping(4), located(60, 0));
  ws->run_cycle();
  std::vector<int> left;
  for (const ItemView& v : ws->items()) left.push_back(v->as<Ping>().n);
  EXPECT_EQ(left, (std::vector<int>{4, 3, 2}));
}

TEST_F(WorkspaceTest, EvictedInputIsNotDelivered) {
  WorkspaceParams p;
  p.capacity = 2;
  Recorder seen;
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}}, seen.fn()))
                .build();
  ws->post(Ping(1), with_salience(0.1));
  ws->post(Ping(2), with_salience(0.9));
  ws->post(Ping(3), with_salience(0.8));  // evicts 1 before the reader runs
  ws->run_cycle();
  ASSERT_EQ(seen.calls.size(), 1u);
  std::vector<int> got;
  for (const ItemView& v : seen.calls[0]) got.push_back(v->as<Ping>().n);
  EXPECT_EQ(got, (std::vector<int>{2, 3}));
  EXPECT_EQ(ws->stats().delivered, 2u);
  EXPECT_EQ(ws->stats().evicted, 1u);
}

TEST_F(WorkspaceTest, ShrinkingCapacityByCommandEvictsTheLowest) {
  auto ws = pings();
  for (int n = 1; n <= 5; ++n) ws->post(Ping(n), with_salience(n / 10.0));
  ws->run_cycle();
  ParameterCommand shrink;
  shrink.capacity = 2;
  ws->command(shrink);
  ws->run_cycle();
  std::vector<int> left;
  for (const ItemView& v : ws->items()) left.push_back(v->as<Ping>().n);
  EXPECT_EQ(left, (std::vector<int>{5, 4}));
  EXPECT_EQ(ws->stats().evicted, 3u);
  EXPECT_EQ(ws->params().capacity, 2u);
}

TEST_F(WorkspaceTest, ManyPostsPastCapacityKeepTheHighest) {
  WorkspaceParams p;
  p.capacity = 100;
  p.decay_rate_per_s = 0.0;
  auto ws = pings(p);
  Random rng(11);
  std::vector<double> saliences;
  for (int n = 0; n < 2000; ++n) {
    const double s = rng.uniform();
    saliences.push_back(s);
    ws->post(Ping(n), with_salience(s));
  }
  ws->run_cycle();
  std::sort(saliences.rbegin(), saliences.rend());
  std::vector<double> kept;
  for (const ItemView& v : ws->items()) kept.push_back(v->salience);
  std::sort(kept.rbegin(), kept.rend());
  saliences.resize(100);
  EXPECT_EQ(kept, saliences);
  EXPECT_EQ(ws->stats().evicted, 1900u);
}

TEST_F(WorkspaceTest, BadParameterCommandsAreRejected) {
  auto ws = pings();
  ParameterCommand bad;
  bad.item_threshold = 1.5;
  try {
    ws->command(bad);
    FAIL() << "item_threshold 1.5 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("item_threshold"), std::string::npos) << e.what();
  }
  ParameterCommand zero;
  zero.capacity = 0;
  EXPECT_THROW(ws->command(zero), std::invalid_argument);
  ParameterCommand negative;
  negative.decay_rate_per_s = -1;
  EXPECT_THROW(ws->command(negative), std::invalid_argument);
  ParameterCommand ttl;
  ttl.item_ttl_ms = 0;
  EXPECT_THROW(ws->command(ttl), std::invalid_argument);
  ws->run_cycle();
  EXPECT_EQ(ws->stats().parameter_commands, 0u);
}

TEST_F(WorkspaceTest, BadContextCommandsAreRejected) {
  auto ws = pings();
  ContextCommand zero_scale = focus_on(0, 0, Kernel{Kernel::Shape::inverse, 0.0});
  EXPECT_THROW(ws->command(zero_scale), std::invalid_argument);
  EXPECT_THROW(ws->command(focus_on(INFINITY, 0)), std::invalid_argument);
}

// --- processors and thresholds --------------------------------------------------------

TEST_F(WorkspaceTest, ProcessorUnderThresholdIsNotRunUntilAContextCommandRaisesItsInput) {
  WorkspaceParams p;
  p.processor_threshold = 0.6;
  Recorder seen;
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}}, seen.fn()))
                .build();
  ws->post(Ping(1), located(3, 0));
  ws->run_cycle();
  EXPECT_TRUE(seen.calls.empty());
  EXPECT_DOUBLE_EQ(ws->processor_activation("reader"), expected_activation(0.5, 0.5, 0.0));
  ws->run_cycle();
  EXPECT_TRUE(seen.calls.empty());  // still pending, still under threshold

  ws->command(focus_on(3, 0));  // relevance 1: activation 0.75
  ws->run_cycle();
  ASSERT_EQ(seen.calls.size(), 1u);
  EXPECT_EQ(seen.calls[0].at(0)->as<Ping>().n, 1);
  EXPECT_DOUBLE_EQ(seen.calls[0][0].activation, expected_activation(0.5, 1.0, 0.0));
  EXPECT_EQ(ws->processor_activation("reader"), 0.0);  // nothing pending any more
  EXPECT_EQ(ws->stats().invocations, 1u);
}

TEST_F(WorkspaceTest, LoweringTheProcessorThresholdLetsAPendingProcessorRun) {
  WorkspaceParams p;
  p.processor_threshold = 0.9;
  Recorder seen;
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}}, seen.fn()))
                .build();
  ws->post(Ping(1));
  ws->run_cycle();
  EXPECT_TRUE(seen.calls.empty());
  ParameterCommand lower;
  lower.processor_threshold = 0.3;
  ws->command(lower);
  ws->run_cycle();
  EXPECT_EQ(seen.calls.size(), 1u);
}

TEST_F(WorkspaceTest, ItemsUnderTheItemThresholdAreNotDelivered) {
  WorkspaceParams p;
  p.item_threshold = 0.4;
  p.processor_threshold = 0.1;
  Recorder seen;
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}}, seen.fn()))
                .build();
  ws->post(Ping(1), with_salience(0.0));  // activation 0.25
  ws->post(Ping(2), with_salience(1.0));  // activation 0.75
  ws->run_cycle();
  ASSERT_EQ(seen.calls.size(), 1u);
  ASSERT_EQ(seen.calls[0].size(), 1u);
  EXPECT_EQ(seen.calls[0][0]->as<Ping>().n, 2);
  EXPECT_EQ(ws->stats().below_threshold, 1u);
  EXPECT_EQ(ws->stats().delivered, 1u);

  ws->post(Ping(3), with_salience(0.1));  // only low input: no invocation at all
  ws->run_cycle();
  EXPECT_EQ(seen.calls.size(), 1u);
  EXPECT_EQ(ws->stats().below_threshold, 2u);
  EXPECT_EQ(ws->stats().invocations, 1u);
}

TEST_F(WorkspaceTest, ItemThresholdCommandChangesWhatIsDeliveredAndWhatWins) {
  WorkspaceParams p;
  p.processor_threshold = 0.1;
  Recorder seen;
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}}, seen.fn()))
                .build();
  ws->post(Ping(1), with_salience(0.2));  // activation 0.35
  ws->run_cycle();
  EXPECT_EQ(seen.items(), 1u);
  ParameterCommand raise;
  raise.item_threshold = 0.4;
  ws->command(raise);
  ws->post(Ping(2), with_salience(0.2));
  const CycleReport report = ws->run_cycle();
  EXPECT_EQ(seen.items(), 1u);  // 0.35 is now under the threshold
  EXPECT_EQ(ws->stats().below_threshold, 1u);
  EXPECT_TRUE(report.winners.empty());
  EXPECT_EQ(ws->params().item_threshold, 0.4);
}

TEST_F(WorkspaceTest, InputsComeHighestActivationFirstThenOldestFirst) {
  Recorder seen;
  auto ws = builder()
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}}, seen.fn()))
                .build();
  ws->post(Ping(1), with_salience(0.3));
  ws->post(Ping(2), with_salience(0.9));
  ws->post(Ping(3), with_salience(0.3));
  ws->post(Ping(4), with_salience(0.6));
  ws->run_cycle();
  ASSERT_EQ(seen.calls.size(), 1u);
  std::vector<int> order;
  for (const ItemView& v : seen.calls[0]) order.push_back(v->as<Ping>().n);
  EXPECT_EQ(order, (std::vector<int>{2, 4, 1, 3}));
}

TEST_F(WorkspaceTest, ProcessorActivationIsTheHighestOfItsPendingInput) {
  WorkspaceParams p;
  p.processor_threshold = 1.0;  // never runs: the input stays pending
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}}, [](auto&, auto) {}))
                .build();
  EXPECT_EQ(ws->processor_activation("reader"), 0.0);
  ws->post(Ping(), with_salience(0.2));
  ws->post(Ping(), with_salience(0.8));
  ws->post(Ping(), with_salience(0.4));
  ws->run_cycle();
  clock.advance_to(2000);
  EXPECT_DOUBLE_EQ(ws->processor_activation("reader"), expected_activation(0.8, 0.5, 2.0));
  EXPECT_THROW(ws->processor_activation("nobody"), std::invalid_argument);
}

TEST_F(WorkspaceTest, ComposedItemRecordsItsProvenance) {
  // a percept aggregator: two single percepts in, one complex percept out
  auto ws = builder()
                .accept_external<Ping>()
                .add(processor("aggregator",
                               {.inputs = {type_of<Ping>()}, .outputs = {type_of<Composite>()}},
                               [](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 if (in.size() < 2) return;
                                 PostOptions o;
                                 o.index = in[0]->index;
                                 o.provenance = {in[0]->id, in[1]->id};
                                 ctx.post(Composite(in[0]->as<Ping>().n + in[1]->as<Ping>().n), o);
                               }))
                .build();
  ws->post(Ping(2), located(1, 0));
  ws->post(Ping(3), located(1, 1));
  const CycleReport report = ws->run_cycle();
  EXPECT_EQ(report.rounds, 1);
  const auto composites = ws->items(type_of<Composite>());
  ASSERT_EQ(composites.size(), 1u);
  const ContentItem& c = *composites[0];
  EXPECT_EQ(c.as<Composite>().sum, 5);
  EXPECT_EQ(c.producer, "aggregator");
  ASSERT_EQ(c.provenance.size(), 2u);
  std::vector<int> parts;
  for (const ItemId id : c.provenance) parts.push_back(ws->find(id)->item->as<Ping>().n);
  std::sort(parts.begin(), parts.end());
  EXPECT_EQ(parts, (std::vector<int>{2, 3}));
  EXPECT_GT(sequence_of(c.id), sequence_of(c.provenance[0]));
}

TEST_F(WorkspaceTest, RoundsCommitOutputAtTheRoundsEndAndChainWithinACycle) {
  std::vector<std::string> log;
  auto ws = builder()
                .accept_external<Ping>()
                .add(processor("a",
                               {.inputs = {type_of<Ping>()},
                                .queries = {type_of<Pong>()},
                                .outputs = {type_of<Pong>()}},
                               [&](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 log.push_back("a");
                                 ctx.post(Pong(in[0]->as<Ping>().n + 1));
                                 // not committed yet: the round is still running
                                 EXPECT_TRUE(ctx.items<Pong>().empty());
                               }))
                .add(processor("b", {.inputs = {type_of<Pong>()}, .outputs = {type_of<Composite>()}},
                               [&](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 log.push_back("b");
                                 ctx.post(Composite(in[0]->as<Pong>().n * 10));
                               }))
                .build();
  ws->post(Ping(1));
  const CycleReport report = ws->run_cycle();
  EXPECT_EQ(report.rounds, 2);
  EXPECT_EQ(report.committed, 3u);
  EXPECT_EQ(log, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(ws->items(type_of<Composite>()).at(0)->as<Composite>().sum, 20);
}

TEST_F(WorkspaceTest, MaxRoundsPerCycleLeavesTheRestForTheNextCycle) {
  WorkspaceParams p;
  p.max_rounds_per_cycle = 2;
  int runs = 0;
  // a processor that feeds itself: one round per hop
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .add(processor("loop", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Ping>()}},
                               [&](ProcessorContext& ctx, std::span<const ItemView> in) {
                                 ++runs;
                                 if (in[0]->as<Ping>().n < 5) ctx.post(Ping(in[0]->as<Ping>().n + 1));
                               }))
                .build();
  ws->post(Ping(1));
  EXPECT_EQ(ws->run_cycle().rounds, 2);
  EXPECT_EQ(runs, 2);
  EXPECT_EQ(ws->run_cycle().rounds, 2);
  EXPECT_EQ(ws->run_cycle().rounds, 1);
  EXPECT_EQ(ws->run_cycle().rounds, 0);
  EXPECT_EQ(runs, 5);
}

TEST_F(WorkspaceTest, ProcessorsSeeTheContextInForce) {
  std::optional<ContextCommand> seen;
  auto ws = builder()
                .accept_external<Ping>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}},
                               [&](ProcessorContext& ctx, auto) { seen = ctx.context(); }))
                .build();
  ws->command(focus_on(4, 2));
  ws->post(Ping());
  ws->run_cycle();
  ASSERT_TRUE(seen);
  EXPECT_EQ(*seen->target.primary(), (Referent{4, 2, 0}));
}

TEST_F(WorkspaceTest, QueriesReturnLiveItemsNewestFirstAboveThreshold) {
  WorkspaceParams p;
  p.item_threshold = 0.3;
  std::vector<int> seen;
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .accept_external<Pong>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}, .queries = {type_of<Pong>()}},
                               [&](ProcessorContext& ctx, auto) {
                                 EXPECT_EQ(ctx.processor_name(), "reader");
                                 EXPECT_EQ(ctx.now(), 40);
                                 for (const ItemView& v : ctx.items<Pong>()) seen.push_back(v->as<Pong>().n);
                               }))
                .build();
  clock.advance_to(40);
  ws->post(Pong(1));
  ws->post(Pong(2), with_salience(0.0));  // activation 0.25: left out
  ws->post(Pong(3));
  ws->post(Ping());
  ws->run_cycle();
  EXPECT_EQ(seen, (std::vector<int>{3, 1}));
}

TEST_F(WorkspaceTest, NewestIsTheNewestLiveQueryableItemAboveThreshold) {
  WorkspaceParams p;
  p.item_threshold = 0.3;
  p.item_ttl_ms = 100;
  std::vector<std::optional<int>> newest;  // what newest<Pong>() said at each invocation
  std::vector<std::optional<int>> front;   // and the front of items<Pong>() right after
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .accept_external<Pong>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}, .queries = {type_of<Pong>()}},
                               [&](ProcessorContext& ctx, auto) {
                                 const std::optional<ItemView> n = ctx.newest<Pong>();
                                 newest.push_back(n ? std::optional<int>((*n)->as<Pong>().n) : std::nullopt);
                                 const std::vector<ItemView> all = ctx.items<Pong>();
                                 front.push_back(all.empty() ? std::nullopt
                                                             : std::optional<int>(all.front()->as<Pong>().n));
                                 if (n) {
                                   EXPECT_DOUBLE_EQ(n->activation, all.front().activation);
                                 }
                               }))
                .build();
  ws->post(Ping());  // no pong yet
  ws->run_cycle();
  ws->post(Pong(1));
  ws->post(Pong(2));
  ws->post(Pong(3), with_salience(0.0));  // the newest, but at 0.25 under the threshold
  ws->post(Ping());
  ws->run_cycle();
  clock.advance_to(120);  // 1, 2 and 3 expired at 100
  ws->post(Pong(4));       // lives until 220
  ws->post(Ping());
  ws->run_cycle();
  clock.advance_to(250);  // every pong has expired
  ws->post(Ping());
  ws->run_cycle();
  const std::vector<std::optional<int>> expected{std::nullopt, 2, 4, std::nullopt};
  EXPECT_EQ(newest, expected);
  EXPECT_EQ(front, expected);
}

TEST_F(WorkspaceTest, ItemsSinceAreTheQueryableItemsCommittedFromThatTimeOn) {
  WorkspaceParams p;
  p.item_threshold = 0.3;
  p.item_ttl_ms = 100;
  std::vector<std::vector<int>> since;  // what items_since<Pong>(now - 30) said at each invocation
  auto ws = builder()
                .set_params(p)
                .accept_external<Ping>()
                .accept_external<Pong>()
                .add(processor("reader", {.inputs = {type_of<Ping>()}, .queries = {type_of<Pong>()}},
                               [&](ProcessorContext& ctx, auto) {
                                 std::vector<int> ns;
                                 for (const ItemView& v : ctx.items_since<Pong>(ctx.now() - 30)) {
                                   ns.push_back(v->as<Pong>().n);
                                 }
                                 // the same as the newest items() committed from then on
                                 std::vector<int> want;
                                 for (const ItemView& v : ctx.items<Pong>()) {
                                   if (v->created_ms >= ctx.now() - 30) want.push_back(v->as<Pong>().n);
                                 }
                                 EXPECT_EQ(ns, want);
                                 since.push_back(ns);
                               }))
                .build();
  ws->post(Pong(1));  // committed at 0
  ws->run_cycle();
  clock.advance_to(20);
  ws->post(Pong(2));
  ws->post(Pong(3), with_salience(0.0));  // at 0.25 under the threshold
  ws->run_cycle();
  clock.advance_to(40);
  ws->post(Pong(4));
  ws->post(Ping());  // at 40: 2 and 4 (1 is older than 10)
  ws->run_cycle();
  clock.advance_to(50);
  ws->post(Ping());  // at 50: still 2 and 4 (20 is the first time in the window)
  ws->run_cycle();
  clock.advance_to(110);
  ws->post(Pong(5));
  ws->run_cycle();
  clock.advance_to(125);  // 2 and 3 expired at 120; 4 (at 40, lives until 140) is too old
  ws->post(Ping());
  ws->run_cycle();
  clock.advance_to(200);  // 5 is too old
  ws->post(Ping());
  ws->run_cycle();
  const std::vector<std::vector<int>> expected{{4, 2}, {4, 2}, {5}, {}};
  EXPECT_EQ(since, expected);
}

TEST_F(WorkspaceTest, ItemsSinceOfAnUndeclaredTypeIsAPortViolation) {
  auto ws = builder()
                .accept_external<Ping>()
                .accept_external<Pong>()
                .add(processor("nosy", {.inputs = {type_of<Ping>()}},
                               [](ProcessorContext& ctx, auto) { (void)ctx.items_since<Pong>(0); }))
                .build();
  ws->post(Ping());
  EXPECT_THROW(ws->run_cycle(), PortViolation);
}

TEST_F(WorkspaceTest, NewestOfAnUndeclaredTypeIsAPortViolation) {
  auto ws = builder()
                .accept_external<Ping>()
                .accept_external<Pong>()
                .add(processor("nosy", {.inputs = {type_of<Ping>()}},
                               [](ProcessorContext& ctx, auto) { (void)ctx.newest<Pong>(); }))
                .build();
  ws->post(Pong());
  ws->post(Ping());
  try {
    ws->run_cycle();
    FAIL() << "an undeclared query went through";
  } catch (const PortViolation& e) {
    EXPECT_NE(std::string(e.what()).find("'nosy'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'pong'"), std::string::npos) << e.what();
  }
}

// A ProcessorContext of its own (a test double, say) gets newest() from its items().
TEST(ProcessorContext, NewestDefaultsToTheFirstOfItems) {
  struct Fake final : ProcessorContext {
    std::vector<ItemView> held;
    TimeMs now() const override { return 0; }
    const std::string& processor_name() const override { return name; }
    void post(ItemType, std::shared_ptr<const Payload>, PostOptions) override {}
    std::vector<ItemView> items(ItemType) const override { return held; }
    std::optional<ContextCommand> context() const override { return std::nullopt; }
    std::string name = "fake";
  } fake;
  EXPECT_FALSE(fake.newest<Pong>());
  auto first = std::make_shared<ContentItem>();
  first->id = 7;
  auto second = std::make_shared<ContentItem>();
  second->id = 3;
  fake.held = {ItemView{first, 0.75}, ItemView{second, 0.5}};
  const std::optional<ItemView> n = fake.newest<Pong>();
  ASSERT_TRUE(n);
  EXPECT_EQ((*n)->id, 7u);
  EXPECT_EQ(n->activation, 0.75);
}

TEST_F(WorkspaceTest, PostingAnUndeclaredTypeIsAPortViolation) {
  auto ws = builder()
                .accept_external<Ping>()
                .add(processor("sneaky", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Pong>()}},
                               [](ProcessorContext& ctx, auto) { ctx.post(Composite(1)); }))
                .build();
  ws->post(Ping());
  try {
    ws->run_cycle();
    FAIL() << "an undeclared post went through";
  } catch (const PortViolation& e) {
    EXPECT_NE(std::string(e.what()).find("'sneaky'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'composite'"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(ws->items(type_of<Composite>()).empty());
}

TEST_F(WorkspaceTest, QueryingAnUndeclaredTypeIsAPortViolation) {
  auto ws = builder()
                .accept_external<Ping>()
                .accept_external<Pong>()
                .add(processor("nosy", {.inputs = {type_of<Ping>()}},
                               [](ProcessorContext& ctx, auto) { (void)ctx.items<Pong>(); }))
                .build();
  ws->post(Ping());
  try {
    ws->run_cycle();
    FAIL() << "an undeclared query went through";
  } catch (const PortViolation& e) {
    EXPECT_NE(std::string(e.what()).find("'nosy'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'pong'"), std::string::npos) << e.what();
  }
}

TEST_F(WorkspaceTest, RoundsErrorPropagatesAfterTheRoundsOtherTasksFinish) {
  MemoryTraceSink sink;
  bool other_ran = false;
  auto ws = builder()
                .set_trace(&sink, kTraceError)
                .accept_external<Ping>()
                .add(processor("faulty", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Pong>()}},
                               [](ProcessorContext& ctx, auto) {
                                 ctx.post(Pong(1));
                                 throw std::runtime_error("sensor on fire");
                               }))
                .add(processor("fine", {.inputs = {type_of<Ping>()}, .outputs = {type_of<Composite>()}},
                               [&](ProcessorContext& ctx, auto) {
                                 other_ran = true;
                                 ctx.post(Composite(1));
                               }))
                .build();
  ws->post(Ping());
  EXPECT_THROW(ws->run_cycle(), std::runtime_error);
  EXPECT_TRUE(other_ran);
  EXPECT_EQ(ws->items(type_of<Composite>()).size(), 1u);  // the healthy output is committed
  EXPECT_TRUE(ws->items(type_of<Pong>()).empty());         // the failed invocation's is not
  EXPECT_EQ(ws->stats().processor_errors, 1u);
  ASSERT_EQ(sink.lines().size(), 1u);
  EXPECT_NE(sink.lines()[0].find("sensor on fire"), std::string::npos);
  EXPECT_NO_THROW(ws->run_cycle());  // the workspace carries on
}

// --- item lifetime ----------------------------------------------------------------------

// Items live in memory that their workspace recycles (src/cranium/src/item_pool.hpp). A
// reader's reference keeps an item whole after the workspace is gone, also while other
// workspaces made afterwards recycle memory that the first one gave back.
TEST_F(WorkspaceTest, ItemsHeldByAReaderStayWholeAfterTheirWorkspaceIsGone) {
  struct Expected {
    ItemId id;
    int n;
    Referent where;
    std::vector<ItemId> provenance;
    TimeMs created;
    std::string producer;
  };
  std::vector<ItemView> held;
  std::vector<Expected> expected;
  {
    auto ws = builder()
                  .set_id(4)
                  .accept_external<Ping>("sonar")
                  .add(processor("composer",
                                 {.inputs = {type_of<Ping>()}, .outputs = {type_of<Composite>()}},
                                 [](ProcessorContext& ctx, std::span<const ItemView> in) {
                                   PostOptions o = located(-1, -2);
                                   for (const ItemView& v : in) o.provenance.push_back(v->id);
                                   ctx.post(Composite(static_cast<int>(in.size())), o);
                                 }))
                  .build();
    for (int i = 0; i < 300; ++i) ws->post(Ping(i), located(i, 2.0 * i));
    clock.advance_to(10);
    ws->run_cycle();
    held = ws->items();
    ASSERT_EQ(held.size(), 301u);
    for (const ItemView& v : held) {
      const int n = v->is<Ping>() ? v->as<Ping>().n : 1000 + v->as<Composite>().sum;
      expected.push_back({v->id, n, *v->index.primary(), v->provenance, v->created_ms, std::string(v->producer)});
    }
  }
  // the first workspace is gone; newer ones make and drop many items in the meantime
  for (int round = 0; round < 3; ++round) {
    WorkspaceParams params;
    params.capacity = 100;
    auto other = pings(params);
    for (int i = 0; i < 2000; ++i) other->post(Ping(-1), located(99, 99));
    other->run_cycle();
    EXPECT_EQ(other->stats().live_items, 100u);
  }
  for (std::size_t k = 0; k < held.size(); ++k) {
    const ItemView& v = held[k];
    SCOPED_TRACE("item " + std::to_string(k));
    EXPECT_EQ(v->id, expected[k].id);
    EXPECT_EQ(v->is<Ping>() ? v->as<Ping>().n : 1000 + v->as<Composite>().sum, expected[k].n);
    ASSERT_NE(v->index.primary(), nullptr);
    EXPECT_EQ(*v->index.primary(), expected[k].where);
    EXPECT_EQ(v->provenance, expected[k].provenance);
    EXPECT_EQ(v->created_ms, expected[k].created);
    EXPECT_EQ(v->producer, expected[k].producer);  // the processor and the workspace are gone too
    EXPECT_EQ(v->producer, v->is<Ping>() ? "sonar" : "composer");
  }
  const auto composite = std::find_if(held.begin(), held.end(),
                                      [](const ItemView& v) { return v->is<Composite>(); });
  ASSERT_NE(composite, held.end());
  EXPECT_EQ((*composite)->provenance.size(), 300u);
  held.clear();  // the last references: the first workspace's memory is let go here
}

}  // namespace
}  // namespace cranium
