// The H.264 MP4: it opens, has every frame at the right size and codec, and carries its real
// name only once complete.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "render/recorder.hpp"
#include "expect_error.hpp"
#include "temp_dir.hpp"
#include "test_world.hpp"

namespace render {
namespace {

using testing::load_test_world;
using testing::robot_at;
using testing::small_frames;
using testing::TempDir;

std::string run(const std::string& command) {
  std::string output;
  if (FILE* pipe = ::popen(command.c_str(), "r")) {
    char buffer[256];
    while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
    ::pclose(pipe);
  }
  return output;
}

void record(const mjModel& model, Recorder& recorder, int frames) {
  for (int i = 0; i < frames; ++i) recorder.submit(robot_at(model, i / 30.0, 0.02 * i, 0.0, 0.01 * i));
}

TEST(VideoFile, IsAnH264Mp4WithEveryFrame) {
  const auto model = load_test_world();
  TempDir dir;
  RecorderOptions options = small_frames(160, 120);
  options.video_path = dir / "video.mp4";
  Recorder recorder(*model, options);
  record(*model, recorder, 45);
  EXPECT_EQ(recorder.close().rendered, 45);

  cv::VideoCapture capture(options.video_path.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_WIDTH), 160);
  EXPECT_EQ(capture.get(cv::CAP_PROP_FRAME_HEIGHT), 120);
  EXPECT_NEAR(capture.get(cv::CAP_PROP_FPS), 30.0, 1e-6);
  const int fourcc = static_cast<int>(capture.get(cv::CAP_PROP_FOURCC));
  const std::string tag{char(fourcc & 0xff), char((fourcc >> 8) & 0xff), char((fourcc >> 16) & 0xff),
                        char((fourcc >> 24) & 0xff)};
  EXPECT_TRUE(tag == "avc1" || tag == "h264") << tag;
  int decoded = 0;
  for (cv::Mat frame; capture.read(frame);) ++decoded;
  EXPECT_EQ(decoded, 45);

  // and as ffprobe (what a browser-bound pipeline would check) sees it
  const std::string probe = run("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                                "stream=codec_name,codec_tag_string,nb_read_frames -of default=nw=1 '" +
                                options.video_path.string() + "'");
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("codec_tag_string=avc1"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=45"), std::string::npos) << probe;
}

TEST(VideoFile, CarriesItsNameOnlyOnceClosed) {
  const auto model = load_test_world();
  TempDir dir;
  RecorderOptions options = small_frames(64, 48);
  options.video_path = dir / "video.mp4";
  Recorder recorder(*model, options);
  EXPECT_EQ(recorder.partial_path(), dir / "video.mp4.partial.mp4");
  EXPECT_EQ(partial_video_path(options.video_path), recorder.partial_path());
  record(*model, recorder, 10);
  EXPECT_TRUE(std::filesystem::exists(recorder.partial_path()));
  EXPECT_FALSE(std::filesystem::exists(options.video_path));
  recorder.close();
  EXPECT_TRUE(std::filesystem::exists(options.video_path));
  EXPECT_FALSE(std::filesystem::exists(recorder.partial_path()));
  EXPECT_GT(std::filesystem::file_size(options.video_path), 0u);
}

TEST(VideoFile, AnAbandonedVideoKeepsItsTemporaryName) {
  const auto model = load_test_world();
  TempDir dir;
  RecorderOptions options = small_frames(64, 48);
  options.video_path = dir / "video.mp4";
  {
    Recorder recorder(*model, options);
    record(*model, recorder, 10);
  }  // destroyed without close(): an aborted episode
  EXPECT_FALSE(std::filesystem::exists(options.video_path));
  EXPECT_TRUE(std::filesystem::exists(partial_video_path(options.video_path)));
}

TEST(VideoFile, ReplacesAnOlderVideoOfTheSameName) {
  const auto model = load_test_world();
  TempDir dir;
  RecorderOptions options = small_frames(64, 48);
  options.video_path = dir / "video.mp4";
  for (int frames : {5, 12}) {
    Recorder recorder(*model, options);
    record(*model, recorder, frames);
    recorder.close();
  }
  cv::VideoCapture capture(options.video_path.string(), cv::CAP_FFMPEG);
  int decoded = 0;
  for (cv::Mat frame; capture.read(frame);) ++decoded;
  EXPECT_EQ(decoded, 12);
}

TEST(VideoFile, AnUnopenableWriterIsARenderError) {
  const auto model = load_test_world();
  TempDir dir;
  std::filesystem::create_directory(dir / "video.mp4.partial.mp4");  // a folder where the file must go
  RecorderOptions options = small_frames(64, 48);
  options.video_path = dir / "video.mp4";
  testing::expect_error<RenderError>([&] { Recorder recorder(*model, options); }, "cannot open an H.264");
}

// What the file shows is what was composed: each decoded frame against the frame handed to the
// encoder (the on_frame image), the checkered floor, walls and robot at 320x240.
TEST(VideoFile, ShowsTheComposedFramesAtHighFidelity) {
  const auto model = load_test_world();
  TempDir dir;
  RecorderOptions options = small_frames(320, 240);
  options.video_path = dir / "video.mp4";
  std::vector<cv::Mat> composed;
  options.on_frame = [&](const FrameImage& f) {
    composed.push_back(cv::Mat(f.height, f.width, CV_8UC3, const_cast<std::uint8_t*>(f.bgr.data())).clone());
  };
  Recorder recorder(*model, options);
  record(*model, recorder, 30);
  recorder.close();
  cv::VideoCapture capture(options.video_path.string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  std::size_t i = 0;
  for (cv::Mat frame; capture.read(frame); ++i) {
    ASSERT_LT(i, composed.size());
    EXPECT_GT(cv::PSNR(frame, composed[i]), 32.0) << "frame " << i;
  }
  EXPECT_EQ(i, composed.size());
}

// The index (moov atom) comes before the frames (mdat): a browser can start playing at once.
TEST(VideoFile, PutsTheIndexFirst) {
  const auto model = load_test_world();
  TempDir dir;
  RecorderOptions options = small_frames(64, 48);
  options.video_path = dir / "video.mp4";
  Recorder recorder(*model, options);
  record(*model, recorder, 10);
  recorder.close();
  std::ifstream in(options.video_path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t moov = bytes.find("moov"), mdat = bytes.find("mdat");
  ASSERT_NE(moov, std::string::npos);
  ASSERT_NE(mdat, std::string::npos);
  EXPECT_LT(moov, mdat);
}

}  // namespace
}  // namespace render
