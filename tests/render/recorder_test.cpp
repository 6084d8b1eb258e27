// The Recorder's life cycle: start-up failures, bad input, the queue's two policies, statistics.
#include "render/recorder.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "expect_error.hpp"
#include "scoped_environment.hpp"
#include "temp_dir.hpp"
#include "test_world.hpp"

namespace render {
namespace {

using testing::load_test_world;
using testing::robot_at;
using testing::ScopedEnvironment;
using testing::small_frames;
using testing::start_failure;
using testing::TempDir;

TEST(Recorder, ForcedFailureIsAClearOneLineRenderError) {
  const auto model = load_test_world();
  TempDir dir;
  RecorderOptions options = small_frames();
  options.video_path = dir / "video.mp4";
  std::string message;
  {
    ScopedEnvironment fail("CERA_RENDER_FAIL", "1");
    message = start_failure(*model, options);
  }
  EXPECT_NE(message.find("OSMesa context creation failed"), std::string::npos) << message;
  EXPECT_NE(message.find("CERA_RENDER_FAIL=1"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // no video, finished or partial
}

TEST(Recorder, AnImpossibleBufferIsAClearRenderError) {
  const auto model = load_test_world();
  const std::string message = start_failure(*model, small_frames(20000, 64));  // past GL's 16384 limit
  EXPECT_EQ(message.rfind("render: ", 0), 0u) << message;
  EXPECT_NE(message.find("mjr_makeContext failed"), std::string::npos) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
}

TEST(Recorder, RendersAfterAFailedStartInTheSameProcess) {
  const auto model = load_test_world();
  EXPECT_FALSE(start_failure(*model, small_frames(20000, 64)).empty());
  {
    ScopedEnvironment fail("CERA_RENDER_FAIL", "1");
    EXPECT_FALSE(start_failure(*model, small_frames()).empty());
  }
  const std::vector<cv::Mat> images = testing::render_frames(*model, small_frames(), {robot_at(*model, 0, 0, 0, 0)});
  ASSERT_EQ(images.size(), 1u);
  cv::Scalar mean, stddev;
  cv::meanStdDev(images[0], mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0);
}

TEST(Recorder, RejectsBadOptions) {
  const auto model = load_test_world();
  TempDir dir;
  const auto rejects = [&](const RecorderOptions& options, const char* expected) {
    testing::expect_error([&] { Recorder recorder(*model, options); }, expected);
  };
  RecorderOptions options = small_frames();
  options.width = 161;
  rejects(options, "even");
  options = small_frames();
  options.fps = 0.0;
  rejects(options, "fps");
  options = small_frames();
  options.queue_capacity = 0;
  rejects(options, "queue_capacity");
  options = small_frames();
  options.video_path = dir / "video.avi";
  rejects(options, "must end in .mp4");
  options = small_frames();
  options.video_path = dir / "missing" / "video.mp4";
  rejects(options, "does not exist");
  options = small_frames();
  options.robot_body = "shakey";
  rejects(options, "no body named 'shakey'");
  options = small_frames();
  options.bumper_sites.push_back("bumper_top_0");
  rejects(options, "no bumper site named 'bumper_top_0'");
  options = small_frames();
  options.geom_groups = 1u << 6;
  rejects(options, "geom_groups");
}

TEST(Recorder, RejectsFramesThatDoNotFitTheModel) {
  const auto model = load_test_world();
  Recorder recorder(*model, small_frames());
  const auto rejects = [&](const FrameState& frame, const std::string& expected) {
    testing::expect_error([&] { recorder.submit(frame); }, "render frame at t = 1.500 s: " + expected);
  };
  const FrameState good = robot_at(*model, 1.5, 0, 0, 0);
  FrameState frame = good;
  frame.qpos.pop_back();
  rejects(frame, "qpos has 6 values, expected 7");
  frame = good;
  frame.qpos[2] = std::nan("");
  rejects(frame, "qpos[2] is not finite");
  frame = good;
  frame.mocap_pos = {1.0, 2.0};
  rejects(frame, "mocap_pos has 2 values, expected 3");
  frame = good;
  frame.bumpers_pressed.assign(11, true);
  rejects(frame, "11 bumper flags for 10 bumper sites");
  const auto with_sonar = [&](auto change) {
    FrameState f = good;
    f.sonars.emplace_back();
    change(f.sonars.back());
    return f;
  };
  rejects(with_sonar([](SonarCone& c) { c.direction = {0.0, 0.0, 0.0}; }), "sonar 0 has a zero direction");
  rejects(with_sonar([](SonarCone& c) { c.range = std::nan(""); }), "sonar 0 has range");
  rejects(with_sonar([](SonarCone& c) { c.half_angle = 2.0; }), "sonar 0 has half_angle 2.000");
  frame = good;
  frame.coverage = 1.5;
  rejects(frame, "coverage 1.500");
  frame = good;
  frame.map.grid.width = 3;
  frame.map.grid.height = 3;
  frame.map.grid.cells.assign(8, 0);
  rejects(frame, "map has 8 cells, expected width * height = 9");

  // a rejected frame leaves the recorder working
  EXPECT_TRUE(recorder.submit(good));
  EXPECT_EQ(recorder.close().rendered, 1);
}

TEST(Recorder, SubmitAfterCloseIsALogicError) {
  const auto model = load_test_world();
  Recorder recorder(*model, small_frames());
  recorder.close();
  EXPECT_THROW(recorder.submit(robot_at(*model, 0, 0, 0, 0)), std::logic_error);
  EXPECT_THROW(recorder.close(), std::logic_error);
}

TEST(Recorder, BlockPolicyRendersEveryFrameOfASlowRenderer) {
  const auto model = load_test_world();
  RecorderOptions options = small_frames(64, 48);
  options.queue_capacity = 1;
  options.when_full = QueueFullPolicy::block;
  options.on_frame = [](const FrameImage&) { std::this_thread::sleep_for(std::chrono::milliseconds(3)); };
  Recorder recorder(*model, std::move(options));
  for (int i = 0; i < 20; ++i) EXPECT_TRUE(recorder.submit(robot_at(*model, i / 30.0, 0.01 * i, 0, 0)));
  const RecorderStats stats = recorder.close();
  EXPECT_EQ(stats.submitted, 20);
  EXPECT_EQ(stats.dropped, 0);
  EXPECT_EQ(stats.rendered, 20);
}

TEST(Recorder, DropPolicyRefusesAndCountsFramesWhileTheQueueIsFull) {
  const auto model = load_test_world();
  std::promise<void> first_frame_entered;
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> taps{0};
  RecorderOptions options = small_frames(64, 48);
  options.queue_capacity = 1;
  options.when_full = QueueFullPolicy::drop;
  options.on_frame = [&](const FrameImage&) {
    if (taps++ == 0) {
      first_frame_entered.set_value();
      released.wait();  // hold the render thread on the first frame
    }
  };
  Recorder recorder(*model, std::move(options));
  EXPECT_TRUE(recorder.submit(robot_at(*model, 0.0, 0, 0, 0)));
  first_frame_entered.get_future().wait();
  EXPECT_TRUE(recorder.submit(robot_at(*model, 1 / 30.0, 0, 0, 0)));  // waits in the queue
  for (int i = 2; i < 10; ++i) EXPECT_FALSE(recorder.submit(robot_at(*model, i / 30.0, 0, 0, 0)));
  release.set_value();
  const RecorderStats stats = recorder.close();
  EXPECT_EQ(stats.submitted, 10);
  EXPECT_EQ(stats.dropped, 8);
  EXPECT_EQ(stats.rendered, 2);
}

TEST(Recorder, ReportsStageMedians) {
  const auto model = load_test_world();
  TempDir dir;
  RecorderOptions options = small_frames();
  options.video_path = dir / "video.mp4";
  options.show_text = true;
  Recorder recorder(*model, std::move(options));
  for (int i = 0; i < 5; ++i) recorder.submit(robot_at(*model, i / 30.0, 0.02 * i, 0, 0));
  const RecorderStats stats = recorder.close();
  EXPECT_EQ(stats.rendered, 5);
  EXPECT_GT(stats.median.render_ms, 0.0);
  EXPECT_GT(stats.median.readback_ms, 0.0);
  EXPECT_GT(stats.median.overlay_ms, 0.0);
  EXPECT_GT(stats.median.encode_ms, 0.0);
  EXPECT_GE(stats.median.total_ms, stats.median.render_ms);
}

TEST(Recorder, TwoRecordersRenderAtTheSameTime) {
  const auto model = load_test_world();
  std::vector<cv::Mat> a, b;
  std::thread other([&] { a = testing::render_frames(*model, small_frames(), {robot_at(*model, 0, 0, 0, 0)}); });
  b = testing::render_frames(*model, small_frames(), {robot_at(*model, 0, 1, 1, 1)});
  other.join();
  ASSERT_EQ(a.size(), 1u);
  ASSERT_EQ(b.size(), 1u);
  EXPECT_GT(testing::mean_difference(a[0], b[0]), 5.0);
}

}  // namespace
}  // namespace render
