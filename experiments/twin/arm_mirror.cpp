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

Eigen::Quaterniond ArmMirror::heading_alignment(const Eigen::Quaterniond& q_WS_upper,
                                                const Eigen::Quaterniond& q_WS_fore) {
  kinematics({});
  const Eigen::Quaterniond q_meas[2] = {q_WS_upper.normalized(), q_WS_fore.normalized()};
  // Mean of the two heading offsets as a unit vector, so +-180 deg average correctly.
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int n = 0; n < 2; ++n) {
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_zero(data_->site_xmat +
                                                                                9 * site_[n]);
    // The rotation from measured to zero pose, as seen in W; its heading part is the yaw of the
    // image of a horizontal reference axis (the one of the sensor's x, y least vertical).
    const Eigen::Matrix3d R = Eigen::Matrix3d(R_zero) * q_meas[n].toRotationMatrix().transpose();
    const Eigen::Vector3d x = std::fabs(R(2, 0)) < std::fabs(R(2, 1)) ? Eigen::Vector3d::UnitX()
                                                                      : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d rx = R * x;
    const double yaw = std::atan2(rx.y(), rx.x()) - std::atan2(x.y(), x.x());
    sum += Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  }
  const double psi = std::atan2(sum.y(), sum.x());
  return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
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
