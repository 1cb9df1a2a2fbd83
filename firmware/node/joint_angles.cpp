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
  // R = Ry(b) Rz(c) Rx(a) has R10 = sin c, R00 = cos b cos c, R20 = -sin b cos c,
  // R11 = cos c cos a, R12 = -cos c sin a.
  const fusion::Quat<float>& q = j.q_UF;
  const float r10 = 2.0f * (q.x * q.y + q.w * q.z);
  const float r00 = 1.0f - 2.0f * (q.y * q.y + q.z * q.z);
  const float r20 = 2.0f * (q.x * q.z - q.w * q.y);
  const float r11 = 1.0f - 2.0f * (q.x * q.x + q.z * q.z);
  const float r12 = 2.0f * (q.y * q.z - q.w * q.x);
  j.relative_rad[0] = pm::atan2(-r12, r11);
  j.relative_rad[1] = pm::atan2(-r20, r00);
  j.relative_rad[2] = pm::asin(r10);
  return j;
}

}  // namespace armtwin::firmware::node
