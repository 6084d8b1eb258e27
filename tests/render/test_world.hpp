#pragma once
// A small world for the render tests, written inline so they do not depend on models/: a
// checkered floor, four walls and a pillar (geom group 1), a boxy robot body `pioneer` with a
// free joint, a red chassis (group 2) and ten bumper sites, and one mocap obstacle parked under
// the floor.
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

#include "render/frame_state.hpp"
#include "render/recorder.hpp"

namespace render::testing {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;

// Compiles MJCF text; fails the calling test (by throwing) with the parser's message.
ModelPtr load_mjcf(const char* xml);
ModelPtr load_test_world();
ModelPtr load_file(const char* path);

// The robot at (x, y) heading `heading` on the floor, at time t.
FrameState robot_at(const mjModel& model, double t, double x, double y, double heading);

// Small frames, no text or map: what most pixel tests want.
RecorderOptions small_frames(int width = 160, int height = 120);

// The RenderError message of a Recorder that fails to start with these options; "" if it starts.
std::string start_failure(const mjModel& model, RecorderOptions options);

// Renders `frames` through a Recorder (no video file) and returns the composed images (BGR).
std::vector<cv::Mat> render_frames(const mjModel& model, RecorderOptions options,
                                   const std::vector<FrameState>& frames);

// Mean absolute difference per channel value between two images of the same size.
double mean_difference(const cv::Mat& a, const cv::Mat& b);

}  // namespace render::testing
