// cera/frames.hpp: content re-indexed between the physical workspace's robot frame and the
// mission workspace's odometry frame, as the links between the layers do it.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "cera/behaviors.hpp"
#include "cera/frames.hpp"
#include "cera/mission_percepts.hpp"
#include "cera/percepts.hpp"

namespace cera {
namespace {

template <class T>
cranium::ContentItem item_of(T payload, cranium::ContextIndex index) {
  cranium::ContentItem item;
  item.type = cranium::type_of<T>();
  item.payload = std::make_shared<T>(std::move(payload));
  item.index = index;
  return item;
}

TEST(Frames, APerceptSensedFromAPoseIsReIndexedInTheOdometryFrameThroughIt) {
  MismatchPercept m;
  m.sensed_from = {2.0, 1.0, kPi / 2};  // at (2, 1), facing +y
  cranium::ContextIndex index;
  index.add_referent({1.0, 0.0, 0.0}).add_referent({1.0, 0.5, 0.0}).set_time(1234);
  in_frame<RobotFrame>(index);
  const cranium::ContentItem item = item_of(m, index);

  const cranium::ContextIndex odometry = odometry_index(item);
  EXPECT_EQ(frame_of(odometry), "odometry");
  ASSERT_EQ(odometry.referents().size(), 2u);
  EXPECT_NEAR(odometry.referents()[0].x, 2.0, 1e-12);  // 1 m ahead of a robot facing +y
  EXPECT_NEAR(odometry.referents()[0].y, 2.0, 1e-12);
  EXPECT_NEAR(odometry.referents()[1].x, 1.5, 1e-12);
  EXPECT_NEAR(odometry.referents()[1].y, 2.0, 1e-12);
  EXPECT_EQ(odometry.time(), 1234);
  // already in the odometry frame: unchanged
  const cranium::ContentItem moved = item_of(m, odometry);
  EXPECT_EQ(odometry_index(moved).referents()[0], odometry.referents()[0]);
}

TEST(Frames, ABehaviorPlannedInTheMissionLayerGoesDownInTheRobotFrameOfItsPlanningPose) {
  SimpleBehavior go;
  go.kind = SimpleBehaviorKind::go_to;
  go.planned_from = {1.0, 0.0, kPi};  // at (1, 0) facing -x
  cranium::ContextIndex index = index_at(OdometryPoint(0.0, 0.0));
  index.set(kHeadingDimension, 0.0);
  const cranium::ContentItem item = item_of(go, index);

  const cranium::ContextIndex robot = robot_index(item);
  EXPECT_EQ(frame_of(robot), "robot");
  EXPECT_NEAR(robot.referents()[0].x, 1.0, 1e-12);  // the origin is 1 m ahead of it
  EXPECT_NEAR(robot.referents()[0].y, 0.0, 1e-12);
  EXPECT_NEAR(std::abs(*robot.get(kHeadingDimension)), kPi, 1e-12);  // a heading turns with the frame
  // and back up: where it started
  const cranium::ContextIndex back = odometry_index(item_of(go, robot));
  EXPECT_NEAR(back.referents()[0].x, 0.0, 1e-12);
  EXPECT_NEAR(back.referents()[0].y, 0.0, 1e-12);
  EXPECT_NEAR(*back.get(kHeadingDimension), 0.0, 1e-12);
}

TEST(Frames, AnIndexThatDoesNotSayItsFrameIsTheRobotFrameAndATypeWithoutAPoseCannotMove) {
  BumperComplexPercept b;
  b.sensed_from = {0.0, 0.0, kPi / 2};
  cranium::ContextIndex untagged;
  untagged.add_referent({0.26, 0.0, 0.0});
  EXPECT_EQ(robot_index(item_of(b, untagged)).referents()[0], untagged.referents()[0]);
  EXPECT_NEAR(odometry_index(item_of(b, untagged)).referents()[0].y, 0.26, 1e-12);

  WallPercept w;  // a mission percept: it has no robot pose to move through
  EXPECT_THROW(odometry_index(item_of(w, untagged)), std::invalid_argument);
  EXPECT_THROW(robot_index(item_of(w, index_at(OdometryPoint(1.0, 1.0)))), std::invalid_argument);
  // no referents: nothing to move
  EXPECT_NO_THROW(odometry_index(item_of(w, cranium::ContextIndex{})));
}

}  // namespace
}  // namespace cera
