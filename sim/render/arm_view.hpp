// Pictures of the arm (and of the stepper rig) in the true pose, with the estimated pose overlaid
// as a translucent ghost. Display-only MJCF scenes with mocap bodies: any pose can be drawn without
// dynamics. Colours and camera: docs/render.md.
#pragma once

#include "models/arm_model.hpp"
#include "models/scene.hpp"
#include "sim/render/image.hpp"
#include "sim/render/scene_renderer.hpp"
#include "sim/truth/truth_sample.hpp"

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <utility>

namespace armtwin::sim::render {

// Material colours (linear RGBA as given to MuJoCo), documented in docs/render.md.
namespace colors {
inline constexpr std::array<float, 4> kTrueSegment{0.92f, 0.52f, 0.16f, 1.0f};   // orange
inline constexpr std::array<float, 4> kTrueHand{0.70f, 0.38f, 0.12f, 1.0f};      // dark orange
inline constexpr std::array<float, 4> kTrueNode{0.10f, 0.62f, 0.16f, 1.0f};      // green
inline constexpr std::array<float, 4> kGhostSegment{0.12f, 0.42f, 1.0f, 0.45f};  // blue, 45 %
inline constexpr std::array<float, 4> kGhostNode{0.10f, 0.85f, 1.0f, 0.45f};     // cyan, 45 %
inline constexpr std::array<float, 4> kShoulder{0.55f, 0.55f, 0.55f, 1.0f};      // grey
inline constexpr std::array<float, 4> kPlatform{0.62f, 0.62f, 0.70f, 1.0f};      // blue-grey
}  // namespace colors

// The two estimated node attitudes, in sim::Node order (upper arm, forearm).
using EstimateQ = std::array<Eigen::Quaterniond, kNodeCount>;

// World poses of the two segment frames (origin at the proximal joint, x along the bone).
struct ArmPose {
  Eigen::Isometry3d X_WU = Eigen::Isometry3d::Identity();  // upper arm
  Eigen::Isometry3d X_WF = Eigen::Isometry3d::Identity();  // forearm
};

// What the views (ArmView, RigView) share: their display MJCF, the renderer that draws it, and
// the render() that returns a new image where View's own render() fills one. Not copyable.
template <typename View>
class MocapView {
 public:
  MocapView(const MocapView&) = delete;
  MocapView& operator=(const MocapView&) = delete;

  Image render(const TruthSample& truth, const EstimateQ* estimate_q_WS, const Camera& camera) {
    Image img;
    static_cast<View*>(this)->render(truth, estimate_q_WS, camera, img);
    return img;
  }
  const std::string& mjcf() const { return mjcf_; }
  const SceneRenderer& renderer() const { return *renderer_; }

 protected:
  // `name` names the scene in the renderer's errors.
  MocapView(std::string mjcf, const std::string& name, const RenderOptions& options)
      : mjcf_(std::move(mjcf)), renderer_(std::make_unique<SceneRenderer>(mjcf_, name, options)) {}
  ~MocapView() = default;

  std::string mjcf_;
  std::unique_ptr<SceneRenderer> renderer_;
};

class ArmView : public MocapView<ArmView> {
 public:
  // `scene` gives the node mounts (where the node boxes sit, and q_SU / q_SF for the estimate).
  // width and height are the image size [px] (even, for video). Throws on bad input.
  ArmView(const models::ArmModel& arm, const models::SceneOptions& scene, int width, int height,
          const RenderOptions& options = {});
  ~ArmView();

  // True pose from truth.q_joint (5 joints, kArmJointNames order) through models::fk_link; with
  // an estimate, the ghost from the estimated node attitudes (estimated_pose()).
  using MocapView::render;
  void render(const TruthSample& truth, const EstimateQ* estimate_q_WS, const Camera& camera,
              Image& out);  // reuses out's buffer

  ArmPose true_pose(const TruthSample& truth) const;
  // Upper arm: q_WU = q_WS * q_SU (q_SU from the mount misalignment), proximal end fixed at the
  // shoulder. Forearm: q_WF = q_WS * q_SF, hanging from the estimated elbow
  // shoulder + R_WU * (elbow position in U).
  ArmPose estimated_pose(const EstimateQ& q_WS) const;

 private:
  models::ArmModel arm_;
  models::SceneOptions scene_;
  Eigen::Vector3d p_shoulder_W_;  // upper-arm origin (constant: the shoulder joints share it)
  Eigen::Vector3d p_elbow_U_;     // elbow joint in the upper-arm frame
  Eigen::Vector3d p_F_elbow_F_;   // forearm origin relative to the elbow, in the forearm frame
  Eigen::Quaterniond q_SU_, q_SF_;
  int m_true_u_, m_true_f_, m_est_u_, m_est_f_;
};

// The stepper rig: the platform box turned by truth.q_joint[0] about RigParams::axis; the ghost
// platform from the upper-arm (master) node's estimate, q_WP = q_WS * q_SP, and a ghost box for
// the forearm node's own estimate at its true position.
class RigView : public MocapView<RigView> {
 public:
  RigView(const models::RigParams& rig, const models::SceneOptions& scene, int width, int height,
          const RenderOptions& options = {});
  ~RigView();

  using MocapView::render;
  void render(const TruthSample& truth, const EstimateQ* estimate_q_WS, const Camera& camera,
              Image& out);

 private:
  models::RigParams rig_;
  models::SceneOptions scene_;
  Eigen::Quaterniond q_SP_[kNodeCount];
  Eigen::Vector3d p_node_P_[kNodeCount];
  int m_true_, m_est_, m_est_node_;
};

// The display MJCF texts (exposed for tests and for looking at them in MuJoCo's viewer).
std::string arm_view_mjcf(const models::ArmModel& arm, const models::SceneOptions& scene, int width,
                          int height, const RenderOptions& options);
std::string rig_view_mjcf(const models::RigParams& rig, const models::SceneOptions& scene,
                          int width, int height, const RenderOptions& options);

// "t = 1.234 s" (the label drawn in the corner).
std::string time_label(const TruthSample& truth);

}  // namespace armtwin::sim::render
