// The video module's one export (recorder_backend.hpp): Recorder finds it with dlsym().
#include "recorder_backend.hpp"
#include "video_recorder.hpp"

extern "C" render::detail::RecorderBackend* cera_render_video_recorder_v1(
    const mjModel& model, const render::RecorderOptions& options, const render::detail::ModelBindings& bindings) {
  return new render::detail::VideoRecorder(model, options, bindings);
}
