// models/arm_model: the URDF's anthropometry, joints and error messages.
#include "models/arm_model.hpp"

#include <gtest/gtest.h>

#include "tests/support/test_files.hpp"

#include <fstream>
#include <numbers>
#include <sstream>

namespace armtwin::models {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kUrdf = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replace_once(std::string s, const std::string& from, const std::string& to) {
  const size_t p = s.find(from);
  EXPECT_NE(p, std::string::npos) << from;
  return s.replace(p, from.size(), to);
}

// Winter (2009) Table 4.1 / Fig. 4.1 fractions for H = 1.75 m, M = 70 kg, worked out here from the
// table, independently of the numbers typed into the URDF (which were rounded to 1e-9).
TEST(ArmModel, GivenArmUrdfWhenLoadedThenSegmentsFollowWintersTable) {
  const ArmModel arm = load_arm_urdf(kUrdf);
  const double H = 1.75, M = 70.0;
  const double Lu = 0.186 * H, Lf = 0.146 * H;
  EXPECT_NEAR(arm.upper_arm.length_m, Lu, 1e-9);
  EXPECT_NEAR(arm.forearm.length_m, Lf, 1e-9);
  EXPECT_NEAR(arm.upper_arm.mass_kg, 0.028 * M, 1e-9);
  EXPECT_NEAR(arm.forearm.mass_kg, 0.016 * M, 1e-9);
  EXPECT_NEAR(arm.upper_arm.com_m.x(), 0.436 * Lu, 1e-6);
  EXPECT_NEAR(arm.forearm.com_m.x(), 0.430 * Lf, 1e-6);
  const double Iu = 0.028 * M * std::pow(0.322 * Lu, 2), If = 0.016 * M * std::pow(0.303 * Lf, 2);
  EXPECT_NEAR(arm.upper_arm.inertia_kgm2(1, 1), Iu, 1e-8);
  EXPECT_NEAR(arm.upper_arm.inertia_kgm2(2, 2), Iu, 1e-8);
  EXPECT_NEAR(arm.forearm.inertia_kgm2(1, 1), If, 1e-8);
  // de Leva (1996) longitudinal radii: 0.158 and 0.121 of the segment length.
  EXPECT_NEAR(arm.upper_arm.inertia_kgm2(0, 0), 0.028 * M * std::pow(0.158 * Lu, 2), 1e-8);
  EXPECT_NEAR(arm.forearm.inertia_kgm2(0, 0), 0.016 * M * std::pow(0.121 * Lf, 2), 1e-8);
}

TEST(ArmModel, GivenArmUrdfWhenLoadedThenJointsComeInDocumentedOrderWithPaperLimits) {
  const ArmModel arm = load_arm_urdf(kUrdf);
  ASSERT_EQ(arm.joints.size(), 5u);
  for (size_t i = 0; i < kArmJointNames.size(); ++i)
    EXPECT_EQ(arm.joints[i].name, kArmJointNames[i]);
  const JointSpec* elbow = arm.find_joint("elbow_flexion");
  ASSERT_NE(elbow, nullptr);
  EXPECT_NEAR(elbow->lower_rad, 0.0, 1e-9);
  EXPECT_NEAR(elbow->upper_rad, 140 * kDeg, 1e-8);
  // Every angle the paper's experiments use is inside the limits.
  auto admits = [&](const char* name, double lo_deg, double hi_deg) {
    const JointSpec* j = arm.find_joint(name);
    ASSERT_NE(j, nullptr) << name;
    EXPECT_LE(j->lower_rad, lo_deg * kDeg + 1e-9) << name;
    EXPECT_GE(j->upper_rad, hi_deg * kDeg - 1e-9) << name;
  };
  admits("shoulder_flexion", 0, 135);
  admits("shoulder_flexion", -90, 90);  // goniometer pitch 0..90 either way
  admits("shoulder_abduction", 0, 110);
  admits("shoulder_rotation", 0, 110);
  admits("forearm_pronation", 0, 180);
  EXPECT_EQ(arm.find_joint("no_such_joint"), nullptr);
  EXPECT_EQ(arm.joint_index("elbow_flexion"), 3);
}

TEST(ArmModel, GivenUrdfWithoutElbowJointWhenParsedThenErrorNamesFileAndJoint) {
  const std::string text =
      replace_once(read_text(kUrdf), "name=\"elbow_flexion\"", "name=\"elbow_bend\"");
  try {
    parse_arm_urdf(text, "subject7.urdf");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("subject7.urdf"), std::string::npos) << msg;
    EXPECT_NE(msg.find("elbow_flexion"), std::string::npos) << msg;
  }
}

TEST(ArmModel, GivenUrdfWithoutForearmLinkWhenParsedThenErrorNamesLink) {
  std::string text = read_text(kUrdf);
  // Rename the link and every reference to it.
  for (size_t p; (p = text.find("\"forearm\"")) != std::string::npos;)
    text.replace(p, 9, "\"lower_arm\"");
  try {
    parse_arm_urdf(text, "x.urdf");
    FAIL() << "expected ModelError";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("'forearm'"), std::string::npos) << e.what();
  }
}

TEST(ArmModel, GivenMissingFileOrBrokenXmlWhenLoadedThenErrorNamesFile) {
  EXPECT_THROW(load_arm_urdf("/nonexistent/arm.urdf"), ModelError);
  try {
    parse_arm_urdf("<robot name=\"x\"><link name=", "broken.urdf");
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.urdf"), std::string::npos);
  }
}

// The message of the ModelError that load_arm_urdf(path) throws ("" if none).
std::string load_error(const std::string& path) {
  try {
    load_arm_urdf(path);
  } catch (const ModelError& e) {
    return e.what();
  }
  return "";
}

TEST(ArmModel, GivenADeviceOrAnOversizedFileWhenLoadedThenItIsRefusedWithoutReadingItAll) {
  // GIVEN /dev/zero (endless) and a directory THEN each is refused at once, naming the path
  EXPECT_EQ(load_error("/dev/zero"), "/dev/zero: not a regular file (a URDF must be a file)");
  const std::string dir = test::test_dir("models").string();
  EXPECT_EQ(load_error(dir), dir + ": not a regular file (a URDF must be a file)");
  // GIVEN a file one byte over kMaxUrdfBytes (spaces before the shipped arm's text)
  const std::string big = dir + "/big.urdf";
  {
    std::ofstream out(big, std::ios::binary);
    out << std::string(kMaxUrdfBytes + 1, ' ');
  }
  EXPECT_EQ(load_error(big), big + ": larger than 4194304 bytes; the arm's URDF is a few kB");
  // AND the shipped arm, far below the limit, loads
  EXPECT_EQ(load_error(kUrdf), "");
}

TEST(ArmModel, GivenZeroPoseWhenForwardKinematicsThenArmLiesAlongPlusX) {
  const ArmModel arm = load_arm_urdf(kUrdf);
  const std::array<double, 5> q0{};
  const Eigen::Isometry3d X_hand = fk_link(arm, "hand", q0);
  EXPECT_NEAR((X_hand.translation() - Eigen::Vector3d(0.3255 + 0.2555, 0, 0)).norm(), 0, 1e-12);
  EXPECT_TRUE(X_hand.linear().isIdentity(1e-12));
  // Elbow flexed 90 deg (about -y of the upper arm): the forearm points straight up.
  const std::array<double, 5> q{0, 0, 0, 90 * kDeg, 0};
  const Eigen::Isometry3d X_f = fk_link(arm, "hand", q);
  EXPECT_NEAR((X_f.translation() - Eigen::Vector3d(0.3255, 0, 0.2555)).norm(), 0, 1e-12);
}

}  // namespace
}  // namespace armtwin::models
