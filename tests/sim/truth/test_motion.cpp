// sim/truth/motion: validation messages and the stepper's trapezoidal profile.
#include "sim/truth/motion.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace armtwin::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kUrdf = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";

TEST(TrapezoidMove, GivenLongMoveWhenEvaluatedThenRampsCruiseAndEndsAtTarget) {
  const TrapezoidMove m{267.0, 400.0, 2000.0};
  EXPECT_NEAR(m.duration_s(), 0.2 + 0.2 + 187.0 / 400.0, 1e-12);
  EXPECT_NEAR(m.position(0.1), 0.5 * 2000 * 0.01, 1e-12);  // 10 microsteps into the ramp
  EXPECT_NEAR(m.position(0.2), 40.0, 1e-12);
  EXPECT_NEAR(m.position(0.3), 80.0, 1e-12);  // cruising at 400/s
  EXPECT_NEAR(m.position(m.duration_s()), 267.0, 1e-12);
  EXPECT_NEAR(m.position(10.0), 267.0, 1e-12);
}

TEST(TrapezoidMove, GivenShortMoveWhenEvaluatedThenProfileIsATriangle) {
  const TrapezoidMove m{20.0, 400.0, 2000.0};  // 2 * 400^2 / (2 * 2000) = 80 > 20
  EXPECT_NEAR(m.duration_s(), 2 * std::sqrt(20.0 / 2000.0), 1e-12);
  EXPECT_NEAR(m.position(m.duration_s() / 2), 10.0, 1e-12);
}

TEST(Motion, GivenAnglesOutsideOrUnknownJointsWhenValidatedThenMessageNamesJointAndLimit) {
  const auto arm = models::load_arm_urdf(kUrdf);
  ElbowRamp e;
  e.to_rad = 150 * kDeg;
  const std::string msg = ::armtwin::test::message_of<std::invalid_argument>(
      [&] { validate_motion(e, &arm, nullptr); });
  EXPECT_NE(msg.find("motion.elbow_ramp.to"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[0, 140] deg"), std::string::npos) << msg;
  ElbowRamp slow;
  slow.rate_rad_s = 0;
  EXPECT_THROW(validate_motion(slow, &arm, nullptr), std::invalid_argument);
  Hold h{{{"shoulder_flexion", 135 * kDeg},
          {"shoulder_rotation", 110 * kDeg},
          {"forearm_pronation", 180 * kDeg}},
         1.0};
  EXPECT_NO_THROW(validate_motion(h, &arm, nullptr));  // the paper's extreme angles
  h.q_rad["shoulder_flexion"] = 160 * kDeg;
  EXPECT_THROW(validate_motion(h, &arm, nullptr), std::invalid_argument);
  models::RigParams rig;
  RigSwing tiny;
  tiny.amplitude_rad = 0.01 * kDeg;
  EXPECT_THROW(validate_motion(tiny, nullptr, &rig), std::invalid_argument);
  EXPECT_NO_THROW(validate_motion(RigSwing{}, nullptr, &rig));
  EXPECT_THROW(validate_motion(RigSwing{}, &arm, nullptr), std::invalid_argument);
}

TEST(Motion, GivenTable1RatesWhenDurationComputedThenItIsHoldsPlusRampPlusOneBlend) {
  for (double rate_deg : {3.0, 5.0, 10.0, 15.0, 20.0}) {
    ElbowRamp e;
    e.rate_rad_s = rate_deg * kDeg;
    e.from_rad = 0;
    e.to_rad = 120 * kDeg;
    EXPECT_NEAR(motion_duration_s(e), 2.0 + 120.0 / rate_deg + 0.2 + 2.0, 1e-9) << rate_deg;
  }
}

}  // namespace
}  // namespace armtwin::sim
