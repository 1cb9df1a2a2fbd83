// Joint angles of the elbow/forearm from the two nodes, computed two ways.
#pragma once

#include "fusion/quaternion.hpp"

namespace armtwin::firmware::node {

struct JointAngles {
  // The paper's way: forearm minus upper-arm Euler angles (roll, pitch, yaw), each wrapped to
  // +-pi. Correct only while the upper arm is level with zero roll.
  float paper_rad[3] = {};
  // Anatomically: the relative rotation q_UF = q_WU^-1 * q_WF between the segments, decomposed
  // q_UF = Ry(b) Rz(c) Rx(a) (the ISB elbow order in our segment axes): b about the upper arm's
  // y axis = the elbow's hinge (models/arm.urdf: flexion = -b), c about z = carrying angle,
  // a about the forearm's long axis x = pronation/supination. Singular only at c = +-90 deg,
  // which an elbow never reaches, so flexion through 90 deg and beyond is well defined.
  float relative_rad[3] = {};  // a, b, c
  fusion::Quat<float> q_UF{};
};

// Euler angles [rad] are z-y-x of q_WS (README "Frames and units"); nodes mounted without
// misalignment, so S = segment frame.
JointAngles joint_angles(const fusion::EulerAngles<float>& rpy_U,
                         const fusion::EulerAngles<float>& rpy_F);

}  // namespace armtwin::firmware::node
