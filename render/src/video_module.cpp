#include "video_module.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <map>
#include <mutex>

#ifndef CERA_RENDER_VIDEO_MODULE_PATH
#error "CERA_RENDER_VIDEO_MODULE_PATH (the video module this build makes) must be defined"
#endif

namespace render::detail {
namespace {

std::string last_dl_error() {
  const char* error = ::dlerror();
  return error != nullptr ? error : "unknown error";
}

}  // namespace

std::string video_module_path() {
  const char* chosen = std::getenv("CERA_RENDER_VIDEO_MODULE");
  return chosen != nullptr && *chosen != '\0' ? chosen : CERA_RENDER_VIDEO_MODULE_PATH;
}

RecorderFactory video_recorder_factory() {
  static std::mutex mutex;
  static std::map<std::string, RecorderFactory> loaded;  // by path; the handles stay open
  const std::string path = video_module_path();
  std::lock_guard lock(mutex);
  if (const auto found = loaded.find(path); found != loaded.end()) return found->second;
  // RTLD_GLOBAL: mjr_makeContext finds GL through dlsym(dlopen(NULL), "OSMesaGetProcAddress"),
  // which sees only the global scope, so OSMesa (a dependency of the module) must be in it, as it
  // was when render linked OSMesa. The module itself exports nothing but the factory.
  void* module = ::dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  if (module == nullptr) {
    throw RenderError("render: cannot load the video module '" + path + "': " + last_dl_error());
  }
  ::dlerror();  // dlsym's null result is an error only if dlerror() says so
  void* symbol = ::dlsym(module, kRecorderFactorySymbol);
  if (symbol == nullptr) {
    const std::string reason = last_dl_error();
    ::dlclose(module);
    throw RenderError("render: the video module '" + path + "' has no " + kRecorderFactorySymbol + ": " + reason);
  }
  const auto factory = reinterpret_cast<RecorderFactory>(symbol);
  loaded.emplace(path, factory);
  return factory;
}

}  // namespace render::detail
