#pragma once
// What render::Recorder forwards to: the recorder backend of the video module (a MODULE library
// that Recorder loads with dlopen() on first use, see video_module.hpp). Everything that needs
// OSMesa or OpenCV's videoio lives behind this interface, so a process that never records
// never loads those libraries. Core and module are built from the same sources in the same tree;
// kRecorderFactorySymbol carries a version, to be raised whenever anything here (or a type it
// passes: RecorderOptions, FrameState, RecorderStats, ModelBindings) changes shape.
#include <mujoco/mjmodel.h>

#include "model_bindings.hpp"
#include "render/frame_state.hpp"
#include "render/recorder.hpp"

namespace render::detail {

// One recording: a render thread with its GL context and video file. Recorder has checked the
// options and every frame before they get here.
class RecorderBackend {
 public:
  virtual ~RecorderBackend() = default;  // without close(): stop at once, keep the partial file
  virtual bool submit(FrameState frame) = 0;
  virtual void close() = 0;
  virtual RecorderStats stats() const = 0;
};

}  // namespace render::detail

// The module's one export. Copies `model`, starts the render thread and returns once its GL
// context and video file are ready; `options` must outlive the backend. Throws RenderError when
// rendering cannot start. The caller owns the result.
extern "C" [[gnu::visibility("default")]] render::detail::RecorderBackend* cera_render_video_recorder_v1(
    const mjModel& model, const render::RecorderOptions& options, const render::detail::ModelBindings& bindings);

namespace render::detail {

using RecorderFactory = decltype(&cera_render_video_recorder_v1);
inline constexpr const char* kRecorderFactorySymbol = "cera_render_video_recorder_v1";

}  // namespace render::detail
