#include "video_recorder.hpp"

#include <algorithm>
#include <chrono>
#include <exception>
#include <span>
#include <stdexcept>

#include "encode_thread.hpp"
#include "frame_overlay.hpp"
#include "scene_renderer.hpp"
#include "stopwatch.hpp"
#include "video_file.hpp"

namespace render::detail {
namespace {

// Composed frames waiting for the encoder thread: two keep it busy while the next one renders.
constexpr std::size_t kEncoderDepth = 2;

double stage_median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

VideoRecorder::VideoRecorder(const mjModel& model, const RecorderOptions& options, ModelBindings bindings)
    : options_(options), layout_(frame_layout(options_.width, options_.height)) {
  ensure_mujoco_handlers();
  ModelPtr copy(mj_copyModel(nullptr, &model));
  if (!copy) throw RenderError("render: mj_copyModel failed");

  // the promise belongs to the thread, so it outlives its own set_value()
  std::promise<void> ready;
  std::future<void> started = ready.get_future();
  thread_ = std::thread([this, ready = std::move(ready), model = std::move(copy),
                         bindings = std::move(bindings)]() mutable {
    run(std::move(model), std::move(bindings), ready);
  });
  try {
    started.get();
  } catch (...) {
    thread_.join();
    throw;
  }
}

VideoRecorder::~VideoRecorder() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    abandon_ = true;
  }
  frame_ready_.notify_all();
  thread_.join();
}

void VideoRecorder::run(ModelPtr model, ModelBindings bindings, std::promise<void>& ready) {
  std::optional<SceneRenderer> renderer;
  std::optional<EncodeThread> encoder;
  try {
    renderer.emplace(std::move(model), std::move(bindings), options_);
    if (!options_.video_path.empty()) {
      encoder.emplace(std::make_unique<VideoFile>(options_.video_path, options_.width, options_.height, options_.fps),
                      kEncoderDepth, [this](std::size_t frame, double ms) {
                        std::lock_guard lock(mutex_);
                        if (frame < times_.size()) times_[frame].encode_ms = ms;
                      });
    }
  } catch (const RenderError&) {
    ready.set_exception(std::current_exception());
    return;
  } catch (const std::exception& e) {
    ready.set_exception(std::make_exception_ptr(RenderError(std::string("render: ") + e.what())));
    return;
  }
  ready.set_value();

  try {
    cv::Mat image(options_.height, options_.width, CV_8UC3);
    while (std::optional<FrameState> frame = next_frame()) {
      draw(*renderer, encoder ? &*encoder : nullptr, *frame, image);
    }
    bool abandoned;
    {
      std::lock_guard lock(mutex_);
      abandoned = abandon_;
    }
    if (encoder && !abandoned) encoder->finish();
  } catch (const std::exception& e) {
    fail(e.what());
  }
  std::lock_guard lock(mutex_);
  stopped_ = true;
  room_.notify_all();
}

std::optional<FrameState> VideoRecorder::next_frame() {
  std::unique_lock lock(mutex_);
  frame_ready_.wait(lock, [this] { return abandon_ || closing_ || !queue_.empty(); });
  if (abandon_ || queue_.empty()) return std::nullopt;
  FrameState frame = std::move(queue_.front());
  queue_.pop_front();
  room_.notify_one();
  return frame;
}

void VideoRecorder::draw(SceneRenderer& renderer, EncodeThread* encoder, const FrameState& frame, cv::Mat& image) {
  const RenderTimes gl = renderer.render(frame, image);
  const auto overlay_start = std::chrono::steady_clock::now();
  draw_overlays(image, frame, layout_, options_);
  const double overlay_ms = ms_since(overlay_start);
  if (options_.on_frame) {
    options_.on_frame(FrameImage{image.cols, image.rows, frame.sim_time,
                                 std::span<const std::uint8_t>(image.data, image.total() * image.elemSize())});
  }
  {
    std::lock_guard lock(mutex_);
    times_.push_back({gl.render_ms, gl.readback_ms, overlay_ms, 0.0});  // the encoder fills in its time
  }
  if (encoder) encoder->write(image);
}

void VideoRecorder::fail(const std::string& message) {
  std::lock_guard lock(mutex_);
  if (failure_.empty()) failure_ = message.rfind("render", 0) == 0 ? message : "render: " + message;
  queue_.clear();
  room_.notify_all();
}

void VideoRecorder::throw_if_failed() const {
  if (!failure_.empty()) throw RenderError(failure_);
}

bool VideoRecorder::submit(FrameState frame) {
  std::unique_lock lock(mutex_);
  if (closed_ || closing_) throw std::logic_error("render: submit() after close()");
  throw_if_failed();
  ++submitted_;
  if (queue_.size() >= options_.queue_capacity) {
    if (options_.when_full == QueueFullPolicy::drop) {
      ++dropped_;
      return false;
    }
    room_.wait(lock, [this] { return queue_.size() < options_.queue_capacity || stopped_ || !failure_.empty(); });
    throw_if_failed();
  }
  queue_.push_back(std::move(frame));
  frame_ready_.notify_one();
  return true;
}

void VideoRecorder::close() {
  {
    std::lock_guard lock(mutex_);
    if (closed_) throw std::logic_error("render: close() called twice");
    closing_ = true;
  }
  frame_ready_.notify_all();
  thread_.join();
  std::lock_guard lock(mutex_);
  closed_ = true;
  throw_if_failed();
}

RecorderStats VideoRecorder::stats() const {
  std::vector<FrameTimes> times;
  RecorderStats stats;
  {
    std::lock_guard lock(mutex_);
    times = times_;
    stats.submitted = submitted_;
    stats.dropped = dropped_;
  }
  stats.rendered = static_cast<std::int64_t>(times.size());
  const auto column = [&times](double FrameTimes::*field) {
    std::vector<double> values;
    values.reserve(times.size());
    for (const FrameTimes& t : times) values.push_back(t.*field);
    return stage_median(std::move(values));
  };
  stats.median.render_ms = column(&FrameTimes::render_ms);
  stats.median.readback_ms = column(&FrameTimes::readback_ms);
  stats.median.overlay_ms = column(&FrameTimes::overlay_ms);
  stats.median.encode_ms = column(&FrameTimes::encode_ms);
  std::vector<double> totals;
  for (const FrameTimes& t : times) totals.push_back(t.render_ms + t.readback_ms + t.overlay_ms + t.encode_ms);
  stats.median.total_ms = stage_median(std::move(totals));
  return stats;
}

}  // namespace render::detail
