#include "physical_fixture.hpp"

namespace cera::test {
namespace {

struct BumpReflexTest : ::testing::Test {
  Bench bench;
  void SetUp() override {
    bench.accept<BumperComplexPercept>("bumper_aggregator")
        .add(std::make_unique<BumpReflex>())
        .build();
  }
  // A contact spanning [right_deg, left_deg], sensed at t.
  cranium::ItemView bump(bool front, double right_deg, double left_deg, cranium::TimeMs t) {
    BumperComplexPercept c;
    c.front = front;
    c.right_angle = wrap_angle(deg_to_rad(right_deg));
    c.left_angle = wrap_angle(deg_to_rad(left_deg));
    cranium::PostOptions o;
    o.index.add_referent({0.26, 0, 0}).set_time(t);
    bench.post(c, o);
    bench.cycle_at(t + 5);
    return bench.items<SimpleBehavior>().back();
  }
};

TEST_F(BumpReflexTest, FrontLeftContactBacksUpAndTurnsRight) {
  const cranium::ItemView v = bump(true, 7, 64, 1000);  // panels +19 and +52
  const SimpleBehavior& b = v->as<SimpleBehavior>();
  EXPECT_EQ(b.kind, SimpleBehaviorKind::evade_bump);
  EXPECT_EQ(b.priority, BehaviorPriority::reflex);
  EXPECT_DOUBLE_EQ(b.back_off_m, 0.25);  // positive: reverse
  EXPECT_DOUBLE_EQ(b.turn_rad, -deg_to_rad(60));
  EXPECT_DOUBLE_EQ(b.speed, 0.3);
  EXPECT_EQ(b.stimulus_ms, 1000);
  EXPECT_DOUBLE_EQ(v->salience, 1.0);
  EXPECT_EQ(v->provenance,
            std::vector<cranium::ItemId>{bench.items<BumperComplexPercept>().at(0)->id});
  // CI-index: 0.25 m behind the start, turned 60 degrees right
  EXPECT_TRUE(near(referent(*v, 0), {-0.25, 0.0}));
  EXPECT_DOUBLE_EQ(*v->index.get(cranium::Dimension("heading")), -deg_to_rad(60));
}

TEST_F(BumpReflexTest, FrontRightContactTurnsLeft) {
  const SimpleBehavior b = bump(true, -64, -7, 100)->as<SimpleBehavior>();
  EXPECT_DOUBLE_EQ(b.back_off_m, 0.25);
  EXPECT_DOUBLE_EQ(b.turn_rad, deg_to_rad(60));
}

TEST_F(BumpReflexTest, RearLeftContactDrivesForwardAndTurnsRight) {
  // rear panels at 128 and 161 degrees: behind, on the robot's left
  const SimpleBehavior b = bump(false, 116, 173, 100)->as<SimpleBehavior>();
  EXPECT_DOUBLE_EQ(b.back_off_m, -0.25);  // negative: forward, away from the contact
  EXPECT_DOUBLE_EQ(b.turn_rad, -deg_to_rad(60));
}

TEST_F(BumpReflexTest, RearRightContactDrivesForwardAndTurnsLeft) {
  const SimpleBehavior b = bump(false, -173, -116, 100)->as<SimpleBehavior>();
  EXPECT_DOUBLE_EQ(b.back_off_m, -0.25);
  EXPECT_DOUBLE_EQ(b.turn_rad, deg_to_rad(60));
}

TEST_F(BumpReflexTest, EveryNewComplexPerceptMakesOneBehavior) {
  bump(true, -12, 12, 100);
  bump(true, -12, 12, 200);
  bench.cycle_at(300);
  EXPECT_EQ(bench.items<SimpleBehavior>().size(), 2u);
}

TEST(BumpReflexConfig, RejectsANonPositiveSpeed) {
  EXPECT_TRUE(contains(error_of([] { BumpReflex r({0.25, 60, 0.0}); }), "speed > 0"));
}

// Loop (a) of figure 5 with no mission or core layer: a raw bumper contact -> single percepts ->
// complex percept -> evade_bump -> atomic actions -> single actions -> dispatcher -> motors, all
// in the cycle the contact comes in.
TEST(BumpReflexLoop, BumpReachesTheMotorsAsAReverseCommandWithinOneCycle) {
  MotorLog motor;
  Bench bench;
  bench.accept<RawBumperContact>("bumper_service")
      .accept<RawOdometry>("odometry_service")
      .accept<ObstacleComplexPercept>("obstacle_aggregator")  // the dispatcher asks for it; none here
      .add(std::make_unique<ProprioceptionModule>())
      .add(std::make_unique<BumperPreprocessor>(pioneer_panels()))
      .add(std::make_unique<BumperAggregator>(pioneer_panels()))
      .add(std::make_unique<BumpReflex>())
      .add(std::make_unique<ActionPlanner>())
      .add(std::make_unique<ActionPreprocessor>())
      .add(
          std::make_unique<ActionDispatcher>(ActionDispatcherConfig{}, MotorLimits{}, motor.sink()))
      .build();
  Unicycle base;
  bench.post(base.odometry(1000));
  bench.cycle_at(1000);
  ASSERT_EQ(motor.commands.size(), 1u);
  EXPECT_EQ(motor.last().v, 0.0);  // idle

  // b2, b3, b4 pressed while driving
  bench.post(base.odometry(1050));
  bench.post(contact(3, true, 1041));
  bench.post(contact(2, true, 1042));
  bench.post(contact(1, true, 1042));
  const cranium::CycleReport report = bench.cycle_at(1050);

  // rounds: 1 preprocessors, 2 aggregator (and the dispatcher's tick), 3 reflex, 4 planner,
  // 5 action preprocessor, 6 dispatcher
  EXPECT_EQ(report.rounds, 6);
  ASSERT_EQ(bench.items<BumperComplexPercept>().size(), 1u);
  const auto behaviors = bench.payloads<SimpleBehavior>();
  ASSERT_EQ(behaviors.size(), 1u);
  EXPECT_EQ(behaviors[0].kind, SimpleBehaviorKind::evade_bump);
  const auto actions = bench.payloads<SingleAction>();
  ASSERT_EQ(actions.size(), 2u);
  EXPECT_EQ(actions[0].action.kind, AtomicActionKind::move_straight);
  EXPECT_EQ(actions[1].action.kind, AtomicActionKind::rotate_in_place);

  const MotorCommand& c = motor.last();
  EXPECT_LT(c.v, 0.0);  // reverse
  EXPECT_DOUBLE_EQ(c.v, -0.3);
  EXPECT_EQ(c.w, 0.0);
  EXPECT_EQ(c.stimulus_ms, 1041);
  EXPECT_EQ(c.issued_ms, 1050);
  const auto records = bench.payloads<DispatchRecord>();
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].outcome, DispatchOutcome::started);
}

}  // namespace
}  // namespace cera::test
