#include "experiments/twin/arm_mirror.hpp"

#include "sim/truth/truth_generator.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace armtwin::experiments::twin {

namespace {
// Rotation vector of R (world frame), robust near zero.
Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

}  // namespace

ArmMirror::ArmMirror(const models::ArmModel& arm, const models::SceneOptions& scene,
                     const ArmMirrorParams& params)
    : arm_(arm), params_(params) {
  models::SceneOptions opt = scene;
  opt.with_sensors = false;
  model_ =
      models::load_mjcf_string(models::arm_scene_mjcf(arm, opt), "twin arm of " + arm.source_path);
  data_ = models::make_data(model_.get());
  for (std::size_t i = 0; i < models::kArmJointNames.size(); ++i) {
    const std::string name(models::kArmJointNames[i]);
    const int j = mj_name2id(model_.get(), mjOBJ_JOINT, name.c_str());
    if (j < 0) throw std::runtime_error("twin arm: joint " + name + " missing from the scene");
    qpos_adr_[i] = model_->jnt_qposadr[j];
    dof_adr_[i] = model_->jnt_dofadr[j];
  }
  site_[0] = mj_name2id(model_.get(), mjOBJ_SITE, models::kSiteUpperArm);
  site_[1] = mj_name2id(model_.get(), mjOBJ_SITE, models::kSiteForearm);
  if (site_[0] < 0 || site_[1] < 0) throw std::runtime_error("twin arm: IMU sites missing");
}

ArmMirror::~ArmMirror() = default;

void ArmMirror::reset(const std::array<double, 5>& q_joint) {
  q_ = q_joint;
}

void ArmMirror::kinematics(const std::array<double, 5>& q) {
  for (int i = 0; i < 5; ++i) data_->qpos[qpos_adr_[i]] = q[i];
  mj_kinematics(model_.get(), data_.get());
  mj_comPos(model_.get(), data_.get());  // the Jacobians use cdof and subtree_com
}

MirrorSolution ArmMirror::solve(const Eigen::Quaterniond& q_WS_upper,
                                const Eigen::Quaterniond& q_WS_fore) {
  const Eigen::Matrix3d R_target[2] = {q_WS_upper.normalized().toRotationMatrix(),
                                       q_WS_fore.normalized().toRotationMatrix()};
  const int nv = model_->nv;
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jacr(3, nv);
  Eigen::Matrix<double, 6, 5> J;
  Eigen::Matrix<double, 6, 1> r;
  MirrorSolution s;
  for (s.iterations = 0; s.iterations <= params_.max_iterations; ++s.iterations) {
    kinematics(q_);
    for (int n = 0; n < 2; ++n) {
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_site(data_->site_xmat +
                                                                                  9 * site_[n]);
      // World-frame rotation still to go from the site to the target.
      r.segment<3>(3 * n) = rotation_vector(R_target[n] * R_site.transpose());
      mj_jacSite(model_.get(), data_.get(), nullptr, jacr.data(), site_[n]);
      for (int i = 0; i < 5; ++i) J.block<3, 1>(3 * n, i) = jacr.col(dof_adr_[i]);
    }
    s.residual_rad = {r.segment<3>(0).norm(), r.segment<3>(3).norm()};
    if (s.iterations == params_.max_iterations) break;
    const Eigen::Matrix<double, 5, 5> A =
        J.transpose() * J + params_.damping * Eigen::Matrix<double, 5, 5>::Identity();
    const Eigen::Matrix<double, 5, 1> dq = A.ldlt().solve(J.transpose() * r);
    for (int i = 0; i < 5; ++i) {
      q_[i] += dq[i];
      if (params_.clamp_to_limits)
        q_[i] = std::clamp(q_[i], arm_.joints[i].lower_rad, arm_.joints[i].upper_rad);
    }
    if (dq.norm() < params_.step_tolerance_rad) {
      ++s.iterations;
      kinematics(q_);
      for (int n = 0; n < 2; ++n) {
        const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_site(
            data_->site_xmat + 9 * site_[n]);
        s.residual_rad[n] = rotation_vector(R_target[n] * R_site.transpose()).norm();
      }
      break;
    }
  }
  s.q_joint = q_;
  return s;
}

ZeroPoseSites ArmMirror::zero_pose_sites() {
  kinematics({});
  ZeroPoseSites out;
  for (int n = 0; n < 2; ++n)
    out[n] = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(data_->site_xmat +
                                                                             9 * site_[n]);
  return out;
}

Eigen::Quaterniond ArmMirror::heading_alignment(const Eigen::Quaterniond& q_WS_upper,
                                                const Eigen::Quaterniond& q_WS_fore) {
  return twin::heading_alignment(zero_pose_sites(), q_WS_upper, q_WS_fore);
}

sim::TruthSample ArmMirror::pose_sample(const MirrorSolution& s, int64_t k, int64_t t_ns) {
  kinematics(s.q_joint);
  sim::TruthSample out;
  out.k = k;
  out.t_ns = t_ns;
  out.joint_count = 5;
  for (int i = 0; i < 5; ++i) out.q_joint[i] = s.q_joint[i];
  for (int n = 0; n < 2; ++n) {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_site(data_->site_xmat +
                                                                                9 * site_[n]);
    auto& node = out.node[n];
    node.q_WS = Eigen::Quaterniond(Eigen::Matrix3d(R_site));
    node.p_WS_W = Eigen::Map<const Eigen::Vector3d>(data_->site_xpos + 3 * site_[n]);
    node.rpy = sim::euler_zyx_rpy(node.q_WS);
  }
  return out;
}

}  // namespace armtwin::experiments::twin
