#pragma once
// An H.264 MP4 (tag avc1, High profile, yuv420p: what browsers play) written with FFmpeg's
// libavformat and libx264 under a temporary name in the destination folder, renamed to its real
// name only when complete. The moov atom goes first (+faststart), so a page can play it while
// it loads.
#include <cstdint>
#include <filesystem>

#include <opencv2/core.hpp>

struct AVCodecContext;
struct AVFormatContext;
struct AVFrame;
struct AVPacket;
struct AVStream;
struct SwsContext;

namespace render::detail {

// x264's speed preset: "veryfast" costs about half the CPU time of its default ("medium") per
// 640x480 frame for a file of about the same size at the same quality setting (crf 23).
inline constexpr const char* kX264Preset = "veryfast";
inline constexpr const char* kX264Crf = "23";

class VideoFile {
 public:
  // Opens "<path>.partial.mp4"; throws RenderError when the writer cannot open.
  VideoFile(std::filesystem::path path, int width, int height, double fps);
  // Closes the file but keeps the temporary name: the video was not finished.
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  // One BGR frame of the size given at opening; throws RenderError if encoding fails.
  void write(const cv::Mat& bgr);
  // Flushes the encoder, closes the file and renames it; throws RenderError if any step fails.
  void finish();

 private:
  void send(const AVFrame* frame);  // encodes (nullptr: flushes) and writes what comes out
  void release();

  std::filesystem::path path_;
  std::filesystem::path partial_;
  int width_;
  int height_;
  AVFormatContext* format_ = nullptr;
  AVStream* stream_ = nullptr;
  AVCodecContext* codec_ = nullptr;
  AVFrame* frame_ = nullptr;
  AVPacket* packet_ = nullptr;
  SwsContext* convert_ = nullptr;
  std::int64_t next_pts_ = 0;
};

}  // namespace render::detail
