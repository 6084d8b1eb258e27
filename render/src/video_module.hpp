#pragma once
// Finding the video module (see recorder_backend.hpp): the path in the environment variable
// CERA_RENDER_VIDEO_MODULE when it is set and not empty, else the one this build made. Each path
// is loaded once per process (dlopen, never closed), on the first Recorder that needs it.
#include <string>

#include "recorder_backend.hpp"

namespace render::detail {

// The module's path as above; the environment is read on every call.
std::string video_module_path();

// The factory of the module at video_module_path(). Throws RenderError with one line naming the
// path and dlerror()'s reason when the module cannot be loaded or lacks the factory; a later call
// tries again.
RecorderFactory video_recorder_factory();

}  // namespace render::detail
