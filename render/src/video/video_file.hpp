#pragma once
// An H.264 MP4 (fourcc avc1, which browsers play) written through OpenCV's FFmpeg backend under
// a temporary name in the destination folder, renamed to its real name only when complete.
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

namespace render::detail {

class VideoFile {
 public:
  // Opens "<path>.partial.mp4"; throws RenderError when the writer cannot open.
  VideoFile(std::filesystem::path path, int width, int height, double fps);
  // Closes the writer but keeps the temporary name: the video was not finished.
  ~VideoFile();
  VideoFile(const VideoFile&) = delete;
  VideoFile& operator=(const VideoFile&) = delete;

  void write(const cv::Mat& bgr);
  // Closes the writer and renames the file; throws RenderError if either fails.
  void finish();

 private:
  std::filesystem::path path_;
  std::filesystem::path partial_;
  cv::VideoWriter writer_;
};

}  // namespace render::detail
