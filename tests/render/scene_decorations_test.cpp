// What the video adds to MuJoCo's scene: sonar fans (echo or not) and lit bumper panels.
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

constexpr double kPi = std::numbers::pi;

// The eight front sonars of a robot at the origin heading +x.
std::vector<SonarCone> front_ring(double range) {
  std::vector<SonarCone> cones;
  for (int i = 0; i < 8; ++i) {
    const double heading = (90.0 - i * 180.0 / 7.0) * kPi / 180.0;
    SonarCone cone;
    cone.origin = {0.2 * std::cos(heading), 0.15 * std::sin(heading), 0.2};
    cone.direction = {std::cos(heading), std::sin(heading), 0.0};
    cone.range = range;
    cone.max_range = 2.0;
    cones.push_back(cone);
  }
  return cones;
}

// Mean colour (b, g, r) of the pixels that differ between two frames.
cv::Scalar mean_colour_of_change(const cv::Mat& before, const cv::Mat& after) {
  cv::Mat diff, grey, mask;
  cv::absdiff(before, after, diff);
  cv::transform(diff, grey, cv::Matx13f(1.0f / 3, 1.0f / 3, 1.0f / 3));
  cv::threshold(grey, mask, 6, 255, cv::THRESH_BINARY);
  mask.convertTo(mask, CV_8U);
  return cv::mean(after, mask);
}

TEST(SceneDecorations, SonarConesChangeThePicture) {
  const auto model = load_test_world();
  const FrameState plain = robot_at(*model, 0.0, 0.0, 0.0, 0.0);
  FrameState sonar = plain;
  sonar.sonars = front_ring(INFINITY);
  const auto images = render_frames(*model, small_frames(), {plain, sonar});
  EXPECT_GT(mean_difference(images[0], images[1]), 2.0);
}

TEST(SceneDecorations, EchoAndSilentConesLookDifferent) {
  const auto model = load_test_world();
  const FrameState plain = robot_at(*model, 0.0, 0.0, 0.0, 0.0);
  FrameState echo = plain, silent = plain;
  echo.sonars = front_ring(1.2);
  silent.sonars = front_ring(INFINITY);
  const auto images = render_frames(*model, small_frames(), {plain, echo, silent});
  EXPECT_GT(mean_difference(images[1], images[2]), 2.0);
  const cv::Scalar warm = mean_colour_of_change(images[0], images[1]);
  const cv::Scalar cool = mean_colour_of_change(images[0], images[2]);
  EXPECT_GT(warm[2], warm[0] + 20.0) << "echo fans are orange";  // red over blue
  EXPECT_GT(cool[0], cool[2] + 20.0) << "silent fans are pale blue";
}

TEST(SceneDecorations, AnEchoShowsWhereItWas) {
  const auto model = load_test_world();
  FrameState near_echo = robot_at(*model, 0.0, 0.0, 0.0, 0.0), far_echo = near_echo;
  near_echo.sonars = front_ring(0.6);
  far_echo.sonars = front_ring(1.8);
  const auto images = render_frames(*model, small_frames(), {near_echo, far_echo});
  EXPECT_GT(mean_difference(images[0], images[1]), 1.0);
}

TEST(SceneDecorations, PressedBumperPanelsLightUp) {
  const auto model = load_test_world();
  const FrameState plain = robot_at(*model, 0.0, 0.0, 0.0, 0.0);
  FrameState rear = plain, front = plain;
  rear.bumpers_pressed = {false, false, false, false, false, true, true, true, true, true};
  front.bumpers_pressed = {false, false, true};  // the rest are not pressed
  RecorderOptions options = small_frames(320, 240);
  const auto images = render_frames(*model, options, {plain, rear, front});
  const auto yellow = [](int b, int g, int r) { return r > 180 && g > 150 && b < 90; };
  EXPECT_EQ(testing::count_pixels(images[0], yellow), 0);
  EXPECT_GT(testing::count_pixels(images[1], yellow), 150);  // facing the camera
  EXPECT_GT(testing::count_pixels(images[2], yellow), 20);   // hidden by the chassis, but its beacon shows
}

}  // namespace
}  // namespace render
