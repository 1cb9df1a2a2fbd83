// MuJoCo scenes (MJCF text) derived from the arm URDF, and the stepper rig; loading MJCF from
// memory.
//
// Every scene has two IMU sites, "imu_upper_arm" and "imu_forearm" (site frame = sensor frame S),
// each carrying MuJoCo sensors named "<site>_gyro", "<site>_acc", "<site>_quat", "<site>_pos",
// "<site>_vel" (velocimeter) and "<site>_mag" used by the tests to cross-check the truth.
// Every hinge joint gets a motor actuator named "<joint>_motor" (gear 1, torque in N m).
#pragma once

#include "models/arm_model.hpp"

#include <mujoco/mujoco.h>
#include <Eigen/Core>

#include <memory>
#include <string>

namespace armtwin::models {

inline constexpr const char* kSiteUpperArm = "imu_upper_arm";
inline constexpr const char* kSiteForearm = "imu_forearm";
inline constexpr const char* kRigJoint = "rig_axis";

// How a node sits on its segment. The default puts S = segment frame, 3 cm proximal to the distal
// joint (elbow for the upper arm, wrist for the forearm), on the bone axis.
struct NodeMount {
  double proximal_offset_m = 0.03;  // distance from the distal joint towards the proximal one [m]
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // extra offset in the segment frame [m]
  Eigen::Vector3d misalignment_rpy_rad = Eigen::Vector3d::Zero();  // S in segment, z-y-x [rad]
};

struct SceneOptions {
  NodeMount upper_arm, forearm;   // on the rig: proximal_offset_m unused, offset_m is added
  double physics_dt_s = 0.25e-3;  // MuJoCo timestep [s]
  double gravity_m_s2 = 9.80665;  // along -z of W
  Eigen::Vector3d magnetic_W_uT{-2.58, 33.95, -37.01};  // opt.magnetic (for the mag sensors) [uT]
  bool with_sensors = true;                             // emit the MuJoCo cross-check sensors
  // Armature on every arm joint [kg m^2]. At 90 deg abduction the flexion and rotation axes of
  // the shoulder line up and the joint-space mass matrix turns singular; this small rotor-like
  // inertia (0.2 % of the upper arm's ~0.05 kg m^2 about the shoulder) keeps it invertible.
  double arm_joint_armature_kgm2 = 1e-4;
};

enum class RigAxis { kX = 0, kY = 1, kZ = 2 };  // axis of W the platform turns about

struct StepperParams {
  double full_step_deg = 1.8;          // full step angle [deg]
  int microsteps = 16;                 // microsteps per full step [-]
  int rotor_teeth = 50;                // N_r: torque law period is 4 full steps [-]
  double holding_torque_Nm = 0.40;     // T_hold; small-signal stiffness = T_hold * N_r [N m]
  double rotor_inertia_kgm2 = 5.7e-6;  // rotor inertia (NEMA 17 class) [kg m^2]
  double damping_Nms = 0.005;          // viscous damping at the shaft [N m s/rad]
  double microstep_rad() const;        // full_step / microsteps [rad]
  double stiffness_Nm_per_rad() const { return holding_torque_Nm * rotor_teeth; }
  // Motor torque for shaft angle theta and commanded angle theta_cmd [N m].
  double torque_Nm(double theta_rad, double theta_cmd_rad) const;
};

struct RigParams {
  RigAxis axis = RigAxis::kZ;
  double platform_mass_kg = 0.25;                     // platform plus both nodes [kg]
  Eigen::Vector3d platform_size_m{0.20, 0.08, 0.01};  // box, centred on the axis [m]
  double platform_inertia_kgm2 = 0.0;  // about the axis; <= 0: from mass and box [kg m^2]
  Eigen::Vector3d upper_arm_node_m{-0.05, 0.0, 0.008};  // node positions on the platform [m]
  Eigen::Vector3d forearm_node_m{0.05, 0.0, 0.008};
  StepperParams stepper;
  double axis_inertia_kgm2() const;  // platform inertia about the turning axis [kg m^2]
};

std::string arm_scene_mjcf(const ArmModel& arm, const SceneOptions& options);
std::string rig_scene_mjcf(const RigParams& rig, const SceneOptions& options);

struct MjModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct MjDataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

// Compiles MJCF text through an in-memory VFS; throws ModelError with MuJoCo's message.
MjModelPtr load_mjcf_string(const std::string& mjcf, const std::string& name_for_errors = "scene");
inline MjDataPtr make_data(const mjModel* m) {
  return MjDataPtr(mj_makeData(m));
}

}  // namespace armtwin::models
