// The encoder thread (label threaded: run under TSan): frames reach the file in order, at most
// `depth` wait for the encoder, and a frame that fails to encode comes back as a RenderError
// from the next write() or finish(), the video keeping its temporary name.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "encode_thread.hpp"
#include "expect_error.hpp"
#include "render/recorder.hpp"
#include "temp_dir.hpp"
#include "video_file.hpp"

namespace render::detail {
namespace {

using render::testing::TempDir;

constexpr int kWidth = 64, kHeight = 48;

cv::Mat grey(int level, int width = kWidth, int height = kHeight) {
  return cv::Mat(height, width, CV_8UC3, cv::Scalar(level, level, level));
}

std::unique_ptr<VideoFile> open_file(const std::filesystem::path& path) {
  return std::make_unique<VideoFile>(path, kWidth, kHeight, 30.0);
}

TEST(EncodeThread, EncodesEveryFrameInTheOrderWritten) {
  TempDir dir;
  std::vector<std::size_t> encoded;  // written by the encoder thread, read after finish()
  EncodeThread encoder(open_file(dir / "video.mp4"), 2, [&](std::size_t frame, double ms) {
    EXPECT_GE(ms, 0.0);
    encoded.push_back(frame);
  });
  constexpr int kFrames = 12;
  for (int i = 0; i < kFrames; ++i) encoder.write(grey(20 * i));  // 0, 20, ..., 220
  encoder.finish();
  ASSERT_EQ(encoded.size(), static_cast<std::size_t>(kFrames));
  for (std::size_t i = 0; i < encoded.size(); ++i) EXPECT_EQ(encoded[i], i);

  cv::VideoCapture capture((dir / "video.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  int i = 0;
  for (cv::Mat frame; capture.read(frame); ++i) {
    ASSERT_LT(i, kFrames);
    EXPECT_NEAR(cv::mean(frame)[0], 20.0 * i, 7.0) << "frame " << i;
  }
  EXPECT_EQ(i, kFrames);
  EXPECT_FALSE(std::filesystem::exists(dir / "video.mp4.partial.mp4"));
}

TEST(EncodeThread, AtMostDepthFramesWaitForTheEncoder) {
  TempDir dir;
  constexpr std::size_t kDepth = 2;
  std::atomic<std::size_t> written{0};
  long most_waiting = 0;  // the encoder thread's: frames written and not yet encoded
  EncodeThread encoder(open_file(dir / "video.mp4"), kDepth, [&](std::size_t frame, double) {
    most_waiting = std::max(most_waiting, static_cast<long>(written.load()) - static_cast<long>(frame + 1));
    std::this_thread::sleep_for(std::chrono::milliseconds(3));  // a slow encoder: the writer runs ahead
  });
  for (int i = 0; i < 20; ++i) {
    encoder.write(grey(100));
    ++written;
  }
  encoder.finish();
  EXPECT_LE(most_waiting, static_cast<long>(kDepth));
  EXPECT_GE(most_waiting, 1);  // the writer did run ahead
}

TEST(EncodeThread, AFrameThatFailsToEncodeReachesTheNextWriteOrFinish) {
  TempDir dir;
  EncodeThread encoder(open_file(dir / "video.mp4"), 2, nullptr);
  encoder.write(grey(50));
  encoder.write(grey(50, 32, 32));  // not the file's size: fails on the encoder thread
  render::testing::expect_error<RenderError>(
      [&] {
        for (int i = 0; i < 100; ++i) encoder.write(grey(50));  // one of these sees the failure,
        encoder.finish();                                       // or else finish() does
      },
      "a 32x32 frame");
  EXPECT_FALSE(std::filesystem::exists(dir / "video.mp4"));
  EXPECT_TRUE(std::filesystem::exists(dir / "video.mp4.partial.mp4"));
}

TEST(EncodeThread, StoppedWithoutFinishingKeepsTheTemporaryName) {
  TempDir dir;
  {
    EncodeThread encoder(open_file(dir / "video.mp4"), 2, nullptr);
    for (int i = 0; i < 5; ++i) encoder.write(grey(20));
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "video.mp4"));
  EXPECT_TRUE(std::filesystem::exists(dir / "video.mp4.partial.mp4"));
}

}  // namespace
}  // namespace render::detail
