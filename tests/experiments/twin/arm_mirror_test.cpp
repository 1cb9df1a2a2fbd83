#include "experiments/twin/arm_mirror.hpp"

#include "models/arm_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace armtwin::experiments::twin {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

models::ArmModel arm() {
  return models::load_arm_urdf("models/arm.urdf");
}

// The node attitudes of a pose, from fk_link (independent of MuJoCo) and the default mounts
// (sensor frame = segment frame).
std::array<Eigen::Quaterniond, 2> node_attitudes(const models::ArmModel& a,
                                                 const std::array<double, 5>& q) {
  const std::span<const double> s(q.data(), q.size());
  return {Eigen::Quaterniond(models::fk_link(a, models::kUpperArmLink, s).linear()),
          Eigen::Quaterniond(models::fk_link(a, models::kForearmLink, s).linear())};
}

TEST(ArmMirror, GivenTheAttitudesOfAKnownPose_WhenSolvedFromTheZeroPose_ThenThePoseIsRecovered) {
  // GIVEN a pose within the joint limits, away from the shoulder's gimbal (abduction 90 deg)
  const models::ArmModel a = arm();
  const std::array<double, 5> q_true = {30 * kDeg, 20 * kDeg, -15 * kDeg, 70 * kDeg, 40 * kDeg};
  const auto q_WS = node_attitudes(a, q_true);
  // WHEN
  ArmMirror mirror(a, models::SceneOptions{});
  const MirrorSolution s = mirror.solve(q_WS[0], q_WS[1]);
  // THEN every joint within 1e-6 rad, both residuals ~0, in a few iterations
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(s.q_joint[i], q_true[i], 1e-6) << i;
  EXPECT_LT(s.residual_rad[0], 1e-8);
  EXPECT_LT(s.residual_rad[1], 1e-8);
  EXPECT_LT(s.iterations, 12);
}

TEST(ArmMirror, GivenAMovingArm_WhenTracked_ThenEachFrameNeedsFewIterations) {
  const models::ArmModel a = arm();
  ArmMirror mirror(a, models::SceneOptions{});
  int worst_iterations = 0;
  double worst_error = 0.0;
  for (int k = 0; k <= 200; ++k) {
    // GIVEN a smooth sweep of every joint, 5 ms apart
    const double t = 0.005 * k;
    const std::array<double, 5> q = {40 * kDeg * std::sin(t), 30 * kDeg * std::sin(1.3 * t),
                                     20 * kDeg * std::cos(0.7 * t), (60 + 50 * std::sin(t)) * kDeg,
                                     60 * kDeg * std::sin(0.9 * t)};
    const auto q_WS = node_attitudes(a, q);
    // WHEN
    const MirrorSolution s = mirror.solve(q_WS[0], q_WS[1]);
    if (k > 0) worst_iterations = std::max(worst_iterations, s.iterations);
    for (int i = 0; i < 5; ++i) worst_error = std::max(worst_error, std::fabs(s.q_joint[i] - q[i]));
  }
  // THEN
  EXPECT_LT(worst_error, 1e-6);
  EXPECT_LE(worst_iterations, 6);
}

TEST(ArmMirror, GivenACarryingAngleTheArmCannotMake_WhenSolved_ThenItStaysInTheResidual) {
  // GIVEN the forearm turned 10 deg about the upper arm's z (a carrying angle the hinge lacks)
  const models::ArmModel a = arm();
  const std::array<double, 5> q = {0, 0, 0, 50 * kDeg, 0};
  auto q_WS = node_attitudes(a, q);
  q_WS[1] = Eigen::Quaterniond(Eigen::AngleAxisd(10 * kDeg, Eigen::Vector3d::UnitZ())) * q_WS[1];
  // WHEN
  ArmMirror mirror(a, models::SceneOptions{});
  const MirrorSolution s = mirror.solve(q_WS[0], q_WS[1]);
  // THEN the elbow is still found, and the 10 deg are shared out as residual, not lost silently
  EXPECT_NEAR(s.q_joint[3], 50 * kDeg, 3 * kDeg);
  EXPECT_GT(s.residual_rad[0] + s.residual_rad[1], 4 * kDeg);
  EXPECT_LT(s.residual_rad[0] + s.residual_rad[1], 10.5 * kDeg);
}

TEST(ArmMirror, GivenASolution_WhenTurnedIntoAPoseSample_ThenItsNodesAreWhereTheSitesAre) {
  const models::ArmModel a = arm();
  ArmMirror mirror(a, models::SceneOptions{});
  MirrorSolution s;
  s.q_joint = {10 * kDeg, 0, 0, 90 * kDeg, 0};
  const sim::TruthSample p = mirror.pose_sample(s, 3, 7'000'000);
  const auto q_WS = node_attitudes(a, s.q_joint);
  EXPECT_EQ(p.k, 3);
  EXPECT_EQ(p.t_ns, 7'000'000);
  EXPECT_EQ(p.joint_count, 5);
  for (int n = 0; n < 2; ++n) EXPECT_LT(p.node[n].q_WS.angularDistance(q_WS[n]), 1e-9) << n;
}

}  // namespace
}  // namespace armtwin::experiments::twin

namespace armtwin::experiments::twin {
namespace {

TEST(ArmMirror, GivenAWearerFacingAnotherWay_WhenAlignedOnTheZeroPose_ThenLaterPosesAreRecovered) {
  const models::ArmModel a = arm();
  ArmMirror mirror(a, models::SceneOptions{});
  for (double facing_deg : {70.0, -135.0, 178.0}) {
    // GIVEN the wearer turned by facing_deg about the vertical, holding the zero pose
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(facing_deg * kDeg, Eigen::Vector3d::UnitZ()));
    const auto zero = node_attitudes(a, {0, 0, 0, 0, 0});
    // WHEN
    const Eigen::Quaterniond q_align = mirror.heading_alignment(turn * zero[0], turn * zero[1]);
    // THEN the alignment undoes the turn, and a later pose is found as if facing the model's way
    EXPECT_LT(q_align.angularDistance(turn.conjugate()), 1e-9) << facing_deg;
    const std::array<double, 5> q = {20 * kDeg, 10 * kDeg, 5 * kDeg, 60 * kDeg, 30 * kDeg};
    const auto later = node_attitudes(a, q);
    mirror.reset();
    const MirrorSolution s = mirror.solve(q_align * (turn * later[0]), q_align * (turn * later[1]));
    for (int i = 0; i < 5; ++i) EXPECT_NEAR(s.q_joint[i], q[i], 1e-6) << facing_deg << " " << i;
  }
}

TEST(ArmMirror, GivenAZeroPoseHeldWithATilt_WhenAligned_ThenOnlyTheHeadingIsTaken) {
  // GIVEN the zero pose turned 30 deg about the vertical and tipped 5 deg about the arm's axis
  const models::ArmModel a = arm();
  ArmMirror mirror(a, models::SceneOptions{});
  const auto zero = node_attitudes(a, {0, 0, 0, 0, 0});
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()));
  const Eigen::Quaterniond tip(Eigen::AngleAxisd(5 * kDeg, Eigen::Vector3d::UnitX()));
  // WHEN
  const Eigen::Quaterniond q_align =
      mirror.heading_alignment(turn * zero[0] * tip, turn * zero[1] * tip);
  // THEN a pure turn about z of -30 deg (the tip is left to the fit)
  EXPECT_NEAR(std::hypot(q_align.x(), q_align.y()), 0.0, 1e-12);
  EXPECT_NEAR(2 * std::atan2(q_align.z(), q_align.w()) / kDeg, -30.0, 0.5);
}

}  // namespace
}  // namespace armtwin::experiments::twin
