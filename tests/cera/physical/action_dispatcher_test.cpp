#include "physical_fixture.hpp"

namespace cera::test {
namespace {

// The top-down chain: simple behaviors -> planner -> preprocessor -> dispatcher -> motors, with
// a unicycle that follows the motor commands and reports its odometry as body state every
// 50 ms tick.
struct ActionDispatcherTest : ::testing::Test {
  MotorLog motor;
  std::unique_ptr<Bench> bench;
  Unicycle base;
  cranium::TimeMs t = 1000;

  void SetUp() override { build({}, {}); }
  void build(ActionDispatcherConfig config, MotorLimits limits) {
    bench = std::make_unique<Bench>();
    bench->accept<SimpleBehavior>("mission")
        .accept<BodyState>("proprioception")
        .accept<ObstacleComplexPercept>("obstacle_aggregator")
        .add(std::make_unique<ActionPlanner>())
        .add(std::make_unique<ActionPreprocessor>())
        .add(std::make_unique<ActionDispatcher>(config, limits, motor.sink()))
        .build();
    bench->post(base.body(t));
    bench->cycle_at(t);
  }

  // 50 ms of driving by the last command, then the odometry comes in
  cranium::CycleReport tick() {
    t += 50;
    base.follow(motor.last(), 0.05);
    bench->post(base.body(t));
    for (ObstacleComplexPercept& o : seen_) {  // sensed where the robot now is
      o.sensed_from = base.pose;
      bench->post(o);
    }
    seen_.clear();
    return bench->cycle_at(t);
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) tick();
  }
  // Ticks until the newest simple behavior reports `outcome`; false after max_ticks (under the
  // items' 10 s lifetime).
  bool run_until(BehaviorOutcome outcome, int max_ticks = 150) {
    for (int i = 0; i < max_ticks; ++i) {
      tick();
      for (const BehaviorStatus& s : statuses()) {
        if (s.outcome == outcome && s.behavior == bench->items<SimpleBehavior>().back()->id)
          return true;
      }
    }
    return false;
  }
  void behave(const SimpleBehavior& b) {
    cranium::PostOptions o;
    o.salience = b.priority == BehaviorPriority::mission ? 0.5 : 1.0;
    bench->post(b, o);
  }
  std::vector<DispatchRecord> records() const { return bench->payloads<DispatchRecord>(); }
  std::vector<BehaviorStatus> statuses() const { return bench->payloads<BehaviorStatus>(); }
  std::vector<DispatchOutcome> outcomes() const {
    std::vector<DispatchOutcome> o;
    for (const DispatchRecord& r : records()) o.push_back(r.outcome);
    return o;
  }
  cranium::ItemId behavior_id(std::size_t n) const {
    return bench->items<SimpleBehavior>().at(n)->id;
  }
  // An obstacle at `bearing_deg`, `distance` from the front of the outline (ahead: the point
  // (0.26 + distance, its bearing's y), whose footprint distance is just that), as the obstacle
  // aggregator reports it: seen by the next tick's scan, in the robot frame there.
  void obstacle(double distance, double bearing_deg) {
    const double b = deg_to_rad(bearing_deg), x = 0.26 + distance;
    ObstacleComplexPercept o;
    o.points = {std::cos(b) > 0.5 ? RobotPoint(x, x * std::tan(b)) : RobotPoint(x * unit(b))};
    seen_.push_back(o);
  }
  std::vector<ObstacleComplexPercept> seen_;
};

SimpleBehavior avoid(double turn_rad) {
  SimpleBehavior b;
  b.kind = SimpleBehaviorKind::avoid_obstacle;
  b.priority = BehaviorPriority::avoidance;
  b.turn_rad = turn_rad;
  return b;
}

TEST_F(ActionDispatcherTest, IdleDispatcherCommandsStandstillEveryTick) {
  ticks(3);
  ASSERT_EQ(motor.commands.size(), 4u);
  for (const MotorCommand& c : motor.commands) {
    EXPECT_EQ(c.v, 0.0);
    EXPECT_EQ(c.w, 0.0);
    EXPECT_EQ(c.stimulus_ms, -1);
  }
  EXPECT_EQ(motor.last().issued_ms, t);
  EXPECT_TRUE(records().empty());
}

TEST_F(ActionDispatcherTest, RotationClosesTheLoopOnOdometry) {
  behave(avoid(kPi / 2));
  ASSERT_TRUE(run_until(BehaviorOutcome::completed));
  EXPECT_NEAR(base.pose.theta, kPi / 2, deg_to_rad(2.0));
  EXPECT_NEAR(base.pose.x, 0.0, 1e-12);
  // turned left at no more than the planned turn rate, then stopped
  bool turned = false;
  for (std::size_t i = 1; i + 1 < motor.commands.size(); ++i) {
    EXPECT_EQ(motor.commands[i].v, 0.0);
    EXPECT_GE(motor.commands[i].w, 0.0);
    EXPECT_LE(motor.commands[i].w, 1.5);
    turned = turned || motor.commands[i].w > 0.0;
  }
  EXPECT_TRUE(turned);
  EXPECT_EQ(motor.last().w, 0.0);
  // records only for the events; statuses for the behavior
  EXPECT_EQ(outcomes(),
            (std::vector<DispatchOutcome>{DispatchOutcome::started, DispatchOutcome::completed}));
  const auto st = statuses();
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0].outcome, BehaviorOutcome::started);
  EXPECT_EQ(st[1].outcome, BehaviorOutcome::completed);
  EXPECT_EQ(st[1].kind, SimpleBehaviorKind::avoid_obstacle);
  EXPECT_EQ(st[1].behavior, behavior_id(0));
}

TEST_F(ActionDispatcherTest, StraightMoveClosesTheLoopOnOdometryAndTapers) {
  behave(go_to({1.0, 0.0}));
  ASSERT_TRUE(run_until(BehaviorOutcome::completed));
  EXPECT_NEAR(base.pose.x, 1.0, 0.02);
  EXPECT_NEAR(base.pose.y, 0.0, 1e-9);
  double first = 0.0, slowest = 1.0;
  for (const MotorCommand& c : motor.commands) {
    EXPECT_GE(c.v, 0.0);
    if (c.v > 0.0 && first == 0.0) first = c.v;
    if (c.v > 0.0) slowest = std::min(slowest, c.v);
  }
  EXPECT_DOUBLE_EQ(first, 0.45);  // cruise while far
  EXPECT_LT(slowest, 0.2);        // braking near the end
  const auto rec = records();
  ASSERT_EQ(rec.size(), 2u);
  EXPECT_EQ(rec[1].outcome, DispatchOutcome::completed);
  EXPECT_GE(rec[1].scheduled_ms, rec[1].planned_ms);
}

TEST_F(ActionDispatcherTest, GoToOffToTheSideTurnsThenDrivesToTheTarget) {
  base.pose = {0.0, 0.0, 0.3};
  behave(go_to({0.5, 0.8}));
  ASSERT_TRUE(run_until(BehaviorOutcome::completed));
  EXPECT_NEAR(base.pose.x, 0.5, 0.04);
  EXPECT_NEAR(base.pose.y, 0.8, 0.04);
  EXPECT_EQ(outcomes().size(), 4u);  // rotate started, completed; move started, completed
}

TEST_F(ActionDispatcherTest, HigherPriorityPreemptsTheRunningAction) {
  behave(go_to({3.0, 0.0}));
  ticks(4);
  ASSERT_GT(motor.last().v, 0.0);
  SimpleBehavior bump = evade(0.25, 1.0);
  bump.stimulus_ms = t - 3;
  behave(bump);
  tick();
  EXPECT_EQ(outcomes(),
            (std::vector<DispatchOutcome>{DispatchOutcome::started, DispatchOutcome::preempted,
                                          DispatchOutcome::started}));
  EXPECT_LT(motor.last().v, 0.0);
  EXPECT_EQ(motor.last().stimulus_ms, bump.stimulus_ms);
  const auto st = statuses();
  ASSERT_EQ(st.size(), 3u);
  EXPECT_EQ(st[1].behavior, behavior_id(0));
  EXPECT_EQ(st[1].outcome, BehaviorOutcome::preempted);
  EXPECT_EQ(st[1].kind, SimpleBehaviorKind::go_to);
  EXPECT_EQ(st[2].behavior, behavior_id(1));
  EXPECT_EQ(st[2].outcome, BehaviorOutcome::started);
  // the go_to does not come back
  const bool done = run_until(BehaviorOutcome::completed, 40);
  ASSERT_TRUE(done);
  ticks(5);
  EXPECT_EQ(motor.last().v, 0.0);
}

TEST_F(ActionDispatcherTest, NewBehaviorOfTheSamePrioritySupersedesTheOldOne) {
  behave(go_to({0.0, 3.0}));  // rotate, then move
  ticks(2);
  behave(go_to({3.0, 0.0}));
  tick();
  const auto rec = records();
  ASSERT_EQ(rec.size(), 4u);
  EXPECT_EQ(rec[1].outcome, DispatchOutcome::superseded);  // the running rotation
  EXPECT_EQ(rec[1].kind, AtomicActionKind::rotate_in_place);
  EXPECT_EQ(rec[2].outcome, DispatchOutcome::superseded);  // its queued move
  EXPECT_EQ(rec[2].kind, AtomicActionKind::move_straight);
  EXPECT_EQ(rec[3].outcome, DispatchOutcome::started);
  EXPECT_EQ(rec[3].behavior, behavior_id(1));
  const auto st = statuses();
  ASSERT_EQ(st.size(), 3u);
  EXPECT_EQ(st[1].behavior, behavior_id(0));
  EXPECT_EQ(st[1].outcome, BehaviorOutcome::preempted);
}

TEST_F(ActionDispatcherTest, LowerPriorityWaitsForTheHigherOneToComplete) {
  behave(evade(0.05, 0.0));  // short: the go_to will not have waited too long
  tick();
  behave(go_to({2.0, 0.0}));
  tick();
  EXPECT_LT(motor.last().v, 0.0);  // still backing off
  EXPECT_EQ(outcomes().size(), 1u);
  const bool started = run_until(BehaviorOutcome::started);
  ASSERT_TRUE(started);  // the go_to, once the reflex is done
  const auto st = statuses();
  ASSERT_GE(st.size(), 3u);
  EXPECT_EQ(st[1].outcome, BehaviorOutcome::completed);
  EXPECT_EQ(st[1].kind, SimpleBehaviorKind::evade_bump);
  EXPECT_EQ(st[2].kind, SimpleBehaviorKind::go_to);
  EXPECT_EQ(st[2].outcome, BehaviorOutcome::started);
}

TEST_F(ActionDispatcherTest, ActionQueuedLongerThanMaxQueueIsAbortedAsStale) {
  behave(evade(0.6, 0.0));  // about 2 s of backing off
  tick();
  behave(go_to({2.0, 0.0}));
  tick();
  ASSERT_TRUE(run_until(BehaviorOutcome::aborted));
  const auto rec = records();
  ASSERT_GE(rec.size(), 1u);
  EXPECT_EQ(rec.back().outcome, DispatchOutcome::aborted_stale);
  EXPECT_EQ(rec.back().behavior, behavior_id(1));
  EXPECT_GT(rec.back().scheduled_ms - rec.back().planned_ms, 1000);
  EXPECT_EQ(statuses().back().kind, SimpleBehaviorKind::go_to);
  tick();
  EXPECT_EQ(motor.last().v, 0.0);  // nothing left to do
  EXPECT_EQ(motor.last().w, 0.0);
}

TEST_F(ActionDispatcherTest, SafetyClipsToTheTighterOfConfigAndMotorLimits) {
  build({}, MotorLimits{0.5, 1.0});
  behave(go_to({5.0, 0.0}, 1.0));
  tick();
  EXPECT_DOUBLE_EQ(motor.last().v, 0.5);  // the motors' 0.5, not the dispatcher's 0.6
  ASSERT_EQ(records().size(), 1u);
  EXPECT_TRUE(records()[0].clipped);
  EXPECT_DOUBLE_EQ(records()[0].v, 0.5);

  build({}, MotorLimits{0.5, 1.0});
  behave(avoid(kPi / 2));
  tick();
  EXPECT_DOUBLE_EQ(motor.last().w, 1.0);  // the planner asks for 1.5 rad/s
  EXPECT_TRUE(records().back().clipped);

  ActionDispatcherConfig tight;
  tight.max_speed = 0.2;
  build(tight, {});
  behave(go_to({5.0, 0.0}));
  tick();
  EXPECT_DOUBLE_EQ(motor.last().v, 0.2);
}

TEST_F(ActionDispatcherTest, UnclippedCommandsAreRecordedAsSuch) {
  behave(go_to({5.0, 0.0}, 0.3));
  tick();
  EXPECT_FALSE(records().at(0).clipped);
}

TEST_F(ActionDispatcherTest, ForwardSpeedFadesLinearlyNearAnObstacleAhead) {
  behave(go_to({5.0, 0.0}, 0.4));
  tick();
  ASSERT_DOUBLE_EQ(motor.last().v, 0.4);
  obstacle(0.36, 5);  // halfway between slow_zone_m 0.6 and stop_zone_m 0.12
  tick();
  EXPECT_NEAR(motor.last().v, 0.2, 1e-12);
  obstacle(0.1, -5);  // inside the stop zone
  tick();
  EXPECT_EQ(motor.last().v, 0.0);
  ticks(5);  // an echo dropped from the newest scans does not make the obstacle go away...
  EXPECT_EQ(motor.last().v, 0.0);
  ticks(6);  // ...but half a second later nothing recent is ahead
  obstacle(0.1, 170);  // behind: no reason to slow
  tick();
  EXPECT_DOUBLE_EQ(motor.last().v, 0.4);
}

TEST_F(ActionDispatcherTest, AWallAlongsideDoesNotSlowTheRobot) {
  behave(go_to({5.0, 0.0}, 0.4));
  tick();
  obstacle(0.15, 50);  // close, but beside the lane the body sweeps (a corridor wall)
  tick();
  EXPECT_DOUBLE_EQ(motor.last().v, 0.4);
}

// A wall corner in the lane's margin, beside the body's path and within the stop zone: the
// robot creeps on past it (stopping there left it standing for good: the go_to could never
// finish, and nothing approaching made the avoidance reflex act). In its path, it stops.
TEST_F(ActionDispatcherTest, AnObstacleBesideThePathSlowsTheRobotToACreepButDoesNotStopIt) {
  behave(go_to({5.0, 0.0}, 0.4));
  tick();
  obstacle(0.05, 38.9);  // (0.31, 0.25): 0.07 m from the outline, 0.05 m outside its side
  tick();
  EXPECT_NEAR(motor.last().v, 0.05, 1e-12);  // kMinMoveSpeed
  const double x = base.pose.x;
  ticks(4);
  EXPECT_GT(base.pose.x, x + 0.009);
  obstacle(0.05, 0);  // and straight ahead as well
  tick();
  EXPECT_EQ(motor.last().v, 0.0);
}

TEST_F(ActionDispatcherTest, ReflexIsNotSlowedNearObstacles) {
  obstacle(0.15, 0);
  tick();
  behave(evade(-0.25, 0.5));  // a rear contact: forward, towards the obstacle ahead
  tick();
  EXPECT_DOUBLE_EQ(motor.last().v, 0.3);
}

TEST_F(ActionDispatcherTest, StaleSingleActionIsAbortedInsteadOfStarted) {
  Bench direct;
  direct.accept<SingleAction>("action_preprocessor")
      .accept<BodyState>("proprioception")
      .accept<ObstacleComplexPercept>("obstacle_aggregator")
      .accept<SimpleBehavior>("mission")
      .add(
          std::make_unique<ActionDispatcher>(ActionDispatcherConfig{}, MotorLimits{}, motor.sink()))
      .build();
  SingleAction s;
  s.action.kind = AtomicActionKind::move_straight;
  s.action.distance_m = 1.0;
  s.action.speed = 0.3;
  s.action.behavior = 99;
  s.planned_ms = 3000 - 1001;
  direct.post(s);
  direct.post(body_at({}, 3000));
  direct.cycle_at(3000);
  const auto rec = direct.payloads<DispatchRecord>();
  ASSERT_EQ(rec.size(), 1u);
  EXPECT_EQ(rec[0].outcome, DispatchOutcome::aborted_stale);
  EXPECT_EQ(rec[0].scheduled_ms, 3000);
  EXPECT_EQ(direct.payloads<BehaviorStatus>().at(0).outcome, BehaviorOutcome::aborted);
  EXPECT_EQ(motor.last().v, 0.0);

  s.planned_ms = 3100 - 1000;  // exactly max_queue_ms old: still fresh
  s.action.behavior = 100;
  direct.post(s);
  direct.cycle_at(3100);
  EXPECT_EQ(direct.payloads<DispatchRecord>().back().outcome, DispatchOutcome::started);
  EXPECT_DOUBLE_EQ(motor.last().v, 0.3);
}

TEST_F(ActionDispatcherTest, StatusOfAForwardedBehaviorNamesItsOriginal) {
  // a mission workspace whose simple behaviors are linked down to the physical one
  cranium::WorkspaceBuilder mb("mission", bench->clock, bench->executor);
  mb.set_id(2).accept_external<SimpleBehavior>("decomposer");
  std::unique_ptr<cranium::Workspace> mission = mb.build();
  mission->link(bench->ws(), {cranium::type_of<SimpleBehavior>()}, cranium::LinkPolicy::every_item);
  SimpleBehavior b = go_to({1.0, 0.0});
  b.mission_behavior = 12345;
  mission->post(b);
  mission->run_cycle();
  tick();
  const cranium::ItemId original = mission->items(cranium::type_of<SimpleBehavior>()).at(0)->id;
  const auto st = statuses();
  ASSERT_EQ(st.size(), 1u);
  EXPECT_EQ(st[0].behavior, original);
  EXPECT_NE(st[0].behavior, behavior_id(0));  // not the local copy's id
  EXPECT_EQ(st[0].mission_behavior, 12345u);
  EXPECT_EQ(st[0].kind, SimpleBehaviorKind::go_to);
}

TEST(ActionDispatcherConfig, RejectsInconsistentSafetyZones) {
  ActionDispatcherConfig c;
  c.slow_zone_m = 0.1;  // inside the stop zone
  EXPECT_TRUE(contains(error_of([&] { ActionDispatcher d(c, {}, [](const MotorCommand&) {}); }),
                       "stop_zone_m < slow_zone_m"));
  EXPECT_TRUE(contains(error_of([] { ActionDispatcher d({}, {}, nullptr); }), "motor sink"));
}

}  // namespace
}  // namespace cera::test
