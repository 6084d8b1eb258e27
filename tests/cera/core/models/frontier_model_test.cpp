// The frontier baseline (src/cera/core/models/frontier_model.cpp): attention goes to the
// nearest reachable frontier of the robot's map; a frontier whose mission behavior failed, or
// ended there with the frontier still in place, is blacklisted.
#include <gtest/gtest.h>

#include "core/core_test_support.hpp"

namespace cera::test {
namespace {

TEST(FrontierModel, PointsAttentionAtTheNearestReachableFrontier) {
  const Pose2 robot{1.5, 0.0, 0.0};
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  CoreInput in = input_at(0, robot);
  in.map = corridor_map(robot);
  const CoreCommands out = model->step(in);
  ASSERT_TRUE(out.attention);
  // the corridor's east end (x = 4) is 2.5 m away, its west end 5.5 m
  EXPECT_GT(out.attention->target.x(), 3.5);
  EXPECT_LT(std::abs(out.attention->target.y()), 0.5);
  EXPECT_EQ(out.attention->reason, "nearest_frontier");

  // from the other side of the corridor the west end is the nearer one
  std::unique_ptr<CognitiveModel> other = make_model("frontier");
  CoreInput west = input_at(0, {-1.5, 0.0, 0.0});
  west.map = corridor_map({-1.5, 0.0, 0.0});
  const CoreCommands west_out = other->step(west);
  ASSERT_TRUE(west_out.attention);
  EXPECT_LT(west_out.attention->target.x(), -3.5);
}

TEST(FrontierModel, WithoutAMapItSaysNothing) {
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  EXPECT_FALSE(model->step(input_at(0, {})).attention);
}

TEST(FrontierModel, AFrontierWhoseBehaviorFailedIsBlacklisted) {
  const Pose2 robot{1.5, 0.0, 0.0};
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  CoreInput in = input_at(0, robot);
  in.map = corridor_map(robot);
  const CoreCommands first = model->step(in);
  ASSERT_TRUE(first.attention);
  const OdometryPoint east = first.attention->target;

  // the mission layer reports that the way there failed: the model turns to the other end
  CoreInput later = input_at(200, robot);
  later.map = in.map;
  later.goal_reports.push_back(failed_goal(10, east));
  const CoreCommands second = model->step(later);
  ASSERT_TRUE(second.attention);
  EXPECT_LT(second.attention->target.x(), -3.5);
  const auto state = model->state();
  ASSERT_EQ(state.size(), 1u);
  EXPECT_EQ(state[0], (std::pair<std::string, double>{"blacklisted", 1.0}));

  // and does not come back to it on later plans
  CoreInput much_later = input_at(5000, robot);
  much_later.map = in.map;
  const CoreCommands third = model->step(much_later);
  if (third.attention) {
    EXPECT_LT(third.attention->target.x(), -3.5);
  }
}

// A behavior that got there, with the frontier still unseen (out of the sonar ring's view),
// ends the target at once, before the replan period; a started one changes nothing.
TEST(FrontierModel, AFrontierStillThereWhenItsBehaviorCompletedIsPassedOver) {
  const Pose2 robot{1.5, 0.0, 0.0};
  std::unique_ptr<CognitiveModel> model = make_model("frontier", {{"replan_period_s", 10.0}});
  CoreInput in = input_at(0, robot);
  in.map = corridor_map(robot);
  const CoreCommands first = model->step(in);
  ASSERT_TRUE(first.attention);
  const OdometryPoint east = first.attention->target;

  CoreInput started = input_at(100, robot);
  started.map = in.map;
  started.goal_reports.push_back(goal_report(10, east, BehaviorOutcome::started));
  EXPECT_FALSE(model->step(started).attention);

  CoreInput completed = input_at(200, robot);
  completed.map = in.map;
  completed.goal_reports.push_back(goal_report(11, east, BehaviorOutcome::completed));
  const CoreCommands second = model->step(completed);
  ASSERT_TRUE(second.attention);
  EXPECT_LT(second.attention->target.x(), -3.5);
  EXPECT_EQ(model->state()[0].second, 1.0);
}

TEST(FrontierModel, HoldsItsTargetUntilTheReplanPeriod) {
  const Pose2 robot{1.5, 0.0, 0.0};
  std::unique_ptr<CognitiveModel> model = make_model("frontier", {{"replan_period_s", 2.0}});
  CoreInput in = input_at(0, robot);
  in.map = corridor_map(robot);
  ASSERT_TRUE(model->step(in).attention);
  in.now_ms = 1000;
  EXPECT_FALSE(model->step(in).attention);  // same target, nothing new to say
}

TEST(FrontierModel, RejectsBadParameters) {
  EXPECT_THROW(make_model("frontier", {{"reached_m", 0.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("frontier", {{"replan_period_s", -1.0}}), std::invalid_argument);
}

}  // namespace
}  // namespace cera::test
