#include "episode_video.hpp"

#include <system_error>

namespace experiments::detail {

namespace {

render::RecorderOptions recorder_options(const Scenario& s, const std::filesystem::path& video_path) {
  render::RecorderOptions o;
  o.video_path = video_path;
  o.width = s.video.width;
  o.height = s.video.height;
  o.fps = s.video.fps;
  // realtime: the physics must never wait for the renderer; otherwise every frame is kept
  o.when_full = s.mode == robots::LoopMode::realtime ? render::QueueFullPolicy::drop : render::QueueFullPolicy::block;
  return o;
}

render::FrameState frame_of(const robots::StepView& view, double sonar_max_range) {
  render::FrameState f;
  f.sim_time = static_cast<double>(view.time_ms) / 1000.0;
  f.qpos.assign(view.qpos.begin(), view.qpos.end());
  for (std::size_t i = 0; i < view.sonar_cones.size(); ++i) {
    const robots::SonarCone& c = view.sonar_cones[i];
    render::SonarCone cone;
    cone.origin = {c.origin[0], c.origin[1], c.origin[2]};
    cone.direction = {c.direction[0], c.direction[1], c.direction[2]};
    cone.half_angle = c.half_angle;
    if (i < view.sonar.range_m.size()) cone.range = view.sonar.range_m[i];
    cone.max_range = sonar_max_range;
    f.sonars.push_back(cone);
  }
  f.bumpers_pressed = view.bumper_pressed;
  return f;
}

}  // namespace

EpisodeVideo::EpisodeVideo(const robots::World& world, const Scenario& scenario, const std::filesystem::path& video_path)
    : path_(video_path), enabled_(scenario.video.enabled), sonar_max_range_(scenario.robot.sonar.max_range) {
  if (!enabled_) return;
  frames_.emplace(scenario.video.fps);
  overlays_.emplace(scenario.video.fps);
  try {
    recorder_ = std::make_unique<render::Recorder>(*world.model(), recorder_options(scenario, video_path));
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

EpisodeVideo::~EpisodeVideo() = default;

bool EpisodeVideo::overlay_due(TimeMs now_ms) {
  return recording() && overlays_->due(static_cast<double>(now_ms) / 1000.0);
}

void EpisodeVideo::set_overlay(render::MapOverlay map, render::OverlayText text, double coverage) {
  auto overlay = std::make_shared<const Overlay>(Overlay{std::move(map), std::move(text), coverage});
  std::lock_guard lock(mutex_);
  overlay_ = std::move(overlay);
}

void EpisodeVideo::on_step(const robots::StepView& view) {
  if (!recording() || !frames_->due(static_cast<double>(view.time_ms) / 1000.0)) return;
  render::FrameState frame = frame_of(view, sonar_max_range_);
  std::shared_ptr<const Overlay> overlay;
  {
    std::lock_guard lock(mutex_);
    overlay = overlay_;
  }
  if (overlay) {
    frame.map = overlay->map;
    frame.text = overlay->text;
    frame.coverage = overlay->coverage;
  }
  try {
    recorder_->submit(std::move(frame));
  } catch (const std::exception& e) {
    fail(e.what());
  }
}

VideoOutcome EpisodeVideo::finish(bool abandon) {
  VideoOutcome out;
  out.enabled = enabled_;
  if (abandon && recording()) {
    std::lock_guard lock(mutex_);
    if (!error_) error_ = "interrupted: a second stop signal came before the video was finished";
    failed_.store(true);
  }
  if (recorder_ && !failed_.load()) {
    try {
      const render::RecorderStats stats = recorder_->close();
      out.frames = stats.rendered;
      out.dropped = stats.dropped;
    } catch (const std::exception& e) {
      fail(e.what());
    }
  }
  if (failed_.load()) {
    recorder_.reset();  // stops the render thread, leaves the partial file
    std::error_code ignored;
    std::filesystem::remove(render::partial_video_path(path_), ignored);
    std::filesystem::remove(path_, ignored);
    out.frames = 0;
  }
  out.written = enabled_ && !failed_.load() && std::filesystem::exists(path_);
  std::lock_guard lock(mutex_);
  out.error = error_;
  return out;
}

void EpisodeVideo::fail(const std::string& what) {
  std::lock_guard lock(mutex_);
  if (!error_) error_ = "render_error: " + what;
  failed_.store(true);
}

}  // namespace experiments::detail
