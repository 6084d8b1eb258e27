#pragma once
// MuJoCo's model, data and virtual file system, owned by unique_ptrs with their deleters.
#include <memory>

#include <mujoco/mujoco.h>

namespace robots::detail {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;
using VfsPtr = std::unique_ptr<mjVFS, VfsDeleter>;

}  // namespace robots::detail
