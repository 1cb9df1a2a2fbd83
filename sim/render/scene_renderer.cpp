#include "sim/render/scene_renderer.hpp"

#include <cstring>

namespace armtwin::sim::render {

SceneRenderer::SceneRenderer(const std::string& mjcf, const std::string& name,
                             const RenderOptions& options)
    : model_(models::load_mjcf_string(mjcf, name)), options_(options) {
  data_ = models::make_data(model_.get());
  mj_forward(model_.get(), data_.get());
  gl_ = std::make_unique<OsMesaContext>(model_.get());
  mjv_defaultScene(&scene_);
  mjv_makeScene(model_.get(), &scene_, 256);
  mjv_defaultOption(&vopt_);
  scene_.flags[mjRND_SHADOW] = options.shadows ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = options.reflections ? 1 : 0;
  scene_.flags[mjRND_SKYBOX] = options.skybox ? 1 : 0;
  bottom_up_.resize(static_cast<size_t>(width()) * height() * 3);
}

SceneRenderer::~SceneRenderer() {
  gl_->make_current();
  mjv_freeScene(&scene_);
}

int SceneRenderer::width() const {
  return gl_->width();
}
int SceneRenderer::height() const {
  return gl_->height();
}

int SceneRenderer::mocap(const char* body) const {
  const int id = mj_name2id(model_.get(), mjOBJ_BODY, body);
  if (id < 0 || model_->body_mocapid[id] < 0)
    throw RenderError(std::string("render scene has no mocap body '") + body + "'");
  return model_->body_mocapid[id];
}

void SceneRenderer::set_pose(int i, const Eigen::Vector3d& p, const Eigen::Quaterniond& q_in) {
  const Eigen::Quaterniond q = q_in.normalized();
  mjtNum* pos = data_->mocap_pos + 3 * i;
  mjtNum* quat = data_->mocap_quat + 4 * i;
  pos[0] = p.x(), pos[1] = p.y(), pos[2] = p.z();
  quat[0] = q.w(), quat[1] = q.x(), quat[2] = q.y(), quat[3] = q.z();
}

void SceneRenderer::show_ghost(bool visible) {
  vopt_.geomgroup[1] = visible ? 1 : 0;
}

void SceneRenderer::render(const Camera& c, const std::string& label, Image& out) {
  gl_->make_current();
  // Mocap poses -> geom poses (no dofs: kinematics only, plus lights).
  mj_kinematics(model_.get(), data_.get());
  mj_camlight(model_.get(), data_.get());
  model_->vis.global.fovy = static_cast<float>(c.fovy_deg);
  mjvCamera cam;
  mjv_defaultCamera(&cam);
  cam.type = mjCAMERA_FREE;
  for (int k = 0; k < 3; ++k) cam.lookat[k] = c.lookat_W_m[k];
  cam.distance = c.distance_m;
  cam.azimuth = c.azimuth_deg;
  cam.elevation = c.elevation_deg;
  mjv_updateScene(model_.get(), data_.get(), &vopt_, nullptr, &cam, mjCAT_ALL, &scene_);
  const mjrRect viewport{0, 0, width(), height()};
  mjr_render(viewport, &scene_, gl_->mjr());
  if (options_.time_label && !label.empty())
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, label.c_str(), nullptr, gl_->mjr());
  mjr_readPixels(bottom_up_.data(), nullptr, viewport, gl_->mjr());
  // OpenGL rows run bottom-up; Image rows top-down.
  out.width = width();
  out.height = height();
  out.rgb.resize(bottom_up_.size());
  const size_t row = static_cast<size_t>(width()) * 3;
  for (int y = 0; y < height(); ++y)
    std::memcpy(&out.rgb[y * row], &bottom_up_[(height() - 1 - y) * row], row);
  if (!options_.skybox && options_.gradient_background) {
    // Vertical grey gradient (rows 0..h-1: 143 -> 33), light at the top, where nothing was drawn.
    for (int y = 0; y < height(); ++y) {
      const float a = static_cast<float>(y) / static_cast<float>(height() - 1);
      const auto g = static_cast<uint8_t>(143.0f * (1.0f - a) + 33.0f * a + 0.5f);
      uint8_t* px = &out.rgb[y * row];
      for (int x = 0; x < width(); ++x, px += 3)
        if ((px[0] | px[1] | px[2]) == 0) px[0] = px[1] = px[2] = g;
    }
  }
}

}  // namespace armtwin::sim::render
