#include <gtest/gtest.h>

#include <stdexcept>

#include "cera/mission_layer.hpp"
#include "mission_test_support.hpp"

namespace cera {
namespace {

using cranium::type_of;
using test::MissionBench;

class GeneratorTest : public ::testing::Test {
 protected:
  GeneratorTest() : bench_({type_of<NoveltyPercept>(), type_of<MissionStatus>(), type_of<MapPercept>()}) {
    bench_.add(std::make_unique<ExplorationBehaviorGenerator>());
  }

  void novelty(cranium::TimeMs t, const Vec2& target, double salience) {
    NoveltyPercept n;
    n.target = OdometryPoint(target);
    cranium::PostOptions o = test::at_index(target, t);
    o.salience = salience;
    bench_.post(n, o);
  }
  // The map percept is the generator's heartbeat.
  void heartbeat(cranium::TimeMs t) {
    bench_.post(test::map_percept(OccupancyGrid(Vec2{0, 0}, 2, 2, 0.1), {}), test::at_index({0, 0}, t));
  }
  void attend(const Vec2& focus) {
    cranium::ContextCommand c;
    c.target = index_at(OdometryPoint(focus));
    bench_.workspace().command(c);
  }
  void status(cranium::TimeMs t, cranium::ItemId behavior, BehaviorOutcome outcome) {
    MissionStatus s;
    s.mission_behavior = behavior;
    s.outcome = outcome;
    bench_.post(s, test::at_index({0, 0}, t));
  }
  std::vector<cranium::ItemView> behaviors() { return bench_.items<MissionBehavior>(); }
  const MissionBehavior& last() { return behaviors().back()->as<MissionBehavior>(); }

  MissionBench bench_;
};

TEST_F(GeneratorTest, WithoutAttentionItHeadsForTheMostActiveNovelty) {
  novelty(100, {2.0, 0.0}, 0.6);
  novelty(100, {0.0, 3.0}, 0.9);
  novelty(100, {-1.0, 0.0}, 0.7);
  bench_.run_at(100);
  const std::vector<cranium::ItemView> out = behaviors();
  ASSERT_EQ(out.size(), 1u);
  const MissionBehavior& b = out[0]->as<MissionBehavior>();
  EXPECT_EQ(b.kind, MissionBehaviorKind::explore_towards);
  EXPECT_EQ(b.target, (OdometryPoint{0.0, 3.0}));
  EXPECT_FALSE(b.from_attention);
  // CI-index: the target; made from that novelty.
  EXPECT_EQ(referent_in<OdometryFrame>(out[0]->index), (OdometryPoint{0.0, 3.0}));
  ASSERT_EQ(out[0]->provenance.size(), 1u);
  EXPECT_EQ(bench_.workspace().find(out[0]->provenance[0])->item->as<NoveltyPercept>().target, (OdometryPoint{0.0, 3.0}));
}

TEST_F(GeneratorTest, NothingToExploreMakesNoBehavior) {
  heartbeat(100);
  bench_.run_at(100);
  EXPECT_TRUE(behaviors().empty());
}

TEST_F(GeneratorTest, TheFocusOfAttentionTakesPrecedenceOverNovelty) {
  attend({5.0, 5.0});
  novelty(100, {0.0, 3.0}, 1.0);
  bench_.run_at(100);
  ASSERT_EQ(behaviors().size(), 1u);
  EXPECT_EQ(last().target, (OdometryPoint{5.0, 5.0}));
  EXPECT_TRUE(last().from_attention);
}

TEST_F(GeneratorTest, AttentionRetargetsOnlyWhenTheFocusMovesFarEnoughAndNotTooOften) {
  attend({5.0, 5.0});
  heartbeat(0);
  bench_.run_at(0);
  ASSERT_EQ(behaviors().size(), 1u);

  attend({5.5, 5.0});  // 0.5 m: within the retarget distance
  heartbeat(2000);
  bench_.run_at(2000);
  EXPECT_EQ(behaviors().size(), 1u);

  attend({8.0, 5.0});  // far enough, and 1.5 s since the last behavior
  heartbeat(2100);
  bench_.run_at(2100);
  ASSERT_EQ(behaviors().size(), 2u);
  EXPECT_EQ(last().target, (OdometryPoint{8.0, 5.0}));

  attend({2.0, 5.0});  // far again, but only 0.5 s later: kept
  heartbeat(2600);
  bench_.run_at(2600);
  EXPECT_EQ(behaviors().size(), 2u);
  heartbeat(3600);  // the minimum time has passed
  bench_.run_at(3600);
  ASSERT_EQ(behaviors().size(), 3u);
  EXPECT_EQ(last().target, (OdometryPoint{2.0, 5.0}));
}

TEST_F(GeneratorTest, NoveltyDrivenBehaviorsAreKeptUntilTheyEnd) {
  novelty(0, {2.0, 0.0}, 0.6);
  bench_.run_at(0);
  ASSERT_EQ(behaviors().size(), 1u);
  const cranium::ItemId first = behaviors()[0]->id;
  // Newer, more active novelty does not steal the robot away (hysteresis).
  for (cranium::TimeMs t : {500, 2000, 5000}) {
    novelty(t, {0.0, -3.0}, 1.0);
    bench_.run_at(t);
  }
  EXPECT_EQ(behaviors().size(), 1u);
  status(5100, first, BehaviorOutcome::started);
  bench_.run_at(5100);
  EXPECT_EQ(behaviors().size(), 1u);

  status(6000, first, BehaviorOutcome::completed);
  bench_.run_at(6000);
  EXPECT_EQ(behaviors().size(), 1u);  // the novelty on hand was found before the end
  novelty(6500, {0.0, -3.0}, 0.8);
  bench_.run_at(6500);
  ASSERT_EQ(behaviors().size(), 2u);
  EXPECT_EQ(last().target, (OdometryPoint{0.0, -3.0}));
}

TEST_F(GeneratorTest, AfterAFailureTheFailedTargetIsPassedOver) {
  novelty(0, {2.0, 0.0}, 0.9);
  bench_.run_at(0);
  const cranium::ItemId first = behaviors()[0]->id;
  status(1000, first, BehaviorOutcome::failed);
  bench_.run_at(1000);
  novelty(1500, {2.3, 0.4}, 1.0);  // the same place, more or less
  novelty(1500, {-2.0, 1.0}, 0.6);
  bench_.run_at(1500);
  ASSERT_EQ(behaviors().size(), 2u);
  EXPECT_EQ(last().target, (OdometryPoint{-2.0, 1.0}));
}

TEST_F(GeneratorTest, AnOlderBehaviorsNewsIsIgnored) {
  attend({5.0, 5.0});
  heartbeat(0);
  bench_.run_at(0);
  attend({9.0, 5.0});
  heartbeat(2000);
  bench_.run_at(2000);
  ASSERT_EQ(behaviors().size(), 2u);
  status(2500, behaviors()[0]->id, BehaviorOutcome::completed);  // the superseded one
  bench_.run_at(2500);
  EXPECT_EQ(behaviors().size(), 2u);
  status(2600, behaviors()[1]->id, BehaviorOutcome::completed);
  bench_.run_at(2600);
  EXPECT_EQ(behaviors().size(), 2u);  // still the same focus: the model gets time to move it
  attend({1.0, -4.0});
  heartbeat(2700);
  bench_.run_at(2700);  // a new focus after completion: at once
  ASSERT_EQ(behaviors().size(), 3u);
  EXPECT_EQ(last().target, (OdometryPoint{1.0, -4.0}));
}

TEST_F(GeneratorTest, AFocusWhereABehaviorJustFailedGivesWayToNoveltyUntilTheModelMovesIt) {
  attend({5.0, 5.0});
  heartbeat(0);
  bench_.run_at(0);
  status(500, behaviors()[0]->id, BehaviorOutcome::failed);
  bench_.run_at(500);
  // the focus has not moved: the mission goes on with its own novelty meanwhile
  novelty(1000, {-2.0, 1.0}, 0.8);
  bench_.run_at(1000);
  ASSERT_EQ(behaviors().size(), 2u);
  EXPECT_EQ(last().target, (OdometryPoint{-2.0, 1.0}));
  EXPECT_FALSE(last().from_attention);
  // the model points elsewhere: attention takes over again
  attend({1.0, -4.0});
  heartbeat(2600);
  bench_.run_at(2600);
  ASSERT_EQ(behaviors().size(), 3u);
  EXPECT_EQ(last().target, (OdometryPoint{1.0, -4.0}));
  EXPECT_TRUE(last().from_attention);
}

TEST_F(GeneratorTest, AFailedFocusIsTriedAgainOnceItIsForgotten) {
  attend({5.0, 5.0});
  heartbeat(0);
  bench_.run_at(0);
  status(500, behaviors()[0]->id, BehaviorOutcome::failed);
  bench_.run_at(500);
  heartbeat(29000);
  bench_.run_at(29000);
  EXPECT_EQ(behaviors().size(), 1u);  // remembered for 30 s
  heartbeat(30600);
  bench_.run_at(30600);
  ASSERT_EQ(behaviors().size(), 2u);
  EXPECT_EQ(last().target, (OdometryPoint{5.0, 5.0}));
}

TEST(ExplorationBehaviorGenerator, RejectsBadConfig) {
  EXPECT_THROW(ExplorationBehaviorGenerator(ExplorationConfig{-1.0, 1500}), std::invalid_argument);
  EXPECT_THROW(ExplorationBehaviorGenerator(ExplorationConfig{1.0, -5}), std::invalid_argument);
}

}  // namespace
}  // namespace cera
