#include "video_file.hpp"

#include <system_error>

#include "mp4_boxes.hpp"
#include "render/recorder.hpp"

namespace render::detail {

VideoFile::VideoFile(std::filesystem::path path, int width, int height, double fps)
    : path_(std::move(path)), partial_(partial_video_path(path_)) {
  const bool opened = writer_.open(partial_.string(), cv::CAP_FFMPEG, cv::VideoWriter::fourcc('a', 'v', 'c', '1'),
                                   fps, cv::Size(width, height), true);
  if (!opened || !writer_.isOpened()) {
    throw RenderError("render: cannot open an H.264 (avc1) MP4 writer for '" + partial_.string() + "'");
  }
}

VideoFile::~VideoFile() { writer_.release(); }

void VideoFile::write(const cv::Mat& bgr) { writer_.write(bgr); }

void VideoFile::finish() {
  writer_.release();
  std::error_code error;
  if (std::filesystem::file_size(partial_, error) == 0 || error) {
    throw RenderError("render: the video writer left no data in '" + partial_.string() + "'");
  }
  // the writer reports no write error: a full disk shows only in the file
  if (const std::optional<std::string> problem = mp4_problem(partial_)) {
    throw RenderError("render: the video '" + partial_.string() + "' is incomplete: " + *problem);
  }
  std::filesystem::rename(partial_, path_, error);
  if (error) {
    throw RenderError("render: cannot rename '" + partial_.string() + "' to '" + path_.string() +
                      "': " + error.message());
  }
}

}  // namespace render::detail
