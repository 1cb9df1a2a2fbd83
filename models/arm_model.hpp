// The arm's anthropometry and joints, read once from a URDF (models/arm.urdf) with urdfdom.
//
// Required joints, in this order (ArmModel::joints keeps it; TruthSample::q_joint follows it):
//   shoulder_flexion    about -y of the shoulder frame: + raises the arm forward/up   [-90, 150]
//   deg shoulder_abduction  about +z (vertical in the zero pose): + swings the arm to the left
//                       (horizontal ab-/adduction; the paper's upper-arm yaw)        [-120, 120]
//                       deg
//   shoulder_rotation   about +x, the humerus: internal/external rotation (upper-arm roll) [-90,
//   110] elbow_flexion       about -y of the upper arm: + lifts the forearm                [0, 140]
//   deg forearm_pronation   about +x, the forearm: + turns the palm from down towards up  [-30,
//   180] deg
// Required links: "upper_arm" (child of shoulder_rotation), "forearm" (child of forearm_pronation),
// and a joint "wrist" (any type, usually fixed) whose origin in "forearm" is the wrist centre.
// Massless links between joints are allowed (they are merged when the MuJoCo scene is built).
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace armtwin::models {

// Thrown for a URDF that cannot be read or lacks what the arm needs; the message names the file.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

inline constexpr std::array<std::string_view, 5> kArmJointNames = {
    "shoulder_flexion", "shoulder_abduction", "shoulder_rotation", "elbow_flexion",
    "forearm_pronation"};
inline constexpr std::string_view kUpperArmLink = "upper_arm";
inline constexpr std::string_view kForearmLink = "forearm";
inline constexpr std::string_view kWristJoint = "wrist";

// Mass properties of one URDF link (all in the link frame).
struct LinkSpec {
  std::string name;
  double mass_kg = 0.0;
  Eigen::Isometry3d X_LC = Eigen::Isometry3d::Identity();    // inertial frame C in link frame L
  Eigen::Matrix3d inertia_C_kgm2 = Eigen::Matrix3d::Zero();  // about the COM, in frame C
  bool has_inertial() const { return mass_kg > 0.0; }
};

enum class JointType { kRevolute, kContinuous, kFixed };

struct JointSpec {
  std::string name;
  JointType type = JointType::kRevolute;
  std::string parent_link, child_link;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  // joint frame in the parent link frame
  Eigen::Vector3d axis_J = Eigen::Vector3d::UnitX();       // unit axis in the joint frame
  double lower_rad = 0.0, upper_rad = 0.0;                 // limits (continuous: +-inf)
};

// One arm segment as the scene and the docs need it.
struct SegmentSpec {
  std::string link;       // URDF link name
  double length_m = 0.0;  // proximal joint to distal joint along the bone (x)
  double mass_kg = 0.0;
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();         // COM in the segment frame
  Eigen::Matrix3d inertia_kgm2 = Eigen::Matrix3d::Zero();  // about the COM, segment axes
};

struct ArmModel {
  std::string source_path;            // file it came from (for error messages)
  std::string root_link;              // the fixed shoulder/torso link (welded to the world)
  std::vector<LinkSpec> links;        // every link of the URDF
  std::vector<JointSpec> all_joints;  // every joint of the URDF (tree order)
  std::vector<JointSpec> joints;      // the five required joints, in kArmJointNames order
  SegmentSpec upper_arm, forearm;

  const JointSpec* find_joint(std::string_view name) const;  // in all_joints; nullptr if absent
  const LinkSpec* find_link(std::string_view name) const;
  // Index of a required joint in `joints` (= column in TruthSample::q_joint), or -1.
  int joint_index(std::string_view name) const;
};

// Parses and checks a URDF file; throws ModelError naming the file and what is missing.
ArmModel load_arm_urdf(const std::string& path);
// Same from URDF text; `source_name` is used in error messages.
ArmModel parse_arm_urdf(const std::string& urdf_xml, const std::string& source_name);

// Independent forward kinematics (a chain product of the URDF origins and axes, not MuJoCo):
// pose of `link` in the root (= world) frame for joint angles q (in `joints` order; q.size() == 5).
Eigen::Isometry3d fk_link(const ArmModel& arm, std::string_view link, std::span<const double> q);

}  // namespace armtwin::models
