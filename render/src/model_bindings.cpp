#include "model_bindings.hpp"

#include <stdexcept>
#include <string>

#include <mujoco/mujoco.h>

namespace render::detail {

ModelBindings bind_model(const mjModel& model, const RecorderOptions& options) {
  ModelBindings bindings;
  bindings.robot_body = mj_name2id(&model, mjOBJ_BODY, options.robot_body.c_str());
  if (bindings.robot_body < 0) {
    throw std::invalid_argument("render: the model has no body named '" + options.robot_body +
                                "' for the chase camera to follow");
  }
  for (const std::string& name : options.bumper_sites) {
    const int id = mj_name2id(&model, mjOBJ_SITE, name.c_str());
    if (id < 0) throw std::invalid_argument("render: the model has no bumper site named '" + name + "'");
    bindings.bumper_sites.push_back(id);
  }
  return bindings;
}

}  // namespace render::detail
