#include "render/recorder.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <future>
#include <mutex>
#include <optional>
#include <thread>

#include "frame_layout.hpp"
#include "frame_overlay.hpp"
#include "frame_validation.hpp"
#include "mujoco_handles.hpp"
#include "scene_renderer.hpp"
#include "stopwatch.hpp"
#include "video_file.hpp"

namespace render {
namespace {

void validate_options(const RecorderOptions& o) {
  const auto bad = [](const std::string& problem) { throw std::invalid_argument("render options: " + problem); };
  if (o.width <= 0 || o.height <= 0 || o.width % 2 != 0 || o.height % 2 != 0) {
    bad("width and height must be even and > 0 (H.264), not " + std::to_string(o.width) + "x" +
        std::to_string(o.height));
  }
  if (!(o.fps > 0.0) || !std::isfinite(o.fps)) bad("fps must be finite and > 0");
  if (o.shadow_size < 0 || o.multisamples < 0) bad("shadow_size and multisamples must be >= 0");
  if (o.queue_capacity < 1) bad("queue_capacity must be >= 1");
  if (o.geom_groups >= (1u << mjNGROUP)) bad("geom_groups has bits beyond MuJoCo's 6 geom groups");
  if (!o.video_path.empty()) {
    if (o.video_path.extension() != ".mp4") {
      bad("video_path '" + o.video_path.string() + "' must end in .mp4");
    }
    const std::filesystem::path folder = o.video_path.parent_path();
    if (!folder.empty() && !std::filesystem::is_directory(folder)) {
      bad("the folder of video_path '" + o.video_path.string() + "' does not exist");
    }
  }
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

struct FrameTimes {
  double render_ms, readback_ms, overlay_ms, encode_ms;
};

}  // namespace

class Recorder::Impl {
 public:
  Impl(const mjModel& model, RecorderOptions options);
  ~Impl();

  bool submit(FrameState frame);
  void close();
  RecorderStats stats() const;

  const RecorderOptions options_;

 private:
  void run(detail::ModelPtr model, detail::ModelBindings bindings, std::promise<void>& ready);  // thread body
  void draw(detail::SceneRenderer& renderer, detail::VideoFile* video, const FrameState& frame, cv::Mat& image);
  std::optional<FrameState> next_frame();
  void fail(const std::string& message);
  void throw_if_failed() const;  // with mutex_ held

  detail::ModelShape shape_;
  detail::FrameLayout layout_;

  mutable std::mutex mutex_;
  std::condition_variable frame_ready_;  // to the render thread
  std::condition_variable room_;         // to a producer waiting on a full queue
  std::deque<FrameState> queue_;
  bool closing_ = false;   // close(): render what is queued, then finish
  bool abandon_ = false;   // destructor without close(): stop now
  bool closed_ = false;
  bool stopped_ = false;   // the render thread has left its loop
  std::string failure_;
  std::int64_t submitted_ = 0;
  std::int64_t dropped_ = 0;
  std::vector<FrameTimes> times_;
  std::thread thread_;
};

Recorder::Impl::Impl(const mjModel& model, RecorderOptions options)
    : options_(std::move(options)), layout_(detail::frame_layout(options_.width, options_.height)) {
  validate_options(options_);
  detail::ensure_mujoco_handlers();
  detail::ModelBindings bindings = detail::bind_model(model, options_);
  shape_ = {model.nq, model.nmocap, bindings.bumper_sites.size()};
  detail::ModelPtr copy(mj_copyModel(nullptr, &model));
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

Recorder::Impl::~Impl() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    abandon_ = true;
  }
  frame_ready_.notify_all();
  thread_.join();
}

void Recorder::Impl::run(detail::ModelPtr model, detail::ModelBindings bindings, std::promise<void>& ready) {
  std::optional<detail::SceneRenderer> renderer;
  std::optional<detail::VideoFile> video;
  try {
    renderer.emplace(std::move(model), std::move(bindings), options_);
    if (!options_.video_path.empty()) {
      video.emplace(options_.video_path, options_.width, options_.height, options_.fps);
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
      draw(*renderer, video ? &*video : nullptr, *frame, image);
    }
    bool abandoned;
    {
      std::lock_guard lock(mutex_);
      abandoned = abandon_;
    }
    if (video && !abandoned) video->finish();
  } catch (const std::exception& e) {
    fail(e.what());
  }
  std::lock_guard lock(mutex_);
  stopped_ = true;
  room_.notify_all();
}

std::optional<FrameState> Recorder::Impl::next_frame() {
  std::unique_lock lock(mutex_);
  frame_ready_.wait(lock, [this] { return abandon_ || closing_ || !queue_.empty(); });
  if (abandon_ || queue_.empty()) return std::nullopt;
  FrameState frame = std::move(queue_.front());
  queue_.pop_front();
  room_.notify_one();
  return frame;
}

void Recorder::Impl::draw(detail::SceneRenderer& renderer, detail::VideoFile* video, const FrameState& frame,
                          cv::Mat& image) {
  const detail::RenderTimes gl = renderer.render(frame, image);
  const auto overlay_start = std::chrono::steady_clock::now();
  detail::draw_overlays(image, frame, layout_, options_);
  const double overlay_ms = detail::ms_since(overlay_start);
  if (options_.on_frame) {
    options_.on_frame(FrameImage{image.cols, image.rows, frame.sim_time,
                                 std::span<const std::uint8_t>(image.data, image.total() * image.elemSize())});
  }
  const auto encode_start = std::chrono::steady_clock::now();
  if (video) video->write(image);
  const double encode_ms = video ? detail::ms_since(encode_start) : 0.0;
  std::lock_guard lock(mutex_);
  times_.push_back({gl.render_ms, gl.readback_ms, overlay_ms, encode_ms});
}

void Recorder::Impl::fail(const std::string& message) {
  std::lock_guard lock(mutex_);
  if (failure_.empty()) failure_ = message.rfind("render", 0) == 0 ? message : "render: " + message;
  queue_.clear();
  room_.notify_all();
}

void Recorder::Impl::throw_if_failed() const {
  if (!failure_.empty()) throw RenderError(failure_);
}

bool Recorder::Impl::submit(FrameState frame) {
  detail::validate_frame(frame, shape_);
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

void Recorder::Impl::close() {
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

RecorderStats Recorder::Impl::stats() const {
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
    return median(std::move(values));
  };
  stats.median.render_ms = column(&FrameTimes::render_ms);
  stats.median.readback_ms = column(&FrameTimes::readback_ms);
  stats.median.overlay_ms = column(&FrameTimes::overlay_ms);
  stats.median.encode_ms = column(&FrameTimes::encode_ms);
  std::vector<double> totals;
  for (const FrameTimes& t : times) totals.push_back(t.render_ms + t.readback_ms + t.overlay_ms + t.encode_ms);
  stats.median.total_ms = median(std::move(totals));
  return stats;
}

Recorder::Recorder(const mjModel& model, RecorderOptions options)
    : impl_(std::make_unique<Impl>(model, std::move(options))) {}

Recorder::~Recorder() = default;

bool Recorder::submit(FrameState frame) { return impl_->submit(std::move(frame)); }

RecorderStats Recorder::close() {
  impl_->close();
  return impl_->stats();
}

RecorderStats Recorder::stats() const { return impl_->stats(); }

const RecorderOptions& Recorder::options() const { return impl_->options_; }

std::filesystem::path Recorder::partial_path() const {
  return impl_->options_.video_path.empty() ? std::filesystem::path() : partial_video_path(impl_->options_.video_path);
}

}  // namespace render
