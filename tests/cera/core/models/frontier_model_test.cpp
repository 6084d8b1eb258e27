// The frontier baseline (src/cera/core/models/frontier_model.cpp): attention goes to the
// nearest reachable frontier of the robot's map; a frontier whose mission behavior failed, or
// ended there with the frontier still in place, is blacklisted until the map around it changes
// or blacklist_s has passed; with no opening of min_frontier_cells in reach, a smaller one does;
// a failure without the robot having moved leaves the mission layer to move it first; a frontier
// along a wall is looked at from a metre off the wall.
#include <gtest/gtest.h>

#include "core/core_test_support.hpp"

namespace cera::test {
namespace {

// The map percept the mapper would send with this grid.
std::shared_ptr<const MapPercept> percept_of(std::shared_ptr<OccupancyGrid> grid, Pose2 robot) {
  auto map = std::make_shared<MapPercept>();
  map->grid = grid;
  map->robot = robot;
  map->known_free_m2 = grid->known_free_area_m2();
  return map;
}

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
  EXPECT_EQ(out.attention->reason, "informative_frontier");  // open unknown space lies behind both ends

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
  const Pose2 moved{0.8, 0.0, 0.0};
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  CoreInput in = input_at(0, robot);
  in.map = corridor_map(robot);
  const CoreCommands first = model->step(in);
  ASSERT_TRUE(first.attention);
  const OdometryPoint east = first.attention->target;

  // the mission layer reports that the way there failed, the robot having got 0.7 m along it
  // (a failure without moving: FailingWithoutMovingYieldsToTheMissionLayer): the model turns
  // to the other end
  CoreInput later = input_at(200, moved);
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

// The corridor of corridor_map with both ends walled shut (the sonar smeared its doorways),
// except `gap` cells of the east end (and of the west end too if `both`), left unknown: a
// frontier of `gap` cells.
std::shared_ptr<const MapPercept> shut_corridor_map(Pose2 robot, int gap, bool both = false) {
  auto grid = std::make_shared<OccupancyGrid>(Vec2{-5, -5}, 100, 100, 0.1);
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 100; ++ix) {
      const Vec2 c = grid->center_of({ix, iy});
      const bool in_gap = (both || c.x() > 0) && iy >= 50 - gap / 2 && iy < 50 - gap / 2 + gap;
      if (std::abs(c.x()) > 4.2) continue;
      if (std::abs(c.x()) > 4.0) {
        if (std::abs(c.y()) < 0.7 && !in_gap) grid->add_evidence({ix, iy}, 3.0f);
      } else if (std::abs(c.y()) < 0.5) {
        grid->add_evidence({ix, iy}, -3.0f);
      } else if (std::abs(c.y()) < 0.7) {
        grid->add_evidence({ix, iy}, 3.0f);
      }
    }
  }
  return percept_of(grid, robot);
}

// Seen from afar, a doorway's jambs smear across it until a cell or two of frontier is left:
// fewer than min_frontier_cells (4), and still the way out of the room.
TEST(FrontierModel, WithNoLargerFrontierInReachAGapOfTwoCellsIsWhereItGoes) {
  const Pose2 robot{1.5, 0.0, 0.0};
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  CoreInput in = input_at(0, robot);
  in.map = shut_corridor_map(robot, 2);
  const CoreCommands out = model->step(in);
  ASSERT_TRUE(out.attention);
  EXPECT_GT(out.attention->target.x(), 3.5);
  EXPECT_LT(std::abs(out.attention->target.y()), 0.3);

  // with the room shut all round there is nothing to go to
  std::unique_ptr<CognitiveModel> shut = make_model("frontier");
  CoreInput closed = input_at(0, robot);
  closed.map = shut_corridor_map(robot, 0);
  EXPECT_FALSE(shut->step(closed).attention);
}

// A gap chosen as the fallback is held while it is still a frontier, as any target is: the
// robot does not zigzag between two gaps as it moves between them.
TEST(FrontierModel, AGapItGoesToIsHeldWhileTheOtherBecomesNearer) {
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  CoreInput in = input_at(0, {0.3, 0.0, 0.0});
  in.map = shut_corridor_map({0.3, 0.0, 0.0}, 2, true);
  const CoreCommands first = model->step(in);
  ASSERT_TRUE(first.attention);
  EXPECT_GT(first.attention->target.x(), 3.5);  // east is nearer
  CoreInput moved = input_at(2000, {-0.3, 0.0, 0.0});  // now west is
  moved.map = shut_corridor_map({-0.3, 0.0, 0.0}, 2, true);
  EXPECT_FALSE(model->step(moved).attention);
}

// Both ends failed: before, the robot parked for the rest of the episode. A blacklisted place
// is tried again after blacklist_s.
TEST(FrontierModel, ABlacklistedFrontierIsTriedAgainAfterBlacklistS) {
  const Pose2 robot{1.5, 0.0, 0.0};
  const Pose2 moved{0.8, 0.0, 0.0};  // each failure is reported 0.7 m from where its target was chosen
  std::unique_ptr<CognitiveModel> model = make_model("frontier", {{"blacklist_s", 10.0}});
  CoreInput in = input_at(0, robot);
  in.map = corridor_map(robot);
  const CoreCommands first = model->step(in);
  ASSERT_TRUE(first.attention);
  const OdometryPoint east = first.attention->target;
  ASSERT_GT(east.x(), 3.5);

  CoreInput later = input_at(200, moved);
  later.map = in.map;
  later.goal_reports.push_back(failed_goal(10, east));
  const CoreCommands second = model->step(later);
  ASSERT_TRUE(second.attention);
  const OdometryPoint west = second.attention->target;
  ASSERT_LT(west.x(), -3.5);

  CoreInput both = input_at(400, robot);
  both.map = in.map;
  both.goal_reports.push_back(failed_goal(11, west));
  EXPECT_FALSE(model->step(both).attention);  // everything reachable is blacklisted
  EXPECT_EQ(model->state()[0].second, 2.0);

  CoreInput still = input_at(10100, robot);  // 9.9 s after the east end failed
  still.map = in.map;
  EXPECT_FALSE(model->step(still).attention);

  CoreInput expired = input_at(10300, robot);  // 10.1 s: the east end is forgotten
  expired.map = in.map;
  const CoreCommands again = model->step(expired);
  ASSERT_TRUE(again.attention);
  EXPECT_GT(again.attention->target.x(), 3.5);
  EXPECT_EQ(model->state()[0].second, 1.0);
}

// The map changing around a blacklisted place (the way may have opened) forgets it, once the
// mission layer no longer passes over it (30 s), long before blacklist_s.
TEST(FrontierModel, ABlacklistedFrontierIsTriedAgainWhenTheMapAroundItChanges) {
  const Pose2 robot{1.5, 0.0, 0.0};
  const Pose2 moved{0.8, 0.0, 0.0};  // each failure is reported 0.7 m from where its target was chosen
  std::unique_ptr<CognitiveModel> model = make_model("frontier", {{"blacklist_s", 1000.0}});
  CoreInput in = input_at(0, robot);
  in.map = corridor_map(robot);
  const OdometryPoint east = model->step(in).attention.value().target;

  CoreInput later = input_at(200, moved);
  later.map = in.map;
  later.goal_reports.push_back(failed_goal(10, east));
  const OdometryPoint west = model->step(later).attention.value().target;
  CoreInput both = input_at(400, robot);
  both.map = in.map;
  both.goal_reports.push_back(failed_goal(11, west));
  EXPECT_FALSE(model->step(both).attention);

  // the corridor turns out to go on east by 0.4 m (and the same map again changes nothing)
  CoreInput same = input_at(1500, robot);
  same.map = in.map;
  EXPECT_FALSE(model->step(same).attention);
  auto grid = std::make_shared<OccupancyGrid>(*in.map->grid);
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 100; ++ix) {
      const Vec2 c = grid->center_of({ix, iy});
      if (c.x() <= 4.0 || c.x() > 4.4) continue;
      if (std::abs(c.y()) < 0.5) grid->add_evidence({ix, iy}, -3.0f);
      else if (std::abs(c.y()) < 0.7) grid->add_evidence({ix, iy}, 3.0f);
    }
  }
  auto grown = std::make_shared<MapPercept>(*in.map);
  grown->grid = grid;
  CoreInput soon = input_at(20000, robot);  // not within 30 s of its end, when the mission layer passes over it
  soon.map = grown;
  EXPECT_FALSE(model->step(soon).attention);
  CoreInput changed = input_at(30300, robot);
  changed.map = grown;
  const CoreCommands again = model->step(changed);
  ASSERT_TRUE(again.attention);
  EXPECT_GT(again.attention->target.x(), 3.9);
}

// A way that failed with the robot still where it chose the target: the robot could not start
// on it (the avoidance reflex turning it back beside a wall), and the next frontier's way starts
// the same. The model says nothing, leaving the mission layer's own exploration to move the
// robot, until the robot has moved reached_m (0.6 m) or 30 s have passed; then it chooses again,
// without the failed end.
TEST(FrontierModel, FailingWithoutMovingYieldsToTheMissionLayer) {
  const Pose2 robot{1.5, 0.0, 0.0};
  const std::shared_ptr<const MapPercept> map = corridor_map(robot);
  const auto at = [&](cranium::TimeMs now, Pose2 pose, std::optional<OdometryPoint> failed = std::nullopt) {
    CoreInput in = input_at(now, pose);
    in.map = map;
    if (failed) in.goal_reports.push_back(failed_goal(10, *failed));
    return in;
  };
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  const OdometryPoint east = model->step(at(0, robot)).attention.value().target;
  ASSERT_GT(east.x(), 3.5);
  EXPECT_FALSE(model->step(at(8000, {1.6, 0.1, 1.0}, east)).attention);  // turned on the spot, 0.14 m off
  EXPECT_FALSE(model->step(at(12000, {1.3, 0.0, 2.0})).attention);       // 0.32 m from where it was stuck
  const CoreCommands next = model->step(at(14000, {0.9, 0.0, 3.1}));     // 0.71 m: free again
  ASSERT_TRUE(next.attention);
  EXPECT_LT(next.attention->target.x(), -3.5);

  // never moved: after 30 s it chooses again anyway
  std::unique_ptr<CognitiveModel> other = make_model("frontier");
  ASSERT_TRUE(other->step(at(0, robot)).attention);
  EXPECT_FALSE(other->step(at(8000, robot, east)).attention);
  EXPECT_FALSE(other->step(at(37900, robot)).attention);
  const CoreCommands again = other->step(at(38100, robot));
  ASSERT_TRUE(again.attention);
  EXPECT_LT(again.attention->target.x(), -3.5);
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

// The corridor of corridor_map with its east end walled off 0.3 m past its end: what is left of
// the unknown there is a pocket against walls, as sonar leaves along them, and shows nothing new.
std::shared_ptr<const MapPercept> pocket_corridor_map(Pose2 robot) {
  auto grid = std::make_shared<OccupancyGrid>(*corridor_map(robot)->grid);
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 100; ++ix) {
      const Vec2 c = grid->center_of({ix, iy});
      if (c.x() <= 4.0 || c.x() > 4.5 || std::abs(c.y()) > 0.7) continue;
      if (c.x() > 4.3 || std::abs(c.y()) > 0.5) grid->add_evidence({ix, iy}, 3.0f);
    }
  }
  return percept_of(grid, robot);
}

// The nearest frontier (the east end, 2.5 m) opens onto a pocket; the west end (5.5 m) onto open
// unknown space: the baseline goes west, for the unknown area it will see per metre driven.
TEST(FrontierModel, PrefersTheFrontierThatShowsMoreUnknownSpacePerMetre) {
  const Pose2 robot{1.5, 0.0, 0.0};
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  CoreInput in = input_at(0, robot);
  in.map = pocket_corridor_map(robot);
  ASSERT_EQ(find_frontiers(*in.map->grid, 4).size(), 2u);  // both ends are frontiers
  const CoreCommands out = model->step(in);
  ASSERT_TRUE(out.attention);
  EXPECT_LT(out.attention->target.x(), -3.5);
  EXPECT_EQ(out.attention->reason, "informative_frontier");

  // with the west end blacklisted (its way failed 0.7 m along), the pocket is still somewhere to
  // go: the nearest frontier
  CoreInput later = input_at(200, {0.8, 0.0, 0.0});
  later.map = in.map;
  later.goal_reports.push_back(failed_goal(10, out.attention->target));
  const CoreCommands second = model->step(later);
  ASSERT_TRUE(second.attention);
  EXPECT_GT(second.attention->target.x(), 3.5);
  EXPECT_EQ(second.attention->reason, "nearest_frontier");
}

// A 2.5 m wide strip along a wall (the wall at y < 0, another at y > 2.5), known from x = -4 to
// x = 1, unknown beyond: what a robot following a wall 0.3 m off it has mapped. The nearest
// reachable cell of the east frontier is beside the wall, where the sonar cones meet the wall
// ~1.2 m ahead; the baseline looks at that frontier from view_clearance_m (1 m) off the wall.
std::shared_ptr<const MapPercept> wall_strip_map(Pose2 robot) {
  auto grid = std::make_shared<OccupancyGrid>(Vec2{-5, -5}, 100, 100, 0.1);
  for (int iy = 0; iy < 100; ++iy) {
    for (int ix = 0; ix < 100; ++ix) {
      const Vec2 c = grid->center_of({ix, iy});
      if (c.x() < -4.0 || c.x() > 1.0) continue;
      if (c.y() > 0.0 && c.y() < 2.5) grid->add_evidence({ix, iy}, -3.0f);
      else if ((c.y() > -0.2 && c.y() < 0.0) || (c.y() > 2.5 && c.y() < 2.7)) grid->add_evidence({ix, iy}, 3.0f);
    }
  }
  return percept_of(grid, robot);
}

TEST(FrontierModel, LooksAtAFrontierAlongAWallFromAMetreOffTheWall) {
  const Pose2 robot{-0.5, 0.3, 0.0};
  std::unique_ptr<CognitiveModel> model = make_model("frontier");
  CoreInput in = input_at(0, robot);
  in.map = wall_strip_map(robot);
  const CoreCommands out = model->step(in);
  ASSERT_TRUE(out.attention);
  EXPECT_GT(out.attention->target.x(), 0.0);  // the east frontier (x = 1), not the west one (x = -4)
  EXPECT_GT(out.attention->target.y(), 0.9);  // a metre off the wall, not beside it
  EXPECT_LT(out.attention->target.y(), 1.6);  // and no farther than it must be from the frontier
  EXPECT_EQ(out.attention->reason, "informative_frontier");

  // with no stand-off it goes to the frontier's nearest reachable cell, beside the wall
  std::unique_ptr<CognitiveModel> near = make_model("frontier", {{"stand_off_m", 0.0}});
  const CoreCommands near_out = near->step(in);
  ASSERT_TRUE(near_out.attention);
  EXPECT_GT(near_out.attention->target.x(), 0.0);
  EXPECT_LT(near_out.attention->target.y(), 0.6);
}

TEST(FrontierModel, RejectsBadParameters) {
  EXPECT_THROW(make_model("frontier", {{"sensor_range_m", 0.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("frontier", {{"reached_m", 0.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("frontier", {{"replan_period_s", -1.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("frontier", {{"blacklist_s", 0.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("frontier", {{"forget_changed_cells", 0.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("frontier", {{"approach_m", -1.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("frontier", {{"view_clearance_m", -1.0}}), std::invalid_argument);
  EXPECT_THROW(make_model("frontier", {{"stand_off_m", -0.5}}), std::invalid_argument);
}

}  // namespace
}  // namespace cera::test
