// The OpenCV pass: the text block top left and the robot's map inset top right.
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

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

constexpr int kWidth = 320, kHeight = 240;
const cv::Rect kTopLeft(0, 0, 120, 60);
const cv::Rect kTopRight(kWidth - 96 - 3, 3, 96, 91);  // the map inset: 30% of the width, 38% of the height
const cv::Rect kBottom(0, 150, 200, 90);                // neither overlay reaches here

FrameState annotated(const mjModel& model) {
  FrameState frame = robot_at(model, 12.5, 0.0, 0.0, 0.0);
  frame.text.cognitive_model = "curiosity";
  frame.text.behavior = "explore";
  frame.text.winning_percepts = {"novelty", "wall"};
  frame.text.emotion = "curious";
  frame.coverage = 0.42;
  return frame;
}

MapOverlay corridor_map() {
  MapOverlay map;
  map.grid.width = 40;
  map.grid.height = 30;
  map.grid.resolution = 0.1;
  map.grid.origin = {-2.0, -1.5};
  map.grid.cells.assign(40 * 30, -1);
  for (int row = 12; row < 18; ++row) {
    for (int col = 0; col < 40; ++col) map.grid.cells[row * 40 + col] = (row == 12 || row == 17) ? 100 : 0;
  }
  for (double x = -1.8; x <= 1.8; x += 0.1) map.path.push_back({x, 0.0});
  map.robot = Pose2{1.8, 0.0, 0.0};
  return map;
}

RecorderOptions overlays(bool text, bool map) {
  RecorderOptions options = small_frames(kWidth, kHeight);
  options.show_text = text;
  options.show_map_inset = map;
  return options;
}

TEST(FrameOverlay, TextIsDrawnTopLeftAndNowhereElse) {
  const auto model = load_test_world();
  const FrameState frame = annotated(*model);
  const cv::Mat plain = render_frames(*model, overlays(false, false), {frame})[0];
  const cv::Mat text = render_frames(*model, overlays(true, false), {frame})[0];
  EXPECT_GT(mean_difference(plain(kTopLeft), text(kTopLeft)), 10.0);
  EXPECT_EQ(mean_difference(plain(kBottom), text(kBottom)), 0.0);
  EXPECT_EQ(mean_difference(plain(kTopRight), text(kTopRight)), 0.0);
  const auto white = [](int b, int g, int r) { return b > 200 && g > 200 && r > 200; };
  EXPECT_GT(testing::count_pixels(text(kTopLeft), white), 50);
}

TEST(FrameOverlay, LongLinesAreCutShortOfTheMapInset) {
  const auto model = load_test_world();
  FrameState frame = annotated(*model);
  for (int i = 0; i < 40; ++i) frame.text.winning_percepts.push_back("percept_" + std::to_string(i));
  frame.text.extra_lines.assign(30, std::string(300, 'W'));  // more lines than fit, too
  const cv::Mat plain = render_frames(*model, overlays(false, false), {frame})[0];
  const cv::Mat text = render_frames(*model, overlays(true, false), {frame})[0];
  EXPECT_GT(mean_difference(plain(kTopLeft), text(kTopLeft)), 10.0);
  EXPECT_EQ(mean_difference(plain(kTopRight), text(kTopRight)), 0.0);
  EXPECT_EQ(mean_difference(plain(kBottom), text(kBottom)), 0.0);  // at most half the height
}

TEST(FrameOverlay, TheTextFollowsTheFrame) {
  const auto model = load_test_world();
  FrameState a = annotated(*model), b = a;
  b.text.behavior = "evade";
  b.coverage = 0.9;
  const auto images = render_frames(*model, overlays(true, false), {a, b});
  EXPECT_GT(mean_difference(images[0](kTopLeft), images[1](kTopLeft)), 0.5);
}

TEST(FrameOverlay, TheMapInsetShowsTheRobotsMapAndPath) {
  const auto model = load_test_world();
  FrameState without_map = annotated(*model), with_map = without_map;
  with_map.map = corridor_map();
  const auto images = render_frames(*model, overlays(false, true), {without_map, with_map});
  EXPECT_EQ(mean_difference(images[0](kTopRight), render_frames(*model, overlays(false, false), {without_map})[0](kTopRight)),
            0.0) << "no grid, no inset";
  EXPECT_GT(mean_difference(images[0](kTopRight), images[1](kTopRight)), 20.0);
  EXPECT_EQ(mean_difference(images[0](kBottom), images[1](kBottom)), 0.0);
  const Rgb path = RecorderOptions{}.map_style.path;
  const auto path_coloured = [&](int b, int g, int r) {
    return std::abs(b - path.b) < 30 && std::abs(g - path.g) < 30 && std::abs(r - path.r) < 30;
  };
  EXPECT_GT(testing::count_pixels(images[1](kTopRight), path_coloured), 30);
  EXPECT_EQ(testing::count_pixels(images[0](kTopRight), path_coloured), 0);
}

}  // namespace
}  // namespace render
