// Renders a display-only MuJoCo model whose bodies are all mocap bodies: poses are set directly,
// nothing is simulated. Geoms in group 1 are the "estimate" ghost and can be hidden.
#pragma once

#include "models/scene.hpp"
#include "sim/render/image.hpp"
#include "sim/render/osmesa_context.hpp"

#include <Eigen/Geometry>

#include <memory>
#include <string>

namespace armtwin::sim::render {

// A MuJoCo free camera (mjCAMERA_FREE): it looks at `lookat_W_m` from `distance_m` away, along the
// view direction (cos(el)cos(az), cos(el)sin(az), sin(el)) in W; elevation < 0 looks down.
// The image is a symmetric perspective with vertical field of view `fovy_deg`, square pixels.
struct Camera {
  Eigen::Vector3d lookat_W_m{0.15, 0.0, 0.0};  // point at the image centre [m]
  double distance_m = 2.1;                     // camera to lookat [m]
  double azimuth_deg = 125.0;                  // view direction about +z, from +x [deg]
  double elevation_deg = -15.0;                // view direction above the horizon [deg]
  double fovy_deg = 45.0;                      // vertical field of view [deg]

  // Front-side view of the arm: camera in front of (+x) and to the right of (-y) the shoulder,
  // covering every pose within the arm's reach.
  static Camera arm_default() { return Camera{}; }
  // Three-quarter view from above of the stepper rig's platform.
  static Camera rig_default() { return Camera{Eigen::Vector3d::Zero(), 0.55, 125.0, -35.0, 45.0}; }
};

// Rendering quality against speed (OSMesa rasterises on the CPU).
struct RenderOptions {
  // Offscreen MSAA samples: 0 = none (meets the 25 fps goal); 4 = smooth stills, 2.5-3.5x slower.
  int multisamples = 0;
  bool shadows = false;             // shadow mapping (expensive in software)
  bool reflections = false;         // floor reflection (draws the scene twice)
  bool skybox = false;              // MuJoCo's gradient skybox (slow in software: about -40 % fps)
  bool gradient_background = true;  // without skybox: a grey gradient put on the CPU into the
                                    // pixels left exactly black (the clear colour; lit geometry
                                    // never is); off: black
  bool time_label = true;           // "t = ... s" in the bottom-left corner
};

class SceneRenderer {
 public:
  // Compiles `mjcf` (which must set visual/global offwidth/offheight) and creates the context.
  SceneRenderer(const std::string& mjcf, const std::string& name, const RenderOptions& options);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Mocap index of a body (throws if the body is absent or not mocap).
  int mocap(const char* body) const;
  void set_pose(int mocap_index, const Eigen::Vector3d& p_W_m, const Eigen::Quaterniond& q_WB);
  void show_ghost(bool visible);  // geom group 1
  // Draws the current poses; `label` goes top-left when RenderOptions::time_label.
  void render(const Camera& camera, const std::string& label, Image& out);

  const mjModel* model() const { return model_.get(); }
  int width() const;
  int height() const;

 private:
  models::MjModelPtr model_;
  models::MjDataPtr data_;
  RenderOptions options_;
  std::unique_ptr<OsMesaContext> gl_;
  mjvScene scene_;
  mjvOption vopt_;
  std::vector<uint8_t> bottom_up_;
};

}  // namespace armtwin::sim::render
