#pragma once
// The video module's recorder backend: a render thread that owns the OSMesa context, every GL
// call, its own copy of the model and its own mjData, fed FrameState copies through a bounded
// queue (render/recorder.hpp describes the behaviour its users see).
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <future>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "frame_layout.hpp"
#include "model_bindings.hpp"
#include "mujoco_handles.hpp"
#include "recorder_backend.hpp"

namespace render::detail {

class EncodeThread;
class SceneRenderer;

class VideoRecorder final : public RecorderBackend {
 public:
  // `options` (already validated) must outlive the recorder.
  VideoRecorder(const mjModel& model, const RecorderOptions& options, ModelBindings bindings);
  ~VideoRecorder() override;
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  bool submit(FrameState frame) override;
  void close() override;
  RecorderStats stats() const override;

 private:
  struct FrameTimes {
    double render_ms, readback_ms, overlay_ms, encode_ms;
  };

  void run(ModelPtr model, ModelBindings bindings, std::promise<void>& ready);  // thread body
  void draw(SceneRenderer& renderer, EncodeThread* encoder, const FrameState& frame, cv::Mat& image);
  std::optional<FrameState> next_frame();
  void fail(const std::string& message);
  void throw_if_failed() const;  // with mutex_ held

  const RecorderOptions& options_;
  FrameLayout layout_;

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

}  // namespace render::detail
