#pragma once
// The names in RecorderOptions (the body the chase camera follows, the bumper sites) resolved
// against the model. Resolved on the caller's thread by Recorder, so that a name the model lacks
// is the caller's std::invalid_argument, and handed to the video module's renderer.
#include <vector>

#include <mujoco/mjmodel.h>

#include "render/recorder.hpp"

namespace render::detail {

struct ModelBindings {
  int robot_body = -1;
  std::vector<int> bumper_sites;
};

// Throws std::invalid_argument naming the missing body or site.
ModelBindings bind_model(const mjModel& model, const RecorderOptions& options);

}  // namespace render::detail
