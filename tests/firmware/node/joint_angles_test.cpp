#include "firmware/node/joint_angles.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace armtwin::firmware::node {
namespace {

constexpr double kDeg = M_PI / 180.0;

// z-y-x Euler angles of a rotation, computed in double with Eigen (independent of the firmware).
fusion::EulerAngles<float> rpy_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return {static_cast<float>(std::atan2(R(2, 1), R(2, 2))), static_cast<float>(std::asin(-R(2, 0))),
          static_cast<float>(std::atan2(R(1, 0), R(0, 0)))};
}

Eigen::Quaterniond rx(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitX()));
}
Eigen::Quaterniond ry(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()));
}
Eigen::Quaterniond rz(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
}

// The joint angles the node computes from the Euler angles of q_WU and q_WF.
JointAngles joint_angles_of(const Eigen::Quaterniond& q_WU, const Eigen::Quaterniond& q_WF) {
  return joint_angles(rpy_of(q_WU), rpy_of(q_WF));
}

// The relative method's angles a, b, c are the expected ones [rad] within `tol`.
void expect_relative(const JointAngles& j, double a, double b, double c, double tol) {
  EXPECT_NEAR(j.relative_rad[0], a, tol);
  EXPECT_NEAR(j.relative_rad[1], b, tol);
  EXPECT_NEAR(j.relative_rad[2], c, tol);
}

TEST(JointAngles, GivenALevelUpperArmWhenTheForearmPitches30degThenBothMethodsGive30deg) {
  const auto q_WU = rz(20 * kDeg);
  const auto q_WF = q_WU * ry(30 * kDeg);
  const JointAngles j = joint_angles_of(q_WU, q_WF);
  expect_relative(j, 0.0, 30 * kDeg, 0.0, 1e-5);
  EXPECT_NEAR(j.paper_rad[1], 30 * kDeg, 1e-5);
  EXPECT_NEAR(j.paper_rad[2], 0.0, 1e-5);
}

TEST(JointAngles,
     GivenAnUpperArmRolled90degWhenTheElbowFlexes30degThenOnlyTheRelativeMethodIsRight) {
  // The elbow turns about the upper arm's own y axis, which now points up.
  const auto q_WU = rx(90 * kDeg);
  const auto q_WF = q_WU * ry(30 * kDeg);
  const JointAngles j = joint_angles_of(q_WU, q_WF);
  expect_relative(j, 0.0, 30 * kDeg, 0.0, 1e-5);
  // By hand: the forearm's long axis swings in the horizontal plane, so the forearm's yaw changes
  // by -30 deg and its pitch stays 0: the paper's difference sees no flexion in pitch.
  EXPECT_NEAR(j.paper_rad[1], 0.0, 1e-5);
  EXPECT_NEAR(std::abs(j.paper_rad[2]), 30 * kDeg, 1e-5);
}

TEST(JointAngles, GivenPronationAboutTheForearmAxisWhenComputedThenTheRelativeRollCarriesIt) {
  const auto q_WU = rz(-40 * kDeg) * ry(10 * kDeg);
  const auto q_WF = q_WU * ry(45 * kDeg) * rx(70 * kDeg);
  const JointAngles j = joint_angles_of(q_WU, q_WF);
  expect_relative(j, 70 * kDeg, 45 * kDeg, 0.0, 1e-5);
}

TEST(JointAngles, GivenFlexionBeyond90degWithCarryingAngleWhenComputedThenAllThreeAreRecovered) {
  // The middle angle of the decomposition is the carrying angle, so 120 deg of flexion is far
  // from its singularity.
  const auto q_WU = rz(15 * kDeg) * rx(-30 * kDeg);
  const auto q_WF = q_WU * ry(-120 * kDeg) * rz(10 * kDeg) * rx(-20 * kDeg);
  const JointAngles j = joint_angles_of(q_WU, q_WF);
  expect_relative(j, -20 * kDeg, -120 * kDeg, 10 * kDeg, 2e-5);
}

}  // namespace
}  // namespace armtwin::firmware::node
