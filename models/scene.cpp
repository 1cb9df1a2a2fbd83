#include "models/scene.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <numbers>
#include <sstream>
#include <vector>

namespace armtwin::models {
namespace {

// Shortest round-trip text of a double, so the MJCF carries the URDF values exactly.
std::string num(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v == 0.0 ? 0.0 : v);
  return std::string(buf, r.ptr);
}
std::string vec(const Eigen::Vector3d& v) {
  return num(v.x()) + " " + num(v.y()) + " " + num(v.z());
}
std::string quat(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
Eigen::Matrix3d rpy_matrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

void option_block(std::ostringstream& x, const SceneOptions& o) {
  x << "  <compiler angle=\"radian\" inertiafromgeom=\"false\"/>\n";
  x << "  <option timestep=\"" << num(o.physics_dt_s) << "\" gravity=\"0 0 " << num(-o.gravity_m_s2)
    << "\" magnetic=\"" << vec(o.magnetic_W_uT) << "\" integrator=\"Euler\">\n"
    << "    <flag contact=\"disable\"/>\n  </option>\n";
}

void sensor_block(std::ostringstream& x, const SceneOptions& o) {
  if (!o.with_sensors) return;
  x << "  <sensor>\n";
  for (const char* s : {kSiteUpperArm, kSiteForearm}) {
    const std::string n(s);
    x << "    <gyro name=\"" << n << "_gyro\" site=\"" << n << "\"/>\n"
      << "    <accelerometer name=\"" << n << "_acc\" site=\"" << n << "\"/>\n"
      << "    <velocimeter name=\"" << n << "_vel\" site=\"" << n << "\"/>\n"
      << "    <magnetometer name=\"" << n << "_mag\" site=\"" << n << "\"/>\n"
      << "    <framequat name=\"" << n << "_quat\" objtype=\"site\" objname=\"" << n << "\"/>\n"
      << "    <framepos name=\"" << n << "_pos\" objtype=\"site\" objname=\"" << n << "\"/>\n";
  }
  x << "  </sensor>\n";
}

void site(std::ostringstream& x, const std::string& indent, const char* name,
          const Eigen::Vector3d& pos, const Eigen::Vector3d& rpy) {
  x << indent << "<site name=\"" << name << "\" pos=\"" << vec(pos) << "\" quat=\""
    << quat(rpy_matrix(rpy))
    << "\" size=\"0.012 0.008 0.004\" type=\"box\" rgba=\"0.1 0.6 0.1 1\"/>\n";
}

// A joint of the URDF chain collected on the way to the next body that has mass.
struct PendingJoint {
  const JointSpec* spec;
  Eigen::Isometry3d X_BJ;  // joint frame relative to the last emitted body (zero pose)
};

struct ArmEmitter {
  const ArmModel& arm;
  const SceneOptions& opt;
  std::ostringstream& x;

  // "FILE:LINE: " of an element of the URDF.
  std::string at(int line) const {
    return arm.source_path + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": ";
  }

  std::vector<const JointSpec*> children(const std::string& link) const {
    std::vector<const JointSpec*> out;
    for (const auto& j : arm.all_joints)
      if (j.parent_link == link) out.push_back(&j);
    return out;
  }

  // Site of a node: proximal_offset back from the distal joint, plus the extra offset.
  void node_site(const std::string& link, const std::string& indent) {
    const bool ua = link == kUpperArmLink;
    const JointSpec* distal = arm.find_joint(ua ? "elbow_flexion" : std::string(kWristJoint));
    const NodeMount& m = ua ? opt.upper_arm : opt.forearm;
    const Eigen::Vector3d p = distal->X_PJ.translation();
    const Eigen::Vector3d pos = p - m.proximal_offset_m * p.normalized() + m.offset_m;
    site(x, indent, ua ? kSiteUpperArm : kSiteForearm, pos, m.misalignment_rpy_rad);
  }

  void body(const std::string& link, const Eigen::Isometry3d& X_PB,
            const std::vector<PendingJoint>& pending, int depth) {
    const std::string ind(2 * depth, ' ');
    const LinkSpec* l = arm.find_link(link);
    x << ind << "<body name=\"" << link << "\" pos=\"" << vec(X_PB.translation()) << "\" quat=\""
      << quat(X_PB.linear()) << "\">\n";
    // Inertia about the COM in link axes (MJCF fullinertia cannot be combined with a quat).
    const Eigen::Matrix3d I = l->X_LC.linear() * l->inertia_C_kgm2 * l->X_LC.linear().transpose();
    x << ind << "  <inertial pos=\"" << vec(l->X_LC.translation()) << "\" mass=\""
      << num(l->mass_kg) << "\" fullinertia=\"" << num(I(0, 0)) << " " << num(I(1, 1)) << " "
      << num(I(2, 2)) << " " << num(I(0, 1)) << " " << num(I(0, 2)) << " " << num(I(1, 2))
      << "\"/>\n";
    // Joints merged into this body: anchor and axis in this body's frame (MuJoCo applies a body's
    // joints in order, which equals the URDF chain of massless links).
    const Eigen::Isometry3d X_BP = X_PB.inverse();
    for (const auto& pj : pending) {
      const Eigen::Isometry3d X = X_BP * pj.X_BJ;
      const JointSpec& j = *pj.spec;
      x << ind << "  <joint name=\"" << j.name << "\" type=\"hinge\" pos=\"" << vec(X.translation())
        << "\" axis=\"" << vec(X.linear() * j.axis_J) << "\"";
      if (j.type == JointType::kRevolute)
        x << " range=\"" << num(j.lower_rad) << " " << num(j.upper_rad) << "\"";
      // Limits are enforced by motion validation, not by constraint forces in the physics.
      x << " armature=\"" << num(opt.arm_joint_armature_kgm2) << "\" limited=\"false\"/>\n";
    }
    // Visual capsule along the segment to its distal joint.
    for (const JointSpec* c : children(link)) {
      const Eigen::Vector3d p = c->X_PJ.translation();
      if (p.norm() > 1e-6)
        x << ind << "  <geom type=\"capsule\" fromto=\"0 0 0 " << vec(p)
          << "\" size=\"0.03\" contype=\"0\" conaffinity=\"0\" rgba=\"0.8 0.7 0.6 1\"/>\n";
    }
    if (children(link).empty() || (link != kUpperArmLink && link != kForearmLink)) {
      x << ind << "  <geom type=\"box\" pos=\"" << vec(l->X_LC.translation())
        << "\" size=\"0.04 0.04 0.012\" contype=\"0\" conaffinity=\"0\" rgba=\"0.8 0.7 0.6 1\"/>\n";
    }
    if (link == kUpperArmLink || link == kForearmLink) node_site(link, ind + "  ");
    for (const JointSpec* c : children(link))
      follow(*c, Eigen::Isometry3d::Identity(), {}, depth + 1);
    x << ind << "</body>\n";
  }

  // Follows joint j whose parent link sits at X_BL in the last emitted body.
  void follow(const JointSpec& j, const Eigen::Isometry3d& X_BL, std::vector<PendingJoint> pending,
              int depth) {
    const Eigen::Isometry3d X_BC = X_BL * j.X_PJ;  // child link frame = joint frame (URDF)
    if (j.type != JointType::kFixed) pending.push_back({&j, X_BC});
    const LinkSpec* child = arm.find_link(j.child_link);
    if (child->has_inertial()) {
      body(child->name, X_BC, pending, depth);
      return;
    }
    const auto next = children(child->name);
    if (next.empty()) {
      if (!pending.empty())
        throw ModelError(at(pending.back().spec->line) + "joint '" + pending.back().spec->name +
                         "': moves only massless links (give link '" + child->name +
                         "' an <inertial>)");
      return;
    }
    if (next.size() > 1)
      throw ModelError(at(child->line) + "link '" + child->name +
                       "': massless but has several child joints; give it an <inertial>");
    follow(*next.front(), X_BC, std::move(pending), depth);
  }
};

}  // namespace

double StepperParams::microstep_rad() const {
  return full_step_deg * std::numbers::pi / 180.0 / microsteps;
}

double StepperParams::torque_Nm(double theta_rad, double theta_cmd_rad) const {
  return -holding_torque_Nm * std::sin(rotor_teeth * (theta_rad - theta_cmd_rad));
}

namespace {
Eigen::Vector3d box_inertia(double m, const Eigen::Vector3d& s) {
  return Eigen::Vector3d(m * (s.y() * s.y() + s.z() * s.z()) / 12.0,
                         m * (s.x() * s.x() + s.z() * s.z()) / 12.0,
                         m * (s.x() * s.x() + s.y() * s.y()) / 12.0);
}
}  // namespace

double RigParams::axis_inertia_kgm2() const {
  if (platform_inertia_kgm2 > 0.0) return platform_inertia_kgm2;
  return box_inertia(platform_mass_kg, platform_size_m)(static_cast<int>(axis));
}

std::string arm_scene_mjcf(const ArmModel& arm, const SceneOptions& options) {
  std::ostringstream x;
  x << "<mujoco model=\"armtwin_arm\">\n";
  x << "  <!-- generated from " << arm.source_path << " by armtwin::models::arm_scene_mjcf -->\n";
  option_block(x, options);
  x << "  <worldbody>\n";
  x << "    <light pos=\"0 -1 2\" dir=\"0 0.5 -1\"/>\n";
  x << "    <geom type=\"sphere\" size=\"0.05\" contype=\"0\" conaffinity=\"0\" "
       "rgba=\"0.5 0.5 0.5 1\"/>\n";
  ArmEmitter e{arm, options, x};
  for (const JointSpec* c : e.children(arm.root_link))
    e.follow(*c, Eigen::Isometry3d::Identity(), {}, 2);
  x << "  </worldbody>\n  <actuator>\n";
  for (const auto& j : arm.all_joints)
    if (j.type != JointType::kFixed)
      x << "    <motor name=\"" << j.name << "_motor\" joint=\"" << j.name
        << "\" gear=\"1\" ctrllimited=\"false\"/>\n";
  x << "  </actuator>\n";
  sensor_block(x, options);
  x << "</mujoco>\n";
  return x.str();
}

std::string rig_scene_mjcf(const RigParams& rig, const SceneOptions& options) {
  const int ax = static_cast<int>(rig.axis);
  Eigen::Vector3d inertia = box_inertia(rig.platform_mass_kg, rig.platform_size_m);
  if (rig.platform_inertia_kgm2 > 0.0) inertia(ax) = rig.platform_inertia_kgm2;
  std::ostringstream x;
  x << "<mujoco model=\"armtwin_rig\">\n";
  x << "  <!-- stepper rig, generated by armtwin::models::rig_scene_mjcf -->\n";
  option_block(x, options);
  x << "  <worldbody>\n    <light pos=\"0 -1 2\" dir=\"0 0.5 -1\"/>\n";
  x << "    <body name=\"platform\" pos=\"0 0 0\">\n";
  x << "      <inertial pos=\"0 0 0\" mass=\"" << num(rig.platform_mass_kg) << "\" diaginertia=\""
    << vec(inertia) << "\"/>\n";
  // Rotor inertia as armature and the shaft's viscous damping on the hinge (direct drive).
  x << "      <joint name=\"" << kRigJoint << "\" type=\"hinge\" pos=\"0 0 0\" axis=\""
    << vec(Eigen::Vector3d::Unit(ax)) << "\" armature=\"" << num(rig.stepper.rotor_inertia_kgm2)
    << "\" damping=\"" << num(rig.stepper.damping_Nms) << "\" limited=\"false\"/>\n";
  x << "      <geom type=\"box\" size=\"" << vec(rig.platform_size_m / 2.0)
    << "\" contype=\"0\" conaffinity=\"0\" rgba=\"0.6 0.6 0.7 1\"/>\n";
  site(x, "      ", kSiteUpperArm, rig.upper_arm_node_m + options.upper_arm.offset_m,
       options.upper_arm.misalignment_rpy_rad);
  site(x, "      ", kSiteForearm, rig.forearm_node_m + options.forearm.offset_m,
       options.forearm.misalignment_rpy_rad);
  x << "    </body>\n  </worldbody>\n  <actuator>\n";
  x << "    <motor name=\"" << kRigJoint << "_motor\" joint=\"" << kRigJoint
    << "\" gear=\"1\" ctrllimited=\"false\"/>\n  </actuator>\n";
  sensor_block(x, options);
  x << "</mujoco>\n";
  return x.str();
}

MjModelPtr load_mjcf_string(const std::string& mjcf, const std::string& name_for_errors) {
  // mjVFS is ~2 MB: keep it off the stack.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* fname = "armtwin_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), fname, static_cast<int>(mjcf.size())) != 0)
    throw ModelError(name_for_errors + ": cannot create the in-memory MJCF file");
  const int idx = mj_findFileVFS(vfs.get(), fname);
  std::memcpy(vfs->filedata[idx], mjcf.data(), mjcf.size());
  char err[1024] = {0};
  mjModel* m = mj_loadXML(fname, vfs.get(), err, sizeof err);
  mj_deleteVFS(vfs.get());
  if (!m) throw ModelError(name_for_errors + ": MuJoCo rejected the generated scene: " + err);
  return MjModelPtr(m);
}

}  // namespace armtwin::models
