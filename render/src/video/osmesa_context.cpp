#include "osmesa_context.hpp"

#include <cstdlib>
#include <cstring>
#include <string>

#include <GL/osmesa.h>

#include "render/recorder.hpp"

namespace render::detail {
namespace {

bool failure_forced() {
  const char* value = std::getenv("CERA_RENDER_FAIL");
  return value != nullptr && std::strcmp(value, "1") == 0;
}

}  // namespace

OsMesaContext::OsMesaContext(int width, int height) {
  if (failure_forced()) {
    throw RenderError("render: OSMesa context creation failed (forced by CERA_RENDER_FAIL=1)");
  }
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (context_ == nullptr) throw RenderError("render: OSMesa context creation failed (OSMesaCreateContextExt)");
  buffer_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 4);
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height)) {
    OSMesaDestroyContext(context_);
    throw RenderError("render: OSMesaMakeCurrent failed for a " + std::to_string(width) + "x" +
                      std::to_string(height) + " buffer");
  }
}

OsMesaContext::~OsMesaContext() {
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);  // release the thread's binding to our buffer first
  OSMesaDestroyContext(context_);
}

}  // namespace render::detail
