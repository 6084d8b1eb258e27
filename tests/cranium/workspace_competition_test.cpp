// The competition, winner listeners, observers and links
// (src/cranium/src/workspace_competition.cpp).
#include <cranium/cranium.hpp>
#include <gtest/gtest.h>

#include <algorithm>

#include "test_support.hpp"

namespace cranium {
namespace {

using namespace cranium::testing;

std::vector<int> pings_of(std::span<const ItemView> views) {
  std::vector<int> out;
  for (const ItemView& v : views) out.push_back(v->as<Ping>().n);
  return out;
}

class CompetitionTest : public ::testing::Test {
 protected:
  AgentClock clock;
  SequentialExecutor executor;
  WorkspaceBuilder builder(const std::string& name) { return WorkspaceBuilder(name, clock, executor); }
};

TEST_F(CompetitionTest, TheTopKItemsByActivationWin) {
  auto ws = builder("physical").accept_external<Ping>().build();
  const double saliences[] = {0.3, 0.9, 0.1, 0.7, 0.5, 0.8};
  for (int n = 0; n < 6; ++n) ws->post(Ping(n), with_salience(saliences[n]));
  const CycleReport report = ws->run_cycle();
  EXPECT_EQ(pings_of(report.winners), (std::vector<int>{1, 5, 3}));  // winners_per_cycle = 3
  EXPECT_GT(report.winners[0].activation, report.winners[1].activation);
  EXPECT_EQ(ws->stats().wins, 3u);
}

TEST_F(CompetitionTest, ItemsUnderTheItemThresholdDoNotWin) {
  WorkspaceParams p;
  p.item_threshold = 0.5;
  auto ws = builder("physical").set_params(p).accept_external<Ping>().build();
  ws->post(Ping(1), with_salience(0.9));  // 0.7
  ws->post(Ping(2), with_salience(0.1));  // 0.3
  EXPECT_EQ(pings_of(ws->run_cycle().winners), (std::vector<int>{1}));
  clock.advance_to(10000);  // 0.7 * exp(-1) < 0.5
  EXPECT_TRUE(ws->run_cycle().winners.empty());
}

TEST_F(CompetitionTest, OnlyCompetingTypesWin) {
  auto ws = builder("physical")
                .accept_external<Ping>()
                .accept_external<Pong>()
                .compete_over({type_of<Ping>()})
                .build();
  ws->post(Pong(1), with_salience(1.0));
  ws->post(Ping(2), with_salience(0.2));
  const CycleReport report = ws->run_cycle();
  ASSERT_EQ(report.winners.size(), 1u);
  EXPECT_TRUE(report.winners[0]->is<Ping>());
}

TEST_F(CompetitionTest, WinnersPerCycleFollowsParameterCommands) {
  auto ws = builder("physical").accept_external<Ping>().build();
  for (int n = 0; n < 10; ++n) ws->post(Ping(n), with_salience(n / 10.0));
  ParameterCommand more;
  more.winners_per_cycle = 5;
  ws->command(more);
  EXPECT_EQ(pings_of(ws->run_cycle().winners), (std::vector<int>{9, 8, 7, 6, 5}));
  ParameterCommand none;
  none.winners_per_cycle = 0;
  ws->command(none);
  EXPECT_TRUE(ws->run_cycle().winners.empty());
}

TEST_F(CompetitionTest, ListenersGetEachCyclesWinnersEvenWhenThereAreNone) {
  auto ws = builder("physical").accept_external<Ping>().build();
  std::vector<std::vector<int>> heard;
  ws->on_winners([&](std::span<const ItemView> w) { heard.push_back(pings_of(w)); });
  ws->run_cycle();
  ws->post(Ping(4));
  ws->run_cycle();
  ws->run_cycle();
  EXPECT_EQ(heard, (std::vector<std::vector<int>>{{}, {4}, {4}}));
  EXPECT_EQ(ws->stats().wins, 2u);
  EXPECT_THROW(ws->on_winners(nullptr), std::invalid_argument);
}

TEST_F(CompetitionTest, ListenersMayReadTheWorkspace) {
  auto ws = builder("physical").accept_external<Ping>().build();
  std::size_t seen = 0;
  ws->on_winners([&](std::span<const ItemView>) { seen = ws->items().size(); });
  ws->post(Ping(1));
  ws->run_cycle();
  EXPECT_EQ(seen, 1u);
}

TEST_F(CompetitionTest, ContextCommandChangesWhoWins) {
  WorkspaceParams p;
  p.winners_per_cycle = 1;
  auto ws = builder("physical").set_params(p).accept_external<Ping>().build();
  ws->post(Ping(1), located(0, 0));
  ws->post(Ping(2), located(10, 0));
  EXPECT_EQ(pings_of(ws->run_cycle().winners), (std::vector<int>{1}));  // tie: the oldest
  ws->command(focus_on(10, 0));
  EXPECT_EQ(pings_of(ws->run_cycle().winners), (std::vector<int>{2}));
}

TEST_F(CompetitionTest, ObserversSeeEveryCommittedItemOfTheirTypeInCommitOrder) {
  auto ws = builder("physical")
                .accept_external<Ping>()
                .add(echo_pings_as_pongs(10))
                .build();
  std::vector<int> pings, pongs;
  std::vector<std::size_t> live_when_seen;
  ws->observe(type_of<Ping>(), [&](const ItemView& v) {
    pings.push_back(v->as<Ping>().n);
    EXPECT_DOUBLE_EQ(v.activation, 0.5);
    live_when_seen.push_back(ws->items().size());  // may read the workspace
  });
  ws->observe(type_of<Pong>(), [&](const ItemView& v) { pongs.push_back(v->as<Pong>().n); });
  ws->post(Ping(1));
  ws->post(Ping(2));
  EXPECT_TRUE(pings.empty());  // rounds: nothing is committed before the cycle
  ws->run_cycle();
  EXPECT_EQ(pings, (std::vector<int>{1, 2}));
  EXPECT_EQ(pongs, (std::vector<int>{10, 20}));
  EXPECT_EQ(live_when_seen, (std::vector<std::size_t>{4, 4}));  // called once the cycle let go
  EXPECT_THROW(ws->observe(type_of<Composite>(), [](const ItemView&) {}), WiringError);
  EXPECT_THROW(ws->observe(type_of<Ping>(), nullptr), std::invalid_argument);
}

// --- links ------------------------------------------------------------------------------

TEST_F(CompetitionTest, EveryItemLinkForwardsEachCommittedItemIntoTheTargetsInbox) {
  auto physical = builder("physical").set_id(1).accept_external<Ping>().build();
  auto mission = builder("mission").set_id(2).accept_external<Ping>("physical layer").build();
  physical->link(*mission, {type_of<Ping>()}, LinkPolicy::every_item);

  ContextIndex index = at(1, 2);
  index.set(Dimension("range"), 3.0);
  PostOptions o;
  o.index = index;
  o.salience = 0.7;
  o.signal = Signal::mismatch;
  physical->post(Ping(8), o);
  physical->post(Ping(9));
  physical->run_cycle();
  EXPECT_EQ(physical->stats().forwarded, 2u);
  EXPECT_TRUE(mission->items().empty());  // in the target's inbox until its next cycle
  mission->run_cycle();

  const auto got = mission->items();
  ASSERT_EQ(got.size(), 2u);
  const ItemView original = physical->items().at(1);
  const ItemView copy = got.at(1);
  EXPECT_EQ(copy->as<Ping>().n, 8);
  EXPECT_EQ(workspace_of(copy->id), 2);
  EXPECT_NE(copy->id, original->id);
  EXPECT_EQ(copy->producer, "link:physical");
  EXPECT_EQ(copy->provenance, (std::vector<ItemId>{original->id}));
  EXPECT_EQ(copy->payload, original->payload);  // shared, not copied
  EXPECT_EQ(copy->salience, 0.7);
  EXPECT_EQ(copy->signal, Signal::mismatch);
  EXPECT_EQ(*copy->index.primary(), (Referent{1, 2, 0}));
  EXPECT_EQ(copy->index.get(Dimension("range")), 3.0);
  EXPECT_EQ(copy->index.time(), original->index.time());
  EXPECT_EQ(mission->stats().posted, 2u);
}

TEST_F(CompetitionTest, EveryItemLinkForwardsProcessorOutputToo) {
  auto physical = builder("physical")
                      .accept_external<Ping>()
                      .add(processor("aggregator",
                                     {.inputs = {type_of<Ping>()}, .outputs = {type_of<Composite>()}},
                                     [](ProcessorContext& ctx, auto) { ctx.post(Composite(3)); }))
                      .build();
  Recorder seen;
  auto mission = builder("mission")
                     .accept_external<Composite>()
                     .add(processor("mission_reader", {.inputs = {type_of<Composite>()}}, seen.fn()))
                     .build();
  physical->link(*mission, {type_of<Composite>()}, LinkPolicy::every_item);
  physical->post(Ping());
  physical->run_cycle();
  mission->run_cycle();
  ASSERT_EQ(seen.calls.size(), 1u);
  EXPECT_EQ(seen.calls[0].at(0)->as<Composite>().sum, 3);
  EXPECT_EQ(seen.calls[0][0]->producer, "link:physical");
}

TEST_F(CompetitionTest, WinnersLinkForwardsAnItemTheFirstTimeItWins) {
  WorkspaceParams p;
  p.winners_per_cycle = 1;
  auto physical = builder("physical").set_params(p).accept_external<Ping>().build();
  auto mission = builder("mission").accept_external<Ping>().build();
  physical->link(*mission, {type_of<Ping>()}, LinkPolicy::winners);
  physical->post(Ping(1), with_salience(0.9));
  physical->post(Ping(2), with_salience(0.1));
  physical->run_cycle();
  physical->run_cycle();  // 1 wins again: not forwarded again
  EXPECT_EQ(physical->stats().forwarded, 1u);
  mission->run_cycle();
  EXPECT_EQ(pings_of(mission->items()), (std::vector<int>{1}));
  physical->post(Ping(3), with_salience(1.0));
  physical->run_cycle();
  mission->run_cycle();
  EXPECT_EQ(pings_of(mission->items()), (std::vector<int>{3, 1}));
  EXPECT_EQ(physical->stats().forwarded, 2u);
}

TEST_F(CompetitionTest, LinksOnlyCarryTheirTypes) {
  auto physical = builder("physical").accept_external<Ping>().accept_external<Pong>().build();
  auto mission = builder("mission").accept_external<Ping>().accept_external<Pong>().build();
  physical->link(*mission, {type_of<Pong>()}, LinkPolicy::every_item);
  physical->post(Ping(1));
  physical->post(Pong(2));
  physical->run_cycle();
  mission->run_cycle();
  ASSERT_EQ(mission->items().size(), 1u);
  EXPECT_TRUE(mission->items()[0]->is<Pong>());
}

TEST_F(CompetitionTest, LinkToAWorkspaceThatDoesNotAcceptTheTypeIsRejected) {
  auto physical = builder("physical").accept_external<Ping>().accept_external<Pong>().build();
  auto mission = builder("mission").accept_external<Ping>().build();
  try {
    physical->link(*mission, {type_of<Ping>(), type_of<Pong>()}, LinkPolicy::every_item);
    FAIL() << "link accepted a type the target refuses";
  } catch (const WiringError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("'mission'"), std::string::npos) << m;
    EXPECT_NE(m.find("'pong'"), std::string::npos) << m;
  }
  physical->post(Ping(1));  // nothing of the refused link was installed
  physical->run_cycle();
  EXPECT_EQ(physical->stats().forwarded, 0u);
  EXPECT_THROW(physical->link(*physical, {type_of<Ping>()}, LinkPolicy::every_item), WiringError);
  EXPECT_THROW(physical->link(*mission, {}, LinkPolicy::every_item), WiringError);
  auto other = builder("other").accept_external<Composite>().build();
  EXPECT_THROW(physical->link(*other, {type_of<Composite>()}, LinkPolicy::winners), WiringError);
}

}  // namespace
}  // namespace cranium
