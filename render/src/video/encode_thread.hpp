#pragma once
// The encoder stage of the render pipeline: composed frames are copied into a few recycled
// buffers and encoded on a thread of their own, so that x264 works on one frame while the
// render thread draws the next (on two cores the render thread was the episode's critical
// path, and encoding was a fifth of its time).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "video_file.hpp"

namespace render::detail {

class EncodeThread {
 public:
  // Called on the encoder thread after each frame: its number (from 0) and encoding time.
  using Encoded = std::function<void(std::size_t frame, double ms)>;

  // Takes the open file; at most `depth` (>= 1) frames wait for the encoder.
  EncodeThread(std::unique_ptr<VideoFile> file, std::size_t depth, Encoded encoded);
  // Stops without finishing: the file keeps its temporary name.
  ~EncodeThread();
  EncodeThread(const EncodeThread&) = delete;
  EncodeThread& operator=(const EncodeThread&) = delete;

  // Copies the frame and queues it, waiting while `depth` frames wait. Throws RenderError if
  // an earlier frame failed to encode.
  void write(const cv::Mat& bgr);
  // Encodes every queued frame and finishes the file (VideoFile::finish); throws RenderError
  // on the first failure of either.
  void finish();

 private:
  void run();                     // thread body
  void throw_if_failed() const;   // with mutex_ held

  std::unique_ptr<VideoFile> file_;
  std::size_t depth_;
  Encoded encoded_;
  mutable std::mutex mutex_;
  std::condition_variable work_;  // to the encoder: a frame, or the end
  std::condition_variable room_;  // to the writer: a free slot
  std::deque<cv::Mat> queue_;     // to encode, oldest first
  std::vector<cv::Mat> spare_;    // encoded buffers, reused
  bool finishing_ = false;        // finish(): encode the rest, then finish the file
  bool stopping_ = false;         // destructor: stop now
  bool done_ = false;             // the encoder thread has left its loop
  std::string failure_;
  std::thread thread_;
};

}  // namespace render::detail
