// models/scene: MJCF scenes generated from the URDF agree with urdfdom's own chain; the rig.
#include "models/scene.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

namespace armtwin::models {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kUrdf = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";

Eigen::Matrix3d rpy_matrix(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(rpy.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Matrix3d site_R(const mjModel* m, const mjData* d, int s) {
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = d->site_xmat[9 * s + 3 * r + c];
  (void)m;
  return R;
}

// Sets the five joints by name and runs MuJoCo's kinematics.
void pose(const mjModel* m, mjData* d, const ArmModel& arm, const std::array<double, 5>& q) {
  for (size_t i = 0; i < 5; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, arm.joints[i].name.c_str());
    ASSERT_GE(j, 0);
    d->qpos[m->jnt_qposadr[j]] = q[i];
  }
  mj_kinematics(m, d);
}

// Expected node pose from the URDF chain: 3 cm (plus offset) back from the distal joint, along the
// line from the segment's origin to that joint (the bone).
Eigen::Isometry3d expected_node(const ArmModel& arm, bool upper, const NodeMount& mount,
                                const std::array<double, 5>& q) {
  const Eigen::Isometry3d X_WL = fk_link(arm, upper ? "upper_arm" : "forearm", q);
  const Eigen::Vector3d p_distal =
      arm.find_joint(upper ? "elbow_flexion" : "wrist")->X_PJ.translation();
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  X_LS.translation() =
      p_distal * (1.0 - mount.proximal_offset_m / p_distal.norm()) + mount.offset_m;
  X_LS.linear() = rpy_matrix(mount.misalignment_rpy_rad);
  return X_WL * X_LS;
}

void expect_fk_matches(const ArmModel& arm, const SceneOptions& opt) {
  MjModelPtr m = load_mjcf_string(arm_scene_mjcf(arm, opt));
  MjDataPtr d = make_data(m.get());
  std::vector<std::array<double, 5>> configs = {
      {0, 0, 0, 0, 0},
      {90 * kDeg, 0, 0, 0, 0},
      {0, 90 * kDeg, 0, 0, 0},
      {0, 0, 90 * kDeg, 90 * kDeg, 0},
      {30 * kDeg, 20 * kDeg, 10 * kDeg, 45 * kDeg, 60 * kDeg},
      {135 * kDeg, -40 * kDeg, 110 * kDeg, 140 * kDeg, 180 * kDeg}};
  std::mt19937_64 g(7);
  for (int n = 0; n < 20; ++n) {
    std::array<double, 5> q{};
    for (int i = 0; i < 5; ++i) {
      const double u = static_cast<double>(g() >> 11) * 0x1.0p-53;
      q[i] = arm.joints[i].lower_rad + u * (arm.joints[i].upper_rad - arm.joints[i].lower_rad);
    }
    configs.push_back(q);
  }
  const int su = mj_name2id(m.get(), mjOBJ_SITE, kSiteUpperArm);
  const int sf = mj_name2id(m.get(), mjOBJ_SITE, kSiteForearm);
  const int hand = mj_name2id(m.get(), mjOBJ_BODY, "hand");
  ASSERT_GE(su, 0);
  ASSERT_GE(sf, 0);
  ASSERT_GE(hand, 0);
  for (const auto& q : configs) {
    pose(m.get(), d.get(), arm, q);
    for (int s : {su, sf}) {
      const Eigen::Isometry3d X =
          expected_node(arm, s == su, s == su ? opt.upper_arm : opt.forearm, q);
      const Eigen::Vector3d p(d->site_xpos + 3 * s);
      EXPECT_LT((p - X.translation()).norm(), 1e-12) << "site " << s << " q0 " << q[0];
      EXPECT_LT((site_R(m.get(), d.get(), s) - X.linear()).norm(), 1e-12) << "site " << s;
    }
    const Eigen::Vector3d p_hand(d->xpos + 3 * hand);
    EXPECT_LT((p_hand - fk_link(arm, "hand", q).translation()).norm(), 1e-12);
  }
}

TEST(Scene, GivenArmUrdfWhenSceneCompiledThenSitePosesMatchUrdfChainOverManyConfigurations) {
  expect_fk_matches(load_arm_urdf(kUrdf), SceneOptions{});
}

TEST(Scene, GivenMountOffsetAndMisalignmentWhenSceneCompiledThenSitesFollowThem) {
  SceneOptions opt;
  opt.upper_arm.offset_m = {0.0, 0.01, 0.045};
  opt.upper_arm.misalignment_rpy_rad = {3 * kDeg, -2 * kDeg, 5 * kDeg};
  opt.forearm.proximal_offset_m = 0.05;
  opt.forearm.offset_m = {0.0, -0.005, 0.035};
  opt.forearm.misalignment_rpy_rad = {-4 * kDeg, 1 * kDeg, 10 * kDeg};
  expect_fk_matches(load_arm_urdf(kUrdf), opt);
}

// Another subject: a URDF with other lengths and twisted joint origins (a rotated elbow frame and a
// shoulder offset) must still give a scene whose sites follow its own chain.
TEST(Scene, GivenAnotherSubjectsUrdfWhenSceneCompiledThenItIsValidAndMatchesItsChain) {
  std::ifstream in(kUrdf);
  std::ostringstream ss;
  ss << in.rdbuf();
  std::string t = ss.str();
  auto rep = [&](const std::string& a, const std::string& b) {
    const size_t p = t.find(a);
    ASSERT_NE(p, std::string::npos) << a;
    t.replace(p, a.size(), b);
  };
  rep("<origin xyz=\"0.3255 0 0\" rpy=\"0 0 0\"/>",
      "<origin xyz=\"0.30 0.01 -0.02\" rpy=\"0.1 -0.2 0.3\"/>");
  rep("<origin xyz=\"0.2555 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.24 0 0\" rpy=\"0 0 0\"/>");
  rep("<origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>", "<origin xyz=\"0.02 0 0.01\" rpy=\"0 0.05 0\"/>");
  const ArmModel arm = parse_arm_urdf(t, "subject2.urdf");
  EXPECT_NEAR(arm.forearm.length_m, 0.24, 1e-12);
  expect_fk_matches(arm, SceneOptions{});
}

TEST(Scene, GivenBrokenMjcfWhenLoadedThenModelErrorCarriesMujocoMessage) {
  try {
    load_mjcf_string(
        "<mujoco><worldbody><body><joint type=\"nonsense\"/></body></worldbody></mujoco>",
        "test_scene");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("test_scene"), std::string::npos) << e.what();
  }
}

TEST(Scene, GivenRigAxisChoiceWhenPlatformTurnsThenNodesRotateAboutThatWorldAxis) {
  for (RigAxis ax : {RigAxis::kX, RigAxis::kY, RigAxis::kZ}) {
    RigParams rig;
    rig.axis = ax;
    MjModelPtr m = load_mjcf_string(rig_scene_mjcf(rig, SceneOptions{}));
    MjDataPtr d = make_data(m.get());
    const double angle = 30 * kDeg;
    d->qpos[0] = angle;
    mj_kinematics(m.get(), d.get());
    const Eigen::Matrix3d R_expected =
        Eigen::AngleAxisd(angle, Eigen::Vector3d::Unit(static_cast<int>(ax))).toRotationMatrix();
    for (const char* name : {kSiteUpperArm, kSiteForearm}) {
      const int s = mj_name2id(m.get(), mjOBJ_SITE, name);
      ASSERT_GE(s, 0);
      EXPECT_LT((site_R(m.get(), d.get(), s) - R_expected).norm(), 1e-12);
      const Eigen::Vector3d p0 =
          std::string(name) == kSiteUpperArm ? rig.upper_arm_node_m : rig.forearm_node_m;
      EXPECT_LT((Eigen::Vector3d(d->site_xpos + 3 * s) - R_expected * p0).norm(), 1e-12);
    }
    // Inertia about the axis: box formula plus the rotor as armature.
    EXPECT_NEAR(m->dof_armature[0], rig.stepper.rotor_inertia_kgm2, 1e-15);
    EXPECT_NEAR(m->body_inertia[3 + static_cast<int>(ax)], rig.axis_inertia_kgm2(), 1e-15);
  }
}

TEST(Stepper, GivenDefaultsWhenTorqueLawLinearisedThenStiffnessIsHoldingTorqueTimesTeeth) {
  StepperParams p;
  EXPECT_NEAR(p.microstep_rad(), 1.8 / 16 * kDeg, 1e-15);
  const double h = 1e-7;
  const double k = -(p.torque_Nm(h, 0) - p.torque_Nm(-h, 0)) / (2 * h);
  EXPECT_NEAR(k, 0.40 * 50, 1e-6);
  // Zero torque at the commanded angle and at each full-step-period equilibrium (4 full steps).
  EXPECT_NEAR(p.torque_Nm(0.3, 0.3), 0.0, 1e-15);
  EXPECT_NEAR(p.torque_Nm(4 * 1.8 * kDeg, 0.0), 0.0, 1e-12);
  // Peak torque = holding torque, a quarter period (one full step) away.
  EXPECT_NEAR(p.torque_Nm(-1.8 * kDeg, 0.0), 0.40, 1e-12);
}

}  // namespace
}  // namespace armtwin::models
