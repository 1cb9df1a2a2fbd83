#include "firmware/node/joint_angles.hpp"

namespace armtwin::firmware::node {

JointAngles joint_angles(const fusion::EulerAngles<float>& rpy_U,
                         const fusion::EulerAngles<float>& rpy_F) {
  namespace pm = fusion::pm;
  JointAngles j;
  j.paper_rad[0] = pm::wrapPi(rpy_F.roll_rad - rpy_U.roll_rad);
  j.paper_rad[1] = pm::wrapPi(rpy_F.pitch_rad - rpy_U.pitch_rad);
  j.paper_rad[2] = pm::wrapPi(rpy_F.yaw_rad - rpy_U.yaw_rad);
  const fusion::Quat<float> q_WU = fusion::fromEuler(rpy_U);
  const fusion::Quat<float> q_WF = fusion::fromEuler(rpy_F);
  j.q_UF = fusion::normalized(fusion::multiply(fusion::conjugate(q_WU), q_WF));
  const fusion::EulerAngles<float> rel = fusion::toEuler(j.q_UF);
  j.relative_rad[0] = rel.roll_rad;
  j.relative_rad[1] = rel.pitch_rad;
  j.relative_rad[2] = rel.yaw_rad;
  return j;
}

}  // namespace armtwin::firmware::node
