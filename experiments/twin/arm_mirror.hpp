// Drives the MuJoCo arm from what the nodes report: finds the joint angles whose IMU sites
// ("imu_upper_arm", "imu_forearm" of models/scene.hpp) best match the two received node
// attitudes q_WS, by damped Gauss-Newton on the rotation errors with MuJoCo's own kinematics and
// site Jacobians. Five joints against six rotation constraints: the forearm's carrying angle is
// fixed by the model, so whatever of it the estimate claims stays in the residual.
#pragma once

#include "experiments/twin/heading_alignment.hpp"
#include "models/arm_model.hpp"
#include "models/scene.hpp"
#include "sim/truth/truth_sample.hpp"

#include <Eigen/Geometry>

#include <array>

namespace armtwin::experiments::twin {

struct ArmMirrorParams {
  int max_iterations = 20;
  double damping = 1e-4;  // Levenberg damping of the normal equations [rad^2]
  double step_tolerance_rad = 1e-10;
  bool clamp_to_limits = true;  // keep each joint within the URDF's limits
};

struct MirrorSolution {
  std::array<double, 5> q_joint{};       // models::kArmJointNames order [rad]
  std::array<double, 2> residual_rad{};  // remaining rotation error per node [rad]
  int iterations = 0;
};

class ArmMirror {
 public:
  ArmMirror(const models::ArmModel& arm, const models::SceneOptions& scene,
            const ArmMirrorParams& params = {});
  ~ArmMirror();
  ArmMirror(const ArmMirror&) = delete;
  ArmMirror& operator=(const ArmMirror&) = delete;

  // Starts from the previous solution (the zero pose at first): tracking a stream is a few
  // iterations per frame.
  MirrorSolution solve(const Eigen::Quaterniond& q_WS_upper, const Eigen::Quaterniond& q_WS_fore);
  void reset(const std::array<double, 5>& q_joint = {});

  // The IMU sites' attitudes in the zero pose (heading_alignment.hpp). Moves the model to it.
  ZeroPoseSites zero_pose_sites();
  // heading_alignment() (heading_alignment.hpp) against this model's zero pose: the rotation about
  // W's vertical that takes the two node attitudes, measured while the wearer holds the zero pose,
  // onto the zero-pose IMU site attitudes.
  Eigen::Quaterniond heading_alignment(const Eigen::Quaterniond& q_WS_upper,
                                       const Eigen::Quaterniond& q_WS_fore);

  // A truth-format sample of the mirrored pose: q_joint, and each node's q_WS / position / rpy
  // from MuJoCo's kinematics of that pose (the other fields zero).
  sim::TruthSample pose_sample(const MirrorSolution& s, int64_t k, int64_t t_ns);

 private:
  void kinematics(const std::array<double, 5>& q);

  models::ArmModel arm_;
  ArmMirrorParams params_;
  models::MjModelPtr model_;
  models::MjDataPtr data_;
  std::array<int, 5> qpos_adr_{}, dof_adr_{};
  int site_[2] = {-1, -1};
  std::array<double, 5> q_{};
};

}  // namespace armtwin::experiments::twin
