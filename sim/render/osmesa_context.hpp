// A headless OpenGL context (OSMesa, software rasteriser) with a MuJoCo render context on it.
// No display is needed. The OSMesa default framebuffer is tiny: MuJoCo draws into its own
// offscreen framebuffer (mjFB_OFFSCREEN) whose size comes from the model's visual/global
// offwidth/offheight.
#pragma once

#include <mujoco/mujoco.h>

#include <stdexcept>
#include <vector>

namespace armtwin::sim::render {

// Thrown when the GL/MuJoCo render context cannot be created or an image cannot be written.
class RenderError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OsMesaContext {
 public:
  // Creates the OSMesa context (RGBA, 24-bit depth, 8-bit stencil) and MuJoCo's render context
  // for `model`; `model` must outlive this object. Throws RenderError.
  explicit OsMesaContext(const mjModel* model);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  // Makes this context current on the calling thread (needed before every MuJoCo render call
  // when several contexts exist) and selects the offscreen framebuffer.
  void make_current();
  mjrContext* mjr() { return &con_; }
  int width() const { return width_; }  // offscreen framebuffer size [px]
  int height() const { return height_; }

 private:
  void* ctx_ = nullptr;  // OSMesaContext (kept opaque so GL headers stay out of this header)
  std::vector<unsigned char> buffer_;  // caller-owned OSMesa colour buffer (RGBA)
  mjrContext con_;
  int width_ = 0, height_ = 0;
};

}  // namespace armtwin::sim::render
