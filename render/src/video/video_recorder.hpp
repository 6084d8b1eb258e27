#pragma once
// The video module's recorder backend: render threads (RecorderOptions::render_threads), each
// owning an OSMesa context, its GL calls, its own copy of the model and its own mjData, fed
// FrameState copies through one bounded queue (render/recorder.hpp describes the behaviour its
// users see). Each thread takes the next frame, draws it and hands it on; two turns keep the
// frames in order where order matters: the chase camera steps through them one by one (its
// smoothing carries from frame to frame), and composed frames reach on_frame and the encoder in
// the order they were submitted.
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
#include "render/chase_camera.hpp"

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

  struct Job {
    std::int64_t number;  // from 0, in submission order
    FrameState frame;
  };
  struct Stopped {};  // a turn that will never come: another thread failed, or the recorder is abandoned

  // The first render thread: makes the encoder, starts the others, finishes the file.
  void run(std::vector<ModelPtr> models, ModelBindings bindings, std::promise<void>& ready);
  // Every other render thread.
  void help(ModelPtr model, ModelBindings bindings, EncodeThread* encoder, std::promise<void>& ready);
  void work(SceneRenderer& renderer, EncodeThread* encoder);  // draws frames until the queue ends
  void draw(SceneRenderer& renderer, EncodeThread* encoder, const Job& job, cv::Mat& image);
  void wait_turn(const std::int64_t& turn, std::int64_t number);  // throws Stopped
  std::optional<Job> next_frame();
  void fail(const std::string& message);
  void throw_if_failed() const;  // with mutex_ held

  const RecorderOptions& options_;
  FrameLayout layout_;

  mutable std::mutex mutex_;
  std::condition_variable frame_ready_;  // to the render threads
  std::condition_variable turn_;         // to a render thread waiting for its frame's turn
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
  ChaseCamera chase_;                    // stepped by camera_turn_
  std::int64_t taken_ = 0;               // frames taken from the queue
  std::int64_t camera_turn_ = 0;         // the frame whose camera is next
  std::int64_t emit_turn_ = 0;           // the frame that is next to reach on_frame and the encoder
  std::thread thread_;                   // the first render thread; it joins the others
};

}  // namespace render::detail
