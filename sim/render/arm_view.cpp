#include "sim/render/arm_view.hpp"

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <vector>

namespace armtwin::sim::render {
namespace {

// Display sizes [m].
constexpr double kUpperArmRadius = 0.035, kForearmRadius = 0.030;
constexpr double kGhostScale = 1.18;  // the ghost is a shell around the true segment
const Eigen::Vector3d kNodeHalf{0.020, 0.014, 0.006};
const Eigen::Vector3d kHandHalf{0.045, 0.035, 0.012};
constexpr double kShoulderRadius = 0.05;
constexpr double kFloorZ = -0.75;     // below the hanging arm's hand
constexpr double kFloorHalf = 1.2;    // floor half-size [m]
constexpr double kAxisLength = 0.15;  // world-axes marker
const Eigen::Vector3d kAxesOrigin{-0.35, 0.35, kFloorZ + 0.008};

std::string v3(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << std::setprecision(9) << v.x() << ' ' << v.y() << ' ' << v.z();
  return s.str();
}
std::string q4(const Eigen::Quaterniond& q) {
  std::ostringstream s;
  s << std::setprecision(9) << q.w() << ' ' << q.x() << ' ' << q.y() << ' ' << q.z();
  return s.str();
}
std::string rgba(const std::array<float, 4>& c) {
  std::ostringstream s;
  s << c[0] << ' ' << c[1] << ' ' << c[2] << ' ' << c[3];
  return s.str();
}

Eigen::Quaterniond rpy_quat(const Eigen::Vector3d& rpy) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
                            Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
                            Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()));
}

void check_size(int width, int height) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    throw std::invalid_argument("render: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " outside 16..8192 px");
}

// Common head: visuals, materials, floor with grid, world axes, light.
void head(std::ostringstream& x, const char* name, int width, int height, const RenderOptions& o,
          double floor_z, double floor_half, const Eigen::Vector3d& axes, double axis_len) {
  x << "<mujoco model=\"" << name << "\">\n"
    << "  <compiler angle=\"radian\"/>\n"
    << "  <statistic extent=\"1\" center=\"0 0 0\"/>\n"
    << "  <visual>\n"
    << "    <global offwidth=\"" << width << "\" offheight=\"" << height << "\" fovy=\"45\"/>\n"
    << "    <quality shadowsize=\"" << (o.shadows ? 2048 : 0) << "\" offsamples=\""
    << o.multisamples << "\"/>\n"
    << "    <headlight ambient=\"0.35 0.35 0.35\" diffuse=\"0.45 0.45 0.45\" "
       "specular=\"0.05 0.05 0.05\"/>\n"
    << "    <map znear=\"0.01\" zfar=\"30\"/>\n"
    << "  </visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.56 0.57 0.58\" "
       "rgb2=\"0.13 0.13 0.13\" width=\"64\" height=\"64\"/>\n"
    << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.34 0.34 0.34\" "
       "rgb2=\"0.28 0.28 0.28\" width=\"64\" height=\"64\" mark=\"edge\" "
       "markrgb=\"0.5 0.5 0.5\"/>\n"
    << "    <material name=\"grid\" texture=\"grid\" texrepeat=\"" << floor_half / 0.1 << ' '
    << floor_half / 0.1 << "\" texuniform=\"false\" reflectance=\"" << (o.reflections ? 0.2 : 0.0)
    << "\"/>\n";
  const auto mat = [&](const char* n, const std::array<float, 4>& c) {
    x << "    <material name=\"" << n << "\" rgba=\"" << rgba(c)
      << "\" specular=\"0.15\" shininess=\"0.3\"/>\n";
  };
  mat("true_segment", colors::kTrueSegment);
  mat("true_hand", colors::kTrueHand);
  mat("true_node", colors::kTrueNode);
  mat("ghost_segment", colors::kGhostSegment);
  mat("ghost_node", colors::kGhostNode);
  mat("shoulder", colors::kShoulder);
  mat("platform", colors::kPlatform);
  x << "  </asset>\n  <worldbody>\n"
    << "    <light directional=\"true\" pos=\"0 0 3\" dir=\"-0.3 0.4 -1\" diffuse=\"0.55 0.55 "
       "0.55\" "
       "specular=\"0.1 0.1 0.1\" castshadow=\""
    << (o.shadows ? "true" : "false") << "\"/>\n"
    << "    <geom name=\"floor\" type=\"plane\" pos=\"0 0 " << floor_z << "\" size=\"" << floor_half
    << ' ' << floor_half << " 0.05\" material=\"grid\" group=\"2\"/>\n";
  const char* axis_rgba[3] = {"0.9 0.1 0.1 1", "0.1 0.8 0.1 1", "0.1 0.2 0.9 1"};
  for (int k = 0; k < 3; ++k)
    x << "    <geom type=\"capsule\" fromto=\"" << v3(axes) << ' '
      << v3(axes + axis_len * Eigen::Vector3d::Unit(k)) << "\" size=\"" << 0.04 * axis_len
      << "\" rgba=\"" << axis_rgba[k] << "\" group=\"2\"/>\n";
}

}  // namespace

std::string time_label(const TruthSample& truth) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "t = %.3f s", static_cast<double>(truth.t_ns) * 1e-9);
  return buf;
}

// ---------------------------------------------------------------------------------------- arm

namespace {

struct ArmGeometry {
  Eigen::Vector3d p_shoulder_W, p_elbow_U, p_F_elbow_F, p_wrist_F, p_node_U, p_node_F;
  Eigen::Quaterniond q_US, q_FS;
};

ArmGeometry arm_geometry(const models::ArmModel& arm, const models::SceneOptions& s) {
  const models::JointSpec* elbow = arm.find_joint("elbow_flexion");
  const models::JointSpec* wrist = arm.find_joint(models::kWristJoint);
  if (!elbow || !wrist)
    throw std::invalid_argument(arm.source_path + ": render needs joints elbow_flexion and wrist");
  const std::vector<double> q0(arm.joints.size(), 0.0);
  const Eigen::Isometry3d X_WU0 = models::fk_link(arm, models::kUpperArmLink, q0);
  const Eigen::Isometry3d X_WF0 = models::fk_link(arm, models::kForearmLink, q0);
  // A joint's frame is its child link's frame (URDF): the elbow and wrist centres.
  const Eigen::Vector3d p_elbow_W0 = models::fk_link(arm, elbow->child_link, q0).translation();
  const Eigen::Vector3d p_wrist_W0 = models::fk_link(arm, wrist->child_link, q0).translation();
  ArmGeometry g;
  g.p_shoulder_W = X_WU0.translation();
  g.p_elbow_U = X_WU0.inverse() * p_elbow_W0;
  g.p_F_elbow_F = X_WF0.linear().transpose() * (X_WF0.translation() - p_elbow_W0);
  g.p_wrist_F = X_WF0.inverse() * p_wrist_W0;
  // Node sites as models::arm_scene_mjcf places them.
  const auto site = [](const Eigen::Vector3d& p, const models::NodeMount& m) {
    return Eigen::Vector3d(p - m.proximal_offset_m * p.normalized() + m.offset_m);
  };
  g.p_node_U = site(g.p_elbow_U, s.upper_arm);
  g.p_node_F = site(g.p_wrist_F, s.forearm);
  g.q_US = rpy_quat(s.upper_arm.misalignment_rpy_rad);
  g.q_FS = rpy_quat(s.forearm.misalignment_rpy_rad);
  return g;
}

// Node box on the skin above the site (along the site's +z), turned with the sensor frame.
void node_box(std::ostringstream& x, const Eigen::Vector3d& p_site, const Eigen::Quaterniond& q_BS,
              double skin, const char* mat, int group, double scale) {
  const Eigen::Vector3d p = p_site + q_BS * Eigen::Vector3d(0, 0, skin + kNodeHalf.z());
  x << "      <geom type=\"box\" pos=\"" << v3(p) << "\" quat=\"" << q4(q_BS) << "\" size=\""
    << v3(scale * kNodeHalf) << "\" material=\"" << mat << "\" group=\"" << group << "\"/>\n";
}

void segment_bodies(std::ostringstream& x, const ArmGeometry& g, bool ghost) {
  const char* pre = ghost ? "est" : "true";
  const char* seg = ghost ? "ghost_segment" : "true_segment";
  const char* node = ghost ? "ghost_node" : "true_node";
  const char* hand = ghost ? "ghost_segment" : "true_hand";
  const int group = ghost ? 1 : 0;
  const double s = ghost ? kGhostScale : 1.0;
  x << "    <body name=\"" << pre << "_upper_arm\" mocap=\"true\">\n"
    << "      <geom type=\"capsule\" fromto=\"0 0 0 " << v3(g.p_elbow_U) << "\" size=\""
    << s * kUpperArmRadius << "\" material=\"" << seg << "\" group=\"" << group << "\"/>\n";
  node_box(x, g.p_node_U, g.q_US, kUpperArmRadius, node, group, s);
  x << "    </body>\n"
    << "    <body name=\"" << pre << "_forearm\" mocap=\"true\">\n"
    << "      <geom type=\"capsule\" fromto=\"" << v3(-g.p_F_elbow_F) << ' ' << v3(g.p_wrist_F)
    << "\" size=\"" << s * kForearmRadius << "\" material=\"" << seg << "\" group=\"" << group
    << "\"/>\n"
    << "      <geom type=\"box\" pos=\""
    << v3(g.p_wrist_F + Eigen::Vector3d(kHandHalf.x() + 0.5 * kForearmRadius, 0, 0)) << "\" size=\""
    << v3(s * kHandHalf) << "\" material=\"" << hand << "\" group=\"" << group << "\"/>\n";
  node_box(x, g.p_node_F, g.q_FS, kForearmRadius, node, group, s);
  x << "    </body>\n";
}

}  // namespace

std::string arm_view_mjcf(const models::ArmModel& arm, const models::SceneOptions& scene, int width,
                          int height, const RenderOptions& options) {
  check_size(width, height);
  const ArmGeometry g = arm_geometry(arm, scene);
  std::ostringstream x;
  x << std::setprecision(9);
  head(x, "armtwin_arm_view", width, height, options, kFloorZ, kFloorHalf, kAxesOrigin,
       kAxisLength);
  x << "    <geom type=\"sphere\" pos=\"" << v3(g.p_shoulder_W) << "\" size=\"" << kShoulderRadius
    << "\" material=\"shoulder\"/>\n";
  segment_bodies(x, g, false);
  segment_bodies(x, g, true);
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

ArmView::ArmView(const models::ArmModel& arm, const models::SceneOptions& scene, int width,
                 int height, const RenderOptions& options)
    : MocapView(arm_view_mjcf(arm, scene, width, height, options), "arm view of " + arm.source_path,
                options),
      arm_(arm),
      scene_(scene) {
  const ArmGeometry g = arm_geometry(arm, scene);
  p_shoulder_W_ = g.p_shoulder_W;
  p_elbow_U_ = g.p_elbow_U;
  p_F_elbow_F_ = g.p_F_elbow_F;
  q_SU_ = g.q_US.conjugate();
  q_SF_ = g.q_FS.conjugate();
  m_true_u_ = renderer_->mocap("true_upper_arm");
  m_true_f_ = renderer_->mocap("true_forearm");
  m_est_u_ = renderer_->mocap("est_upper_arm");
  m_est_f_ = renderer_->mocap("est_forearm");
}

ArmView::~ArmView() = default;

ArmPose ArmView::true_pose(const TruthSample& truth) const {
  if (truth.joint_count != static_cast<int>(arm_.joints.size()))
    throw std::invalid_argument("ArmView: truth sample k=" + std::to_string(truth.k) + " has " +
                                std::to_string(truth.joint_count) + " joint angles, the arm " +
                                std::to_string(arm_.joints.size()) + " (a rig truth?)");
  const std::span<const double> q(truth.q_joint.data(), truth.joint_count);
  return {models::fk_link(arm_, models::kUpperArmLink, q),
          models::fk_link(arm_, models::kForearmLink, q)};
}

ArmPose ArmView::estimated_pose(const EstimateQ& q_WS) const {
  ArmPose p;
  const Eigen::Quaterniond q_WU = (q_WS[0].normalized() * q_SU_).normalized();
  const Eigen::Quaterniond q_WF = (q_WS[1].normalized() * q_SF_).normalized();
  p.X_WU.linear() = q_WU.toRotationMatrix();
  p.X_WU.translation() = p_shoulder_W_;
  const Eigen::Vector3d p_elbow_W = p_shoulder_W_ + q_WU * p_elbow_U_;
  p.X_WF.linear() = q_WF.toRotationMatrix();
  p.X_WF.translation() = p_elbow_W + q_WF * p_F_elbow_F_;
  return p;
}

void ArmView::render(const TruthSample& truth, const EstimateQ* est, const Camera& camera,
                     Image& out) {
  const auto set = [&](int m, const Eigen::Isometry3d& X) {
    renderer_->set_pose(m, X.translation(), Eigen::Quaterniond(X.linear()));
  };
  const ArmPose t = true_pose(truth);
  set(m_true_u_, t.X_WU);
  set(m_true_f_, t.X_WF);
  if (est) {
    const ArmPose e = estimated_pose(*est);
    set(m_est_u_, e.X_WU);
    set(m_est_f_, e.X_WF);
  }
  renderer_->show_ghost(est != nullptr);
  renderer_->render(camera, time_label(truth), out);
}

// ---------------------------------------------------------------------------------------- rig

namespace {
constexpr double kRigFloorZ = -0.12;
}

std::string rig_view_mjcf(const models::RigParams& rig, const models::SceneOptions& scene,
                          int width, int height, const RenderOptions& options) {
  check_size(width, height);
  std::ostringstream x;
  x << std::setprecision(9);
  const double len = 0.06;
  head(x, "armtwin_rig_view", width, height, options, kRigFloorZ, 0.5,
       Eigen::Vector3d(-0.18, 0.14, kRigFloorZ + 0.003), len);
  // The turning axis as a thin grey rod through the platform centre.
  const Eigen::Vector3d a = Eigen::Vector3d::Unit(static_cast<int>(rig.axis));
  x << "    <geom type=\"capsule\" fromto=\"" << v3(-0.08 * a) << ' ' << v3(0.08 * a)
    << "\" size=\"0.004\" material=\"shoulder\"/>\n";
  const Eigen::Vector3d half = rig.platform_size_m / 2.0;
  const Eigen::Vector3d p_node[2] = {rig.upper_arm_node_m + scene.upper_arm.offset_m,
                                     rig.forearm_node_m + scene.forearm.offset_m};
  const Eigen::Quaterniond q_PS[2] = {rpy_quat(scene.upper_arm.misalignment_rpy_rad),
                                      rpy_quat(scene.forearm.misalignment_rpy_rad)};
  for (int ghost = 0; ghost < 2; ++ghost) {
    const double s = ghost ? 1.06 : 1.0;
    const int group = ghost;
    x << "    <body name=\"" << (ghost ? "est" : "true") << "_platform\" mocap=\"true\">\n"
      << "      <geom type=\"box\" size=\"" << v3(s * half) << "\" material=\""
      << (ghost ? "ghost_segment" : "platform") << "\" group=\"" << group << "\"/>\n";
    for (int n = 0; n < 2; ++n) {
      if (ghost && n == 1) continue;  // the forearm node has its own ghost body below
      x << "      <geom type=\"box\" pos=\"" << v3(p_node[n]) << "\" quat=\"" << q4(q_PS[n])
        << "\" size=\"" << v3(s * kNodeHalf) << "\" material=\""
        << (ghost ? "ghost_node" : "true_node") << "\" group=\"" << group << "\"/>\n";
    }
    x << "    </body>\n";
  }
  x << "    <body name=\"est_forearm_node\" mocap=\"true\">\n"
    << "      <geom type=\"box\" size=\"" << v3(1.06 * kNodeHalf)
    << "\" material=\"ghost_node\" group=\"1\"/>\n    </body>\n";
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

RigView::RigView(const models::RigParams& rig, const models::SceneOptions& scene, int width,
                 int height, const RenderOptions& options)
    : MocapView(rig_view_mjcf(rig, scene, width, height, options), "rig view", options),
      rig_(rig),
      scene_(scene) {
  q_SP_[0] = rpy_quat(scene.upper_arm.misalignment_rpy_rad).conjugate();
  q_SP_[1] = rpy_quat(scene.forearm.misalignment_rpy_rad).conjugate();
  p_node_P_[0] = rig.upper_arm_node_m + scene.upper_arm.offset_m;
  p_node_P_[1] = rig.forearm_node_m + scene.forearm.offset_m;
  m_true_ = renderer_->mocap("true_platform");
  m_est_ = renderer_->mocap("est_platform");
  m_est_node_ = renderer_->mocap("est_forearm_node");
}

RigView::~RigView() = default;

void RigView::render(const TruthSample& truth, const EstimateQ* est, const Camera& camera,
                     Image& out) {
  if (truth.joint_count != 1)
    throw std::invalid_argument("RigView: truth sample k=" + std::to_string(truth.k) + " has " +
                                std::to_string(truth.joint_count) +
                                " joint angles, the rig 1 (an arm truth?)");
  const Eigen::Vector3d axis = Eigen::Vector3d::Unit(static_cast<int>(rig_.axis));
  const Eigen::Quaterniond q_WP(Eigen::AngleAxisd(truth.q_joint[0], axis));
  renderer_->set_pose(m_true_, Eigen::Vector3d::Zero(), q_WP);
  if (est) {
    const Eigen::Quaterniond q_WP_est = (*est)[0].normalized() * q_SP_[0];
    renderer_->set_pose(m_est_, Eigen::Vector3d::Zero(), q_WP_est);
    // The forearm node's own estimate, drawn where the node truly is.
    renderer_->set_pose(m_est_node_, q_WP * p_node_P_[1], (*est)[1].normalized());
  }
  renderer_->show_ghost(est != nullptr);
  renderer_->render(camera, time_label(truth), out);
}

}  // namespace armtwin::sim::render
