#pragma once
// The GL half of a frame: the robot's world from the chase camera (with sonar fans, lit bumpers
// and see-through walls), optionally the ground-truth top-down view, read back as BGR. Lives on
// the render thread, which it must be constructed, used and destroyed on.
#include <memory>
#include <optional>
#include <vector>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

#include "frame_layout.hpp"
#include "model_bindings.hpp"
#include "mujoco_handles.hpp"
#include "osmesa_context.hpp"
#include "render/chase_camera.hpp"
#include "render/frame_state.hpp"
#include "render/recorder.hpp"
#include "floor_culling.hpp"
#include "scene_decorations.hpp"

namespace render::detail {

struct RenderTimes {
  double render_ms = 0.0;
  double readback_ms = 0.0;
};

class SceneRenderer {
 public:
  // Takes over `model`, sets its off-screen size, samples and shadow size from `options`.
  // Throws RenderError when the GL context or MuJoCo's render context cannot be made.
  SceneRenderer(ModelPtr model, ModelBindings bindings, const RecorderOptions& options);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Draws `frame` into `bgr` (resized to the frame size if needed), top row first.
  RenderTimes render(const FrameState& frame, cv::Mat& bgr);

 private:
  void load_state(const FrameState& frame);
  void aim_chase_camera(double sim_time);
  void draw_topdown(std::vector<AlphaChange>& see_through);
  void release_gl();  // MuJoCo's GL resources, then the context; with the GL set-up lock held

  std::unique_ptr<OsMesaContext> gl_;  // first in, last out: everything below needs it current
  ModelPtr model_;
  DataPtr data_;
  ModelBindings bindings_;
  RecorderOptions options_;
  FrameLayout layout_;
  ChaseCamera chase_;
  mjvScene scene_;
  mjvOption vis_option_;
  mjrContext context_;
  mjvCamera camera_;
  mjvCamera topdown_camera_;
  std::optional<FloorCulling> floor_;        // none with shadows or reflections
  std::optional<CullView> main_view_;        // the chase camera's view of the frame being drawn
  std::optional<CullView> topdown_view_;     // the top-down view's camera, once it has been drawn
  std::vector<unsigned char> rgb_;
};

}  // namespace render::detail
