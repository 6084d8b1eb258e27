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

// Runs `make`, a render thread's set-up; a failure goes to `ready` as a RenderError.
template <class Make>
bool set_up(std::promise<void>& ready, Make&& make) {
  try {
    make();
    return true;
  } catch (const RenderError&) {
    ready.set_exception(std::current_exception());
  } catch (const std::exception& e) {
    ready.set_exception(std::make_exception_ptr(RenderError(std::string("render: ") + e.what())));
  }
  return false;
}

}  // namespace

VideoRecorder::VideoRecorder(const mjModel& model, const RecorderOptions& options, ModelBindings bindings)
    : options_(options), layout_(frame_layout(options_.width, options_.height)), chase_(options_.camera) {
  ensure_mujoco_handlers();
  std::vector<ModelPtr> copies;
  for (int i = 0; i < std::max(1, options_.render_threads); ++i) {
    ModelPtr copy(mj_copyModel(nullptr, &model));
    if (!copy) throw RenderError("render: mj_copyModel failed");
    copies.push_back(std::move(copy));
  }

  // the promise belongs to the thread, so it outlives its own set_value()
  std::promise<void> ready;
  std::future<void> started = ready.get_future();
  thread_ = std::thread([this, ready = std::move(ready), models = std::move(copies),
                         bindings = std::move(bindings)]() mutable {
    run(std::move(models), std::move(bindings), ready);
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
  turn_.notify_all();
  thread_.join();
}

void VideoRecorder::run(std::vector<ModelPtr> models, ModelBindings bindings, std::promise<void>& ready) {
  std::optional<SceneRenderer> renderer;
  std::optional<EncodeThread> encoder;
  const bool made = set_up(ready, [&] {
    renderer.emplace(std::move(models.front()), bindings, options_);
    if (!options_.video_path.empty()) {
      encoder.emplace(std::make_unique<VideoFile>(options_.video_path, options_.width, options_.height, options_.fps),
                      kEncoderDepth, [this](std::size_t frame, double ms) {
                        std::lock_guard lock(mutex_);
                        if (frame < times_.size()) times_[frame].encode_ms = ms;
                      });
    }
  });
  if (!made) return;
  EncodeThread* const sink = encoder ? &*encoder : nullptr;
  std::vector<std::thread> helpers;
  std::vector<std::future<void>> helpers_started;
  for (std::size_t i = 1; i < models.size(); ++i) {
    std::promise<void> started;
    helpers_started.push_back(started.get_future());
    helpers.emplace_back([this, started = std::move(started), model = std::move(models[i]), bindings, sink]() mutable {
      help(std::move(model), std::move(bindings), sink, started);
    });
  }
  std::exception_ptr setup_error;
  for (std::future<void>& started : helpers_started) {
    try {
      started.get();
    } catch (...) {
      if (!setup_error) setup_error = std::current_exception();
    }
  }
  const auto join_helpers = [&helpers] {
    for (std::thread& helper : helpers) helper.join();
  };
  if (setup_error) {
    {
      std::lock_guard lock(mutex_);
      abandon_ = true;
    }
    frame_ready_.notify_all();
    turn_.notify_all();
    join_helpers();
    ready.set_exception(setup_error);
    return;
  }
  ready.set_value();

  work(*renderer, sink);
  join_helpers();
  bool finish_file;
  {
    std::lock_guard lock(mutex_);
    finish_file = !abandon_ && failure_.empty();
  }
  try {
    if (encoder && finish_file) encoder->finish();
  } catch (const std::exception& e) {
    fail(e.what());
  }
  std::lock_guard lock(mutex_);
  stopped_ = true;
  room_.notify_all();
}

void VideoRecorder::help(ModelPtr model, ModelBindings bindings, EncodeThread* encoder, std::promise<void>& ready) {
  std::optional<SceneRenderer> renderer;
  if (!set_up(ready, [&] { renderer.emplace(std::move(model), std::move(bindings), options_); })) return;
  ready.set_value();
  work(*renderer, encoder);
}

void VideoRecorder::work(SceneRenderer& renderer, EncodeThread* encoder) {
  try {
    cv::Mat image(options_.height, options_.width, CV_8UC3);
    while (std::optional<Job> job = next_frame()) draw(renderer, encoder, *job, image);
  } catch (const Stopped&) {
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

std::optional<VideoRecorder::Job> VideoRecorder::next_frame() {
  std::unique_lock lock(mutex_);
  frame_ready_.wait(lock, [this] { return abandon_ || closing_ || !failure_.empty() || !queue_.empty(); });
  if (abandon_ || !failure_.empty() || queue_.empty()) return std::nullopt;
  Job job{taken_++, std::move(queue_.front())};
  queue_.pop_front();
  room_.notify_one();
  return job;
}

void VideoRecorder::wait_turn(const std::int64_t& turn, std::int64_t number) {
  std::unique_lock lock(mutex_);
  turn_.wait(lock, [&] { return turn == number || abandon_ || !failure_.empty(); });
  if (turn != number) throw Stopped{};
}

void VideoRecorder::draw(SceneRenderer& renderer, EncodeThread* encoder, const Job& job, cv::Mat& image) {
  const FrameState& frame = job.frame;
  const auto aim = [&](double x, double y, double z, double heading) {
    wait_turn(camera_turn_, job.number);
    CameraPose pose;
    {
      std::lock_guard lock(mutex_);
      pose = chase_.update(frame.sim_time, x, y, z, heading);
      ++camera_turn_;
    }
    turn_.notify_all();
    return pose;
  };
  const RenderTimes gl = renderer.render(frame, aim, image);
  const auto overlay_start = std::chrono::steady_clock::now();
  draw_overlays(image, frame, layout_, options_);
  const double overlay_ms = ms_since(overlay_start);

  wait_turn(emit_turn_, job.number);  // the frames before this one have gone on
  if (options_.on_frame) {
    options_.on_frame(FrameImage{image.cols, image.rows, frame.sim_time,
                                 std::span<const std::uint8_t>(image.data, image.total() * image.elemSize())});
  }
  {
    std::lock_guard lock(mutex_);
    times_.push_back({gl.render_ms, gl.readback_ms, overlay_ms, 0.0});  // the encoder fills in its time
  }
  if (encoder) encoder->write(image);
  {
    std::lock_guard lock(mutex_);
    ++emit_turn_;
  }
  turn_.notify_all();
}

void VideoRecorder::fail(const std::string& message) {
  std::lock_guard lock(mutex_);
  if (failure_.empty()) failure_ = message.rfind("render", 0) == 0 ? message : "render: " + message;
  queue_.clear();
  room_.notify_all();
  frame_ready_.notify_all();
  turn_.notify_all();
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
