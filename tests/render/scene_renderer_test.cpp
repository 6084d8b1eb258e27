// The 3D view: it shows something, follows the robot, keeps it in view, shows moved obstacles
// and the ground-truth top-down view.
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "pixel_checks.hpp"
#include "render/recorder.hpp"
#include "test_world.hpp"

namespace render {
namespace {

using testing::load_test_world;
using testing::mean_difference;
using testing::render_frames;
using testing::robot_at;
using testing::small_frames;


// Where the robot is: the pixels that differ between a frame showing only the robot (geom group
// 2) and the same frame showing no geoms at all (the same sky).
struct Silhouette {
  int pixels = 0;
  cv::Point2d centroid;
};

Silhouette silhouette(const cv::Mat& robot_only, const cv::Mat& nothing) {
  cv::Mat diff, grey, mask;
  cv::absdiff(robot_only, nothing, diff);
  cv::cvtColor(diff, grey, cv::COLOR_BGR2GRAY);
  cv::threshold(grey, mask, 8, 255, cv::THRESH_BINARY);
  const cv::Moments m = cv::moments(mask, true);
  Silhouette s;
  s.pixels = static_cast<int>(m.m00);
  if (m.m00 > 0) s.centroid = {m.m10 / m.m00, m.m01 / m.m00};
  return s;
}

TEST(SceneRenderer, AFrameIsNotBlank) {
  const auto model = load_test_world();
  const auto images = render_frames(*model, small_frames(), {robot_at(*model, 0, 0, 0, 0.3)});
  ASSERT_EQ(images.size(), 1u);
  EXPECT_EQ(images[0].cols, 160);
  EXPECT_EQ(images[0].rows, 120);
  cv::Scalar mean, stddev;
  cv::meanStdDev(images[0], mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0);
  EXPECT_GT(mean[0] + mean[1] + mean[2], 60.0);
}

TEST(SceneRenderer, TheFrameChangesAsTheRobotMoves) {
  const auto model = load_test_world();
  const auto images = render_frames(*model, small_frames(),
                                    {robot_at(*model, 0.0, 0.0, 0.0, 0.0), robot_at(*model, 5.0, 1.5, -1.0, 2.0)});
  ASSERT_EQ(images.size(), 2u);
  EXPECT_GT(mean_difference(images[0], images[1]), 8.0);
}

TEST(SceneRenderer, TheSameStateRendersTheSameFrame) {
  const auto model = load_test_world();
  const auto images = render_frames(*model, small_frames(),
                                    {robot_at(*model, 0.0, 0.5, 0.5, 1.0), robot_at(*model, 0.0, 0.5, 0.5, 1.0)});
  ASSERT_EQ(images.size(), 2u);
  EXPECT_EQ(mean_difference(images[0], images[1]), 0.0);
}

// Along the office corridor, a turn into a room through its doorway, then a 1.5 m push.
std::vector<FrameState> office_drive(const mjModel& office) {
  std::vector<FrameState> frames;
  for (int i = 0; i < 150; ++i) {
    const double t = i / 30.0;
    double x = 3.0, y = 0.0, heading = -std::numbers::pi / 2;
    if (t < 2.5) {
      x = 1.2 * t;
      heading = 0.0;
    } else if (t < 3.5) {
      heading = -std::numbers::pi / 2 * (t - 2.5);  // turning in place at the doorway of room S2
    } else {
      y = -0.6 * (t - 3.5);
    }
    if (i >= 120) x += 1.5;
    frames.push_back(robot_at(office, t, x, y, heading));
  }
  return frames;
}

TEST(SceneRenderer, TheChaseCameraKeepsTheRobotNearTheCentreInTheOffice) {
  const auto office = testing::load_file(CERA_SOURCE_DIR "/models/mjcf/worlds/office.xml");
  RecorderOptions robot_only = small_frames();
  robot_only.geom_groups = 1u << 2;
  RecorderOptions nothing = small_frames();
  nothing.geom_groups = 0;
  const std::vector<FrameState> frames = office_drive(*office);
  const auto with_robot = render_frames(*office, robot_only, frames);
  const auto without = render_frames(*office, nothing, frames);
  ASSERT_EQ(with_robot.size(), frames.size());
  ASSERT_EQ(without.size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const Silhouette s = silhouette(with_robot[i], without[i]);
    EXPECT_GT(s.pixels, 150) << "frame " << i;
    EXPECT_LT(std::abs(s.centroid.x - 80.0), 32.0) << "frame " << i;
    EXPECT_LT(std::abs(s.centroid.y - 60.0), 24.0) << "frame " << i;
  }
}

TEST(SceneRenderer, TheRobotStaysInSightOnAnOfficeDrive) {
  const auto office = testing::load_file(CERA_SOURCE_DIR "/models/mjcf/worlds/office.xml");
  const std::vector<FrameState> frames = office_drive(*office);
  const auto images = render_frames(*office, small_frames(320, 240), frames);
  ASSERT_EQ(images.size(), frames.size());
  for (std::size_t i = 0; i < images.size(); ++i) {
    EXPECT_GT(testing::reddish_pixels(images[i]), 150) << "frame " << i;  // the chassis' red sides
  }
}

// Leaving out the floor quads no camera sees (RecorderOptions::cull_floor) changes no pixel: the
// office drive with sonar fans and a pressed bumper, with and without the top-down view.
TEST(SceneRenderer, CullingTheFloorChangesNoPixel) {
  const auto office = testing::load_file(CERA_SOURCE_DIR "/models/mjcf/worlds/office.xml");
  std::vector<FrameState> frames = office_drive(*office);
  const int adr = office->jnt_qposadr[mj_name2id(office.get(), mjOBJ_JOINT, "pioneer_root")];
  for (std::size_t i = 0; i < frames.size(); ++i) {
    FrameState& f = frames[i];
    const double x = f.qpos[adr], y = f.qpos[adr + 1];
    for (int k = 0; k < 8; ++k) {
      SonarCone cone;
      const double heading = 2.0 * std::atan2(f.qpos[adr + 6], f.qpos[adr + 3]) + (k - 3.5) * 0.4;
      cone.origin = {x, y, 0.2};
      cone.direction = {std::cos(heading), std::sin(heading), 0.0};
      cone.range = (k + static_cast<int>(i)) % 3 == 0 ? INFINITY : 0.5 + 0.3 * k;
      f.sonars.push_back(cone);
    }
    f.bumpers_pressed.assign(10, false);
    f.bumpers_pressed[i % 10] = true;
  }
  for (const bool topdown : {false, true}) {
    RecorderOptions culled = small_frames(320, 240);
    culled.show_topdown = topdown;
    RecorderOptions whole = culled;
    whole.cull_floor = false;
    const auto a = render_frames(*office, culled, frames);
    const auto b = render_frames(*office, whole, frames);
    ASSERT_EQ(a.size(), frames.size());
    ASSERT_EQ(b.size(), frames.size());
    for (std::size_t i = 0; i < frames.size(); ++i) {
      cv::Mat diff;
      cv::absdiff(a[i], b[i], diff);
      EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0) << "frame " << i << (topdown ? " with the top-down view" : "");
    }
  }
}

TEST(SceneRenderer, WallsBetweenTheCameraAndTheRobotTurnSeeThrough) {
  const auto model = load_test_world();
  // backed up against the west wall, facing east: the camera behind it is outside the wall
  const FrameState against_wall = robot_at(*model, 0.0, -3.5, 0.0, 0.0);
  const FrameState in_the_open = robot_at(*model, 0.0, 0.0, 0.0, 0.0);
  RecorderOptions see_through = small_frames(320, 240);
  RecorderOptions opaque = see_through;
  opaque.see_through_walls = false;
  const int open = testing::reddish_pixels(render_frames(*model, see_through, {in_the_open})[0]);
  const int hidden = testing::reddish_pixels(render_frames(*model, opaque, {against_wall})[0]);
  const int shown = testing::reddish_pixels(render_frames(*model, see_through, {against_wall})[0]);
  ASSERT_GT(open, 200);
  EXPECT_LT(hidden, open / 10);
  EXPECT_GT(shown, open / 3);
}

TEST(SceneRenderer, MocapObstaclesAppearWhereTheFramePutsThem) {
  const auto model = load_test_world();
  FrameState parked = robot_at(*model, 0.0, 0.0, 0.0, 0.0);
  FrameState placed = parked;
  placed.mocap_pos = {1.0, 0.0, 0.25};  // obstacle0, one metre ahead
  placed.mocap_quat = {1.0, 0.0, 0.0, 0.0};
  const auto images = render_frames(*model, small_frames(), {parked, placed});
  const auto green = [](int b, int g, int r) { return g > r + 50 && g > b + 30; };
  EXPECT_EQ(testing::count_pixels(images[0], green), 0);
  EXPECT_GT(testing::count_pixels(images[1], green), 100);
}

TEST(SceneRenderer, TheTopDownViewFillsTheBottomRightInset) {
  const auto model = load_test_world();
  const FrameState frame = robot_at(*model, 0.0, 0.0, 0.0, 0.0);
  RecorderOptions with_topdown = small_frames(320, 240);
  with_topdown.show_topdown = true;
  const cv::Mat plain = render_frames(*model, small_frames(320, 240), {frame})[0];
  const cv::Mat topdown = render_frames(*model, with_topdown, {frame})[0];
  const cv::Rect inset(320 - 96 - 3, 240 - 72 - 3, 96, 72);  // 30% of the width, 30% of the height
  EXPECT_GT(mean_difference(plain(inset), topdown(inset)), 10.0);
  const cv::Rect elsewhere(0, 0, 200, 240);
  EXPECT_EQ(mean_difference(plain(elsewhere), topdown(elsewhere)), 0.0);
  // seen from above, the arena's walls (light grey) frame the checkered floor
  const auto light = [](int b, int g, int r) { return b > 150 && g > 150 && r > 150; };
  EXPECT_GT(testing::count_pixels(topdown(inset), light), 100);
}

TEST(SceneRenderer, TheCameraLooksWhereTheRobotHeads) {
  const auto model = load_test_world();
  // the blue pillar stands at (1.5, 1.5): ahead of a robot at the origin heading 45 degrees
  const auto images = render_frames(*model, small_frames(),
                                    {robot_at(*model, 0.0, 0.0, 0.0, std::numbers::pi / 4), robot_at(*model, 10.0, 0.0, 0.0, -3 * std::numbers::pi / 4)});
  const auto blue = [](int b, int g, int r) { return b > r + 60 && b > g + 30; };
  EXPECT_GT(testing::count_pixels(images[0], blue), 100);
  EXPECT_EQ(testing::count_pixels(images[1], blue), 0);
}

}  // namespace
}  // namespace render
