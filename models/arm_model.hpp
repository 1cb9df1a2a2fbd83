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
//
// Physical bounds (docs/truth.md, "The arm URDF"): every <inertial> holds a mass in
// [kMinLinkMass_kg, kMaxLinkMass_kg], a positive definite inertia whose principal moments satisfy
// the triangle inequality and whose radii of gyration lie in [kMinGyration_m, kMaxGyration_m];
// every origin is finite and within kMaxOrigin_m of its frame; revolute limits lie within
// +-kMaxJointLimit_rad. Errors read "FILE:LINE: link 'forearm': <mass value="-1">: why".
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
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

// A link with mass is a body segment: a human arm's weigh 0.3 to 5 kg (Winter Table 4.1: hand
// 0.6 %, forearm 1.6 %, upper arm 2.8 % of body mass), an IMU node a few grams; 50 kg is ten times
// the upper arm of a 180 kg subject. A massless link leaves out its <inertial>.
inline constexpr double kMinLinkMass_kg = 1e-3;
inline constexpr double kMaxLinkMass_kg = 50.0;
// Radius of gyration sqrt(I / m) about each principal axis: arm segments have 3 to 11 cm; 1 mm is a
// 3 mm thin rod's long axis, 1 m a body far larger than an arm.
inline constexpr double kMinGyration_m = 1e-3;
inline constexpr double kMaxGyration_m = 1.0;
// Joint origins (segment lengths) and centres of mass: an arm segment is shorter than 1 m.
inline constexpr double kMaxOrigin_m = 1.0;
// A revolute joint's limits: one turn either way (more is a continuous joint).
inline constexpr double kMaxJointLimit_rad = 6.283185307179586;
// A URDF file's size: the arm's is 6 kB; a mesh-free robot of hundreds of links stays below 1 MiB.
inline constexpr std::size_t kMaxUrdfBytes = 4u << 20;

// Mass properties of one URDF link (all in the link frame).
struct LinkSpec {
  std::string name;
  double mass_kg = 0.0;
  Eigen::Isometry3d X_LC = Eigen::Isometry3d::Identity();    // inertial frame C in link frame L
  Eigen::Matrix3d inertia_C_kgm2 = Eigen::Matrix3d::Zero();  // about the COM, in frame C
  int line = 0;  // of its <link> element in the URDF (0: not known)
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
  int line = 0;  // of its <joint> element in the URDF (0: not known)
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

// Parses and checks a URDF file; throws ModelError naming the file, the line, the link or joint
// and what is wrong or missing.
ArmModel load_arm_urdf(const std::string& path);
// Same from URDF text; `source_name` is used in error messages.
ArmModel parse_arm_urdf(const std::string& urdf_xml, const std::string& source_name);

// Independent forward kinematics (a chain product of the URDF origins and axes, not MuJoCo):
// pose of `link` in the root (= world) frame for joint angles q (in `joints` order; q.size() == 5).
Eigen::Isometry3d fk_link(const ArmModel& arm, std::string_view link, std::span<const double> q);

}  // namespace armtwin::models
