#include "models/arm_model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace armtwin::models {
namespace {

Eigen::Isometry3d to_iso(const urdf::Pose& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  X.linear() = q.normalized().toRotationMatrix();
  return X;
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw ModelError(source + ": " + what);
}

}  // namespace

const JointSpec* ArmModel::find_joint(std::string_view name) const {
  for (const auto& j : all_joints)
    if (j.name == name) return &j;
  return nullptr;
}

const LinkSpec* ArmModel::find_link(std::string_view name) const {
  for (const auto& l : links)
    if (l.name == name) return &l;
  return nullptr;
}

int ArmModel::joint_index(std::string_view name) const {
  for (size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

ArmModel parse_arm_urdf(const std::string& urdf_xml, const std::string& source) {
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(urdf_xml);
  if (!urdf) fail(source, "not a valid URDF (urdfdom could not parse it)");
  auto root = urdf->getRoot();
  if (!root) fail(source, "URDF has no root link");

  ArmModel arm;
  arm.source_path = source;
  arm.root_link = root->name;

  // Depth-first over the tree so that all_joints is in chain order (parents before children).
  std::vector<urdf::LinkConstSharedPtr> stack{root};
  while (!stack.empty()) {
    auto link = stack.back();
    stack.pop_back();
    LinkSpec ls;
    ls.name = link->name;
    if (link->inertial) {
      ls.mass_kg = link->inertial->mass;
      ls.X_LC = to_iso(link->inertial->origin);
      const auto& in = *link->inertial;
      ls.inertia_C_kgm2 << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    }
    arm.links.push_back(ls);
    for (auto it = link->child_joints.rbegin(); it != link->child_joints.rend(); ++it) {
      const urdf::Joint& j = **it;
      JointSpec js;
      js.name = j.name;
      js.parent_link = j.parent_link_name;
      js.child_link = j.child_link_name;
      js.X_PJ = to_iso(j.parent_to_joint_origin_transform);
      js.axis_J = Eigen::Vector3d(j.axis.x, j.axis.y, j.axis.z);
      switch (j.type) {
        case urdf::Joint::REVOLUTE:
          js.type = JointType::kRevolute;
          if (!j.limits) fail(source, "joint '" + j.name + "' is revolute but has no <limit>");
          js.lower_rad = j.limits->lower;
          js.upper_rad = j.limits->upper;
          break;
        case urdf::Joint::CONTINUOUS:
          js.type = JointType::kContinuous;
          js.lower_rad = -std::numeric_limits<double>::infinity();
          js.upper_rad = std::numeric_limits<double>::infinity();
          break;
        case urdf::Joint::FIXED:
          js.type = JointType::kFixed;
          break;
        default:
          fail(source,
               "joint '" + j.name + "' has an unsupported type (only revolute, continuous, fixed)");
      }
      if (js.type != JointType::kFixed) {
        if (js.axis_J.norm() < 1e-9) fail(source, "joint '" + j.name + "' has a zero axis");
        js.axis_J.normalize();
      }
      arm.all_joints.push_back(js);
    }
    for (auto it = link->child_links.rbegin(); it != link->child_links.rend(); ++it)
      stack.push_back(*it);
  }
  // all_joints above is in DFS order of their parent link; keep it but sort children after parents.

  // The five required joints, each movable, in the documented order.
  for (std::string_view name : kArmJointNames) {
    const JointSpec* j = arm.find_joint(name);
    if (!j) fail(source, "missing required joint '" + std::string(name) + "'");
    if (j->type == JointType::kFixed)
      fail(source, "joint '" + std::string(name) + "' must be revolute or continuous, not fixed");
    if (j->type == JointType::kRevolute && !(j->lower_rad <= j->upper_rad))
      fail(source, "joint '" + std::string(name) + "' has lower limit above upper limit");
    arm.joints.push_back(*j);
  }
  for (std::string_view name : {kUpperArmLink, kForearmLink}) {
    const LinkSpec* l = arm.find_link(name);
    if (!l) fail(source, "missing required link '" + std::string(name) + "'");
    if (!l->has_inertial())
      fail(source, "link '" + std::string(name) + "' needs an <inertial> with a positive mass");
  }
  if (arm.find_joint("shoulder_rotation")->child_link != kUpperArmLink)
    fail(source, "joint 'shoulder_rotation' must have child link 'upper_arm'");
  if (arm.find_joint("forearm_pronation")->child_link != kForearmLink)
    fail(source, "joint 'forearm_pronation' must have child link 'forearm'");
  const JointSpec* wrist = arm.find_joint(kWristJoint);
  if (!wrist) fail(source, "missing required joint 'wrist' (its origin marks the wrist centre)");
  if (wrist->parent_link != kForearmLink) fail(source, "joint 'wrist' must have parent 'forearm'");

  // Segment summaries: lengths from the distal joints' origins.
  auto segment = [&](std::string_view link, const JointSpec& distal) {
    const LinkSpec* l = arm.find_link(link);
    SegmentSpec s;
    s.link = std::string(link);
    s.length_m = distal.X_PJ.translation().norm();
    s.mass_kg = l->mass_kg;
    s.com_m = l->X_LC.translation();
    s.inertia_kgm2 = l->X_LC.linear() * l->inertia_C_kgm2 * l->X_LC.linear().transpose();
    return s;
  };
  const JointSpec* elbow = arm.find_joint("elbow_flexion");
  if (elbow->parent_link != kUpperArmLink)
    fail(source, "joint 'elbow_flexion' must have parent link 'upper_arm'");
  arm.upper_arm = segment(kUpperArmLink, *elbow);
  arm.forearm = segment(kForearmLink, *wrist);
  if (arm.upper_arm.length_m <= 0.05 || arm.forearm.length_m <= 0.05)
    fail(source, "upper arm and forearm must each be longer than 5 cm (elbow / wrist origins)");
  return arm;
}

ArmModel load_arm_urdf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ModelError(path + ": cannot open the URDF file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_arm_urdf(ss.str(), path);
}

Eigen::Isometry3d fk_link(const ArmModel& arm, std::string_view link, std::span<const double> q) {
  if (q.size() != arm.joints.size())
    throw std::invalid_argument("fk_link: expected " + std::to_string(arm.joints.size()) +
                                " joint angles");
  // Walk from the link up to the root, then multiply root-to-link.
  std::vector<const JointSpec*> chain;
  std::string cur(link);
  if (!arm.find_link(cur)) throw std::invalid_argument("fk_link: no link '" + cur + "'");
  while (cur != arm.root_link) {
    const JointSpec* parent = nullptr;
    for (const auto& j : arm.all_joints)
      if (j.child_link == cur) parent = &j;
    if (!parent) throw std::invalid_argument("fk_link: link '" + cur + "' has no parent joint");
    chain.push_back(parent);
    cur = parent->parent_link;
  }
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
    const JointSpec& j = **it;
    X = X * j.X_PJ;
    if (j.type != JointType::kFixed) {
      const int i = arm.joint_index(j.name);
      const double angle = i >= 0 ? q[i] : 0.0;  // movable joints outside the five stay at 0
      X = X * Eigen::AngleAxisd(angle, j.axis_J);
    }
  }
  return X;
}

}  // namespace armtwin::models
