#include "encode_thread.hpp"

#include <chrono>
#include <exception>
#include <optional>
#include <utility>

#include "render/recorder.hpp"
#include "stopwatch.hpp"

namespace render::detail {

EncodeThread::EncodeThread(std::unique_ptr<VideoFile> file, std::size_t depth, Encoded encoded)
    : file_(std::move(file)), depth_(depth < 1 ? 1 : depth), encoded_(std::move(encoded)) {
  thread_ = std::thread([this] { run(); });
}

EncodeThread::~EncodeThread() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void EncodeThread::throw_if_failed() const {
  if (!failure_.empty()) throw RenderError(failure_);
}

void EncodeThread::write(const cv::Mat& bgr) {
  std::unique_lock lock(mutex_);
  throw_if_failed();
  room_.wait(lock, [this] { return queue_.size() < depth_ || !failure_.empty() || done_; });
  throw_if_failed();
  if (done_) throw RenderError("render: the encoder has stopped");
  cv::Mat copy;
  if (!spare_.empty()) {
    copy = std::move(spare_.back());
    spare_.pop_back();
  }
  lock.unlock();
  bgr.copyTo(copy);  // reuses the spare buffer when it has the size
  lock.lock();
  queue_.push_back(std::move(copy));
  work_.notify_one();
}

void EncodeThread::finish() {
  {
    std::lock_guard lock(mutex_);
    finishing_ = true;
  }
  work_.notify_all();
  thread_.join();
  std::lock_guard lock(mutex_);
  throw_if_failed();
}

void EncodeThread::run() {
  std::size_t frame = 0;
  try {
    for (;;) {
      cv::Mat image;
      {
        std::unique_lock lock(mutex_);
        work_.wait(lock, [this] { return stopping_ || finishing_ || !queue_.empty(); });
        if (stopping_) break;
        if (queue_.empty()) {  // finishing, and nothing left
          lock.unlock();
          file_->finish();
          break;
        }
        image = std::move(queue_.front());
        queue_.pop_front();
      }
      const auto start = std::chrono::steady_clock::now();
      file_->write(image);
      const double ms = ms_since(start);
      if (encoded_) encoded_(frame, ms);
      ++frame;
      std::lock_guard lock(mutex_);
      spare_.push_back(std::move(image));
      room_.notify_one();
    }
  } catch (const std::exception& e) {
    std::lock_guard lock(mutex_);
    failure_ = std::string(e.what()).rfind("render", 0) == 0 ? e.what() : std::string("render: ") + e.what();
    queue_.clear();
  }
  std::lock_guard lock(mutex_);
  done_ = true;
  room_.notify_all();
}

}  // namespace render::detail
