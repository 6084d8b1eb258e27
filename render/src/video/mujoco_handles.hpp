#pragma once
// MuJoCo's model and data, owned once through unique_ptr (and the process-wide error handlers a
// headless program needs).
#include <memory>

#include <mujoco/mujoco.h>

namespace render::detail {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// Installs throwing error and stderr warning handlers where none is installed yet. MuJoCo's
// defaults write MUJOCO_LOG.TXT and wait for Enter, which a headless render thread must not do.
// Another module's handlers, installed first, are left in place.
void ensure_mujoco_handlers();

}  // namespace render::detail
