#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct ActionPlannerTest : ::testing::Test {
  Bench bench;
  void SetUp() override {
    bench.accept<SimpleBehavior>("mission")
        .accept<BodyState>("proprioception")
        .add(std::make_unique<ActionPlanner>())
        .build();
  }
  // Plans `b` from `pose`; returns the atomic actions in order.
  std::vector<cranium::ItemView> plan(const SimpleBehavior& b, Pose2 pose = {},
                                      double salience = 0.5) {
    bench.post(body_at(pose, now_));
    bench.cycle_at(now_);
    const std::size_t before = bench.items<AtomicAction>().size();
    cranium::PostOptions o;
    o.salience = salience;
    bench.post(b, o);
    now_ += 100;
    bench.cycle_at(now_);
    auto all = bench.items<AtomicAction>();
    return {all.begin() + static_cast<std::ptrdiff_t>(before), all.end()};
  }
  cranium::TimeMs now_ = 1000;
};

const AtomicAction& action(const cranium::ItemView& v) { return v->as<AtomicAction>(); }

TEST_F(ActionPlannerTest, GoToNearlyAheadIsOneStraightMove) {
  const auto steps = plan(go_to({2.0, 0.3}));
  ASSERT_EQ(steps.size(), 1u);
  const AtomicAction& a = action(steps[0]);
  EXPECT_EQ(a.kind, AtomicActionKind::move_straight);
  EXPECT_DOUBLE_EQ(a.distance_m, std::hypot(2.0, 0.3));
  EXPECT_DOUBLE_EQ(a.angle_rad, std::atan2(0.3, 2.0));  // the heading to hold, relative
  EXPECT_DOUBLE_EQ(a.speed, 0.45);                      // cruise: 0.8 * 2.02 is more
  EXPECT_EQ(a.step, 0);
  EXPECT_EQ(a.steps, 1);
  EXPECT_TRUE(near(referent(*steps[0], 0), {2.0, 0.3}));  // I-index: where it ends
}

TEST_F(ActionPlannerTest, GoToOffToTheSideRotatesInPlaceFirst) {
  const auto steps = plan(go_to({0.0, 2.0}));
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(action(steps[0]).kind, AtomicActionKind::rotate_in_place);
  EXPECT_DOUBLE_EQ(action(steps[0]).angle_rad, kPi / 2);
  EXPECT_DOUBLE_EQ(action(steps[0]).speed, 1.5);
  EXPECT_EQ(action(steps[1]).kind, AtomicActionKind::move_straight);
  EXPECT_DOUBLE_EQ(action(steps[1]).distance_m, 2.0);
  EXPECT_DOUBLE_EQ(action(steps[1]).angle_rad, kPi / 2);
  EXPECT_EQ(action(steps[0]).step, 0);
  EXPECT_EQ(action(steps[1]).step, 1);
  EXPECT_EQ(action(steps[1]).steps, 2);
  EXPECT_TRUE(near(referent(*steps[0], 0), {0.0, 0.0}));
  EXPECT_DOUBLE_EQ(*steps[0]->index.get(cranium::Dimension("heading")), kPi / 2);
  EXPECT_TRUE(near(referent(*steps[1], 0), {0.0, 2.0}, 1e-12));
}

TEST_F(ActionPlannerTest, AnglesAreRelativeToThePoseAtPlanning) {
  // facing +y from (1, 1): the target (1, 3) is straight ahead, (0, 1) is to the left
  auto steps = plan(go_to({1.0, 3.0}), {1.0, 1.0, kPi / 2});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_NEAR(action(steps[0]).angle_rad, 0.0, 1e-12);
  EXPECT_NEAR(action(steps[0]).distance_m, 2.0, 1e-12);
  steps = plan(go_to({0.0, 1.0}), {1.0, 1.0, kPi / 2});
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_NEAR(action(steps[0]).angle_rad, kPi / 2, 1e-12);
  EXPECT_NEAR(action(steps[1]).distance_m, 1.0, 1e-12);
  // and behind the robot: half a turn (sign: the shorter way, here either)
  steps = plan(go_to({1.0, 0.0}), {1.0, 1.0, kPi / 2});
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_NEAR(std::abs(action(steps[0]).angle_rad), kPi, 1e-12);
}

TEST_F(ActionPlannerTest, SpeedFollowsTheApproachGainBetweenMinAndPreferred) {
  EXPECT_DOUBLE_EQ(action(plan(go_to({0.3, 0.0}))[0]).speed, 0.8 * 0.3);
  EXPECT_DOUBLE_EQ(action(plan(go_to({0.1, 0.0}))[0]).speed, 0.12);       // at least min_speed
  EXPECT_DOUBLE_EQ(action(plan(go_to({3.0, 0.0}, 0.2))[0]).speed, 0.2);   // the behavior's speed
  EXPECT_DOUBLE_EQ(action(plan(go_to({3.0, 0.0}, 0.0))[0]).speed, 0.45);  // else cruise
}

TEST_F(ActionPlannerTest, EvadeBumpBacksOffThenTurns) {
  const auto steps = plan(evade(0.25, -deg_to_rad(60)));
  ASSERT_EQ(steps.size(), 2u);
  EXPECT_EQ(action(steps[0]).kind, AtomicActionKind::move_straight);
  EXPECT_DOUBLE_EQ(action(steps[0]).distance_m, -0.25);  // back_off_m > 0 reverses
  EXPECT_DOUBLE_EQ(action(steps[0]).angle_rad, 0.0);
  EXPECT_DOUBLE_EQ(action(steps[0]).speed, 0.3);
  EXPECT_EQ(action(steps[1]).kind, AtomicActionKind::rotate_in_place);
  EXPECT_DOUBLE_EQ(action(steps[1]).angle_rad, -deg_to_rad(60));
  EXPECT_TRUE(near(referent(*steps[0], 0), {-0.25, 0.0}));
  EXPECT_TRUE(near(referent(*steps[1], 0), {-0.25, 0.0}));
  EXPECT_DOUBLE_EQ(*steps[1]->index.get(cranium::Dimension("heading")), -deg_to_rad(60));
  // a rear contact: forward
  EXPECT_DOUBLE_EQ(action(plan(evade(-0.25, 1.0))[0]).distance_m, 0.25);
}

TEST_F(ActionPlannerTest, AvoidObstacleWithABackOffIsOneStraightMove) {
  SimpleBehavior avoid;
  avoid.kind = SimpleBehaviorKind::avoid_obstacle;
  avoid.priority = BehaviorPriority::avoidance;
  avoid.back_off_m = 0.12;  // reverse
  avoid.speed = 0.2;
  auto steps = plan(avoid);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(action(steps[0]).kind, AtomicActionKind::move_straight);
  EXPECT_DOUBLE_EQ(action(steps[0]).distance_m, -0.12);
  EXPECT_DOUBLE_EQ(action(steps[0]).angle_rad, 0.0);
  EXPECT_DOUBLE_EQ(action(steps[0]).speed, 0.2);
  EXPECT_EQ(action(steps[0]).priority, BehaviorPriority::avoidance);
}

TEST_F(ActionPlannerTest, AvoidObstacleIsOneRotationAndStopIsOneStop) {
  SimpleBehavior avoid;
  avoid.kind = SimpleBehaviorKind::avoid_obstacle;
  avoid.priority = BehaviorPriority::avoidance;
  avoid.turn_rad = 0.9;
  auto steps = plan(avoid);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(action(steps[0]).kind, AtomicActionKind::rotate_in_place);
  EXPECT_DOUBLE_EQ(action(steps[0]).angle_rad, 0.9);
  EXPECT_EQ(action(steps[0]).priority, BehaviorPriority::avoidance);
  steps = plan(SimpleBehavior{});
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(action(steps[0]).kind, AtomicActionKind::stop);
}

TEST_F(ActionPlannerTest, ActionsCarryTheirBehaviorPriorityStimulusAndSalience) {
  SimpleBehavior b = evade(0.25, 1.0);
  b.stimulus_ms = 1234;
  const auto steps = plan(b, {}, 1.0);
  const cranium::ItemView behavior = bench.items<SimpleBehavior>().back();
  const cranium::ItemView body = bench.items<BodyState>().back();
  for (const auto& s : steps) {
    EXPECT_EQ(action(s).behavior, behavior->id);
    EXPECT_EQ(action(s).priority, BehaviorPriority::reflex);
    EXPECT_EQ(action(s).stimulus_ms, 1234);
    EXPECT_DOUBLE_EQ(s->salience, 1.0);
    // provenance: the behavior and the body state its angles are relative to
    EXPECT_EQ(s->provenance, (std::vector<cranium::ItemId>{behavior->id, body->id}));
  }
}

TEST_F(ActionPlannerTest, NonFiniteGoToTargetIsAClearError) {
  bench.post(go_to({std::nan(""), 1.0}));
  const std::string error = error_of([&] { bench.cycle_at(1000); });
  EXPECT_TRUE(contains(error, "action_planner")) << error;
  EXPECT_TRUE(contains(error, "non-finite target")) << error;
}

}  // namespace
}  // namespace cera::test
