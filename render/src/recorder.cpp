// render::Recorder as its users see it: checks the options, the model's names and every frame on
// the caller's thread, and forwards to the video module's backend (recorder_backend.hpp), which
// is loaded on the first Recorder of the process.
#include "render/recorder.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

#include "frame_validation.hpp"
#include "model_bindings.hpp"
#include "recorder_backend.hpp"
#include "video_module.hpp"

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

}  // namespace

class Recorder::Impl {
 public:
  Impl(const mjModel& model, RecorderOptions options) : options_(std::move(options)) {
    validate_options(options_);
    const detail::ModelBindings bindings = detail::bind_model(model, options_);
    shape_ = {model.nq, model.nmocap, bindings.bumper_sites.size()};
    const detail::RecorderFactory make_backend = detail::video_recorder_factory();
    backend_.reset(make_backend(model, options_, bindings));
  }

  const RecorderOptions options_;  // declared before backend_, which refers to it
  detail::ModelShape shape_;
  std::unique_ptr<detail::RecorderBackend> backend_;
};

Recorder::Recorder(const mjModel& model, RecorderOptions options)
    : impl_(std::make_unique<Impl>(model, std::move(options))) {}

Recorder::~Recorder() = default;

bool Recorder::submit(FrameState frame) {
  detail::validate_frame(frame, impl_->shape_);
  return impl_->backend_->submit(std::move(frame));
}

RecorderStats Recorder::close() {
  impl_->backend_->close();
  return impl_->backend_->stats();
}

RecorderStats Recorder::stats() const { return impl_->backend_->stats(); }

const RecorderOptions& Recorder::options() const { return impl_->options_; }

std::filesystem::path Recorder::partial_path() const {
  return impl_->options_.video_path.empty() ? std::filesystem::path() : partial_video_path(impl_->options_.video_path);
}

std::filesystem::path partial_video_path(const std::filesystem::path& video_path) {
  std::filesystem::path partial = video_path;
  partial += ".partial.mp4";  // the container is chosen by the extension, so it stays .mp4
  return partial;
}

}  // namespace render
