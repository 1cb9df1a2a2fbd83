#include "sim/render/osmesa_context.hpp"

#include <GL/osmesa.h>

// Mesa's OSMesa keeps a small framebuffer record per context that OSMesaDestroyContext never frees
// (~200 bytes per context, inside libOSMesa); LeakSanitizer would report it at exit in sanitizer
// builds. Weak, so an executable may define its own list instead.
extern "C" __attribute__((weak)) const char* __lsan_default_suppressions() {
  return "leak:libOSMesa.so\n";
}

namespace armtwin::sim::render {
namespace {
// The default framebuffer is never drawn into (MuJoCo renders into its own FBO), so it stays small.
constexpr int kWindowSize = 16;
}  // namespace

OsMesaContext::OsMesaContext(const mjModel* model) {
  OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (!c) throw RenderError("OSMesaCreateContextExt failed (libOSMesa)");
  ctx_ = c;
  buffer_.assign(4 * kWindowSize * kWindowSize, 0);
  if (!OSMesaMakeCurrent(c, buffer_.data(), GL_UNSIGNED_BYTE, kWindowSize, kWindowSize)) {
    OSMesaDestroyContext(c);
    throw RenderError("OSMesaMakeCurrent failed");
  }
  mjr_defaultContext(&con_);
  mjr_makeContext(model, &con_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
  if (con_.currentBuffer != mjFB_OFFSCREEN) {
    mjr_freeContext(&con_);
    OSMesaDestroyContext(c);
    throw RenderError("MuJoCo offscreen framebuffer is not available under OSMesa");
  }
  width_ = con_.offWidth;
  height_ = con_.offHeight;
}

OsMesaContext::~OsMesaContext() {
  make_current();
  mjr_freeContext(&con_);
  OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);  // release it, so Mesa can drop its buffer
  OSMesaDestroyContext(static_cast<OSMesaContext>(ctx_));
}

void OsMesaContext::make_current() {
  auto c = static_cast<OSMesaContext>(ctx_);
  if (OSMesaGetCurrentContext() != c)
    OSMesaMakeCurrent(c, buffer_.data(), GL_UNSIGNED_BYTE, kWindowSize, kWindowSize);
  mjr_setBuffer(mjFB_OFFSCREEN, &con_);
}

}  // namespace armtwin::sim::render
