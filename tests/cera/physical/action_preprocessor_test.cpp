#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct ActionPreprocessorTest : ::testing::Test {
  Bench bench;
  void SetUp() override {
    bench.accept<AtomicAction>("action_planner")
        .accept<BodyState>("proprioception")
        .add(std::make_unique<ActionPreprocessor>())
        .build();
  }
  static AtomicAction rotate(double angle) {
    AtomicAction a;
    a.kind = AtomicActionKind::rotate_in_place;
    a.angle_rad = angle;
    a.speed = 1.5;
    a.behavior = 42;
    a.priority = BehaviorPriority::reflex;
    a.stimulus_ms = 777;
    return a;
  }
};

TEST_F(ActionPreprocessorTest, SingleActionRecordsWhenAndFromWhatStateItWasPlanned) {
  bench.post(body_at({1.0, 2.0, 0.5}, 900, 0.2, -0.1));
  bench.cycle_at(900);
  cranium::PostOptions o;
  o.index.add_referent({0, 0, 0});
  bench.post(rotate(0.7), o);
  bench.cycle_at(1500);

  const auto atomic = bench.items<AtomicAction>();
  const auto items = bench.items<SingleAction>();
  ASSERT_EQ(items.size(), 1u);
  const SingleAction& s = items[0]->as<SingleAction>();
  EXPECT_EQ(s.planned_ms, atomic[0]->created_ms);
  EXPECT_EQ(s.planned_ms, 1500);
  EXPECT_DOUBLE_EQ(s.planned_pose.x, 1.0);
  EXPECT_DOUBLE_EQ(s.planned_pose.theta, 0.5);
  EXPECT_DOUBLE_EQ(s.planned_v, 0.2);
  EXPECT_DOUBLE_EQ(s.planned_w, -0.1);
  EXPECT_EQ(s.action.kind, AtomicActionKind::rotate_in_place);
  EXPECT_DOUBLE_EQ(s.action.angle_rad, 0.7);
  EXPECT_EQ(s.action.behavior, 42u);
  EXPECT_EQ(s.action.stimulus_ms, 777);
  EXPECT_EQ(items[0]->provenance.front(), atomic[0]->id);
  EXPECT_EQ(items[0]->index.referents().size(), 1u);  // the atomic action's I-index
}

TEST_F(ActionPreprocessorTest, ProprioceptionIsTheBodyStateThePlannerUsed) {
  bench.post(body_at({1.0, 0.0, 0.1}, 900));
  bench.cycle_at(900);
  const cranium::ItemId planning = bench.items<BodyState>().back()->id;
  bench.post(body_at({1.5, 0.0, 0.4}, 1000));  // newer, but not what the angles refer to
  bench.cycle_at(1000);
  cranium::PostOptions o;
  o.provenance = {7, planning};
  bench.post(rotate(0.7), o);
  bench.cycle_at(1000);
  EXPECT_DOUBLE_EQ(bench.payloads<SingleAction>().at(0).planned_pose.theta, 0.1);

  bench.post(rotate(0.2));  // no planning state named: the latest one
  bench.cycle_at(1010);
  EXPECT_DOUBLE_EQ(bench.payloads<SingleAction>().at(1).planned_pose.theta, 0.4);
}

}  // namespace
}  // namespace cera::test
