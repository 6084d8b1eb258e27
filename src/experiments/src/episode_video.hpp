#pragma once
// The episode's video: frames from the physics thread's step observer (a copy of the state
// every 1/fps simulated seconds) with the overlay the CERA thread last set from the agent's
// snapshot, handed to the render module's recorder. A renderer failure never stops the
// episode: the video is dropped (its partial file removed) and the error kept for metrics.
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "experiments/metrics.hpp"
#include "experiments/scenario.hpp"
#include "render/frame_schedule.hpp"
#include "render/frame_state.hpp"
#include "render/recorder.hpp"
#include "robots/physics_loop.hpp"
#include "robots/world.hpp"

namespace experiments::detail {

class EpisodeVideo {
 public:
  // Starts the recorder (its render thread and video file) if the scenario wants video.
  EpisodeVideo(const robots::World& world, const Scenario& scenario, const std::filesystem::path& video_path);
  ~EpisodeVideo();
  EpisodeVideo(const EpisodeVideo&) = delete;
  EpisodeVideo& operator=(const EpisodeVideo&) = delete;

  bool recording() const { return recorder_ && !failed_.load(); }

  // CERA thread: true when the overlay should be refreshed for the next frame.
  bool overlay_due(TimeMs now_ms);
  void set_overlay(render::MapOverlay map, render::OverlayText text, double coverage);

  // Physics thread, after every step: submits a frame when one is due.
  void on_step(const robots::StepView& view);

  // After the episode: finishes the file, or drops it (a renderer that failed; `abandon`: no time
  // to finish it).
  VideoOutcome finish(bool abandon = false);

 private:
  struct Overlay {
    render::MapOverlay map;
    render::OverlayText text;
    double coverage = 0.0;
  };
  void fail(const std::string& what);

  std::filesystem::path path_;
  bool enabled_ = false;
  double sonar_max_range_ = 5.0;
  std::unique_ptr<render::Recorder> recorder_;
  std::optional<render::FrameSchedule> frames_;    // physics thread
  std::optional<render::FrameSchedule> overlays_;  // CERA thread
  std::mutex mutex_;
  std::shared_ptr<const Overlay> overlay_;         // guarded by mutex_
  std::optional<std::string> error_;               // guarded by mutex_
  std::atomic<bool> failed_{false};
};

}  // namespace experiments::detail
