#pragma once
// An OSMesa off-screen GL context, current on the constructing thread for its whole life. It must
// be current before mjr_makeContext: MuJoCo resolves GL entry points once per process.
#include <cstdint>
#include <vector>

struct osmesa_context;

namespace render::detail {

class OsMesaContext {
 public:
  // Throws RenderError when the context cannot be created or made current, or when the
  // environment has CERA_RENDER_FAIL=1 (read here, once per context).
  OsMesaContext(int width, int height);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

 private:
  osmesa_context* context_ = nullptr;
  std::vector<std::uint8_t> buffer_;  // OSMesa's own colour buffer; MuJoCo draws into its FBO
};

}  // namespace render::detail
