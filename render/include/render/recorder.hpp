#pragma once
// The episode video. A Recorder owns a render thread, which owns the OSMesa context, every GL
// call, its own copy of the model and its own mjData. Producers (physics, CERA) hand it
// FrameState copies through a bounded queue; rendering never touches their state.
//
//   render::Recorder recorder(*model, {.video_path = "results/ep1/video.mp4"});
//   render::FrameSchedule schedule(recorder.options().fps);
//   ... each physics step: if (schedule.due(t)) recorder.submit(make_frame(...));
//   render::RecorderStats stats = recorder.close();   // video.mp4 appears only now
//
// While recording, the video is written as "<video_path>.partial.mp4" in the same folder and
// renamed to video_path by close(). A Recorder destroyed without close() (an exception, an
// aborted episode) stops at once and leaves the partial file under its temporary name.
//
// Failures of the renderer (the video module cannot be loaded, no GL, OSMesa context creation
// fails, mjr_makeContext fails, the H.264 writer cannot open) throw render::RenderError with a
// one-line message, from the constructor or from a later submit()/close(). The first Recorder of
// a process loads the video module (render/README.md): the one the build made, or the file
// named by the environment variable CERA_RENDER_VIDEO_MODULE. For tests, the environment variable
// CERA_RENDER_FAIL=1, read once per Recorder when its render thread starts, makes the OSMesa
// context creation fail on purpose.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <mujoco/mjmodel.h>

#include "render/chase_camera.hpp"
#include "render/frame_state.hpp"
#include "render/map_style.hpp"

namespace render {

class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// What submit() does when the queue is full.
enum class QueueFullPolicy {
  block,  // wait for room: lockstep and fast modes (the frame count is exact)
  drop,   // refuse the frame and count it: realtime mode (physics is never held up)
};

// A composed frame as the video receives it: top row first, 3 bytes per pixel, BGR.
struct FrameImage {
  int width = 0;
  int height = 0;
  double sim_time = 0.0;
  std::span<const std::uint8_t> bgr;  // valid only during the callback
};

struct RecorderOptions {
  std::filesystem::path video_path;  // must end in ".mp4"; empty: render without a video file
  int width = 640;                   // even, > 0
  int height = 480;                  // even, > 0
  double fps = 30.0;                 // frames per simulated second (the video's frame rate)
  int shadow_size = 0;               // shadow map texture size; 0 turns shadows off
  int multisamples = 0;              // off-screen multisampling (0: none)
  bool reflections = false;          // floor reflections (a second scene pass)
  // Draw only the quads of an infinite floor that can be in view (the same pixels, a third less
  // CPU per office frame; render/src/video/floor_culling.hpp). false: MuJoCo's whole 200 x 200
  // grid, as before (for comparisons). Off anyway with shadows or reflections.
  bool cull_floor = true;
  std::size_t queue_capacity = 8;    // frames waiting for the render thread, >= 1
  QueueFullPolicy when_full = QueueFullPolicy::block;
  ChaseCameraOptions camera;
  unsigned geom_groups = 0b000111;   // bit g: draw geom group g (0 floor etc., 1 walls, 2 robot)
  bool see_through_walls = true;     // group-1 geoms between the camera and the robot turn translucent
  bool show_map_inset = true;        // the robot's map, top right
  bool show_topdown = false;         // a fixed ground-truth camera looking down, bottom right
  bool show_text = true;             // time, model, percepts, behavior, emotion, coverage
  MapStyle map_style;
  std::string robot_body = "pioneer";  // the chase camera follows this body
  // Bumper panels by site name; FrameState::bumpers_pressed[i] lights bumper_sites[i].
  std::vector<std::string> bumper_sites = {
      "bumper_front_0", "bumper_front_1", "bumper_front_2", "bumper_front_3", "bumper_front_4",
      "bumper_rear_0",  "bumper_rear_1",  "bumper_rear_2",  "bumper_rear_3",  "bumper_rear_4"};
  // Called on the render thread with every composed frame (tests, previews). Keep it short:
  // it holds up rendering.
  std::function<void(const FrameImage&)> on_frame;
};

// Per-frame cost on the render thread, medians over the frames rendered so far.
struct StageMedians {
  double render_ms = 0.0;    // state copy, kinematics, scene update, decorations, mjr_render
  double readback_ms = 0.0;  // mjr_readPixels, flip and RGB -> BGR
  double overlay_ms = 0.0;   // map inset and text (OpenCV)
  double encode_ms = 0.0;    // colour conversion and x264, on the encoder thread (0 without a video file)
  double total_ms = 0.0;     // median of the per-frame sums
};

struct RecorderStats {
  std::int64_t submitted = 0;  // frames given to submit()
  std::int64_t dropped = 0;    // refused by a full queue (drop policy only)
  std::int64_t rendered = 0;   // frames composed (and written, with a video file)
  StageMedians median;
};

class Recorder {
 public:
  // Copies `model`, starts the render thread and returns once its GL context and video file
  // are ready. Throws std::invalid_argument for bad options (a model without `robot_body`, a
  // missing bumper site, an odd size, a path not ending in .mp4, a missing folder) and
  // RenderError when rendering cannot start.
  Recorder(const mjModel& model, RecorderOptions options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Queues a frame; returns false when the drop policy refused it. Throws std::invalid_argument
  // for a frame that does not fit the model (qpos size, mocap sizes, more bumper flags than
  // bumper sites, a malformed map or sonar cone), RenderError if the render thread has failed,
  // std::logic_error after close(). Call from one producer thread at a time.
  bool submit(FrameState frame);

  // Renders what is queued, finishes the video and renames it to options().video_path.
  // Throws RenderError if rendering failed at any point (the partial file stays).
  RecorderStats close();

  RecorderStats stats() const;  // so far; callable from any thread
  const RecorderOptions& options() const;
  // Where the video is written until close() renames it (empty without a video file).
  std::filesystem::path partial_path() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

// The temporary name of a video while it is being written: "<video_path>.partial.mp4".
std::filesystem::path partial_video_path(const std::filesystem::path& video_path);

}  // namespace render
