// The zero-drift calibration after a power-up or a reset (node/node_core.cpp, docs/firmware.md
// "Node program"): a period whose mean rate cannot be zero drift is begun again, taps and other
// motion that returns are not refused, and a node that never stops comes up flagged.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/firmware/node/node_rig.hpp"

namespace armtwin::firmware::node {
namespace {

using drivers::Status;
using testing::kDeg;
using testing::Rig;

// A node that (re)starts while the arm turns about x at 30 deg/s for its first 0.5 s.
struct TurningStartRig : Rig {
  explicit TurningStartRig(const NodeParams& p) : Rig(p) {
    imu_base[4] = static_cast<int>(std::lround(30.0 * 16.4));  // 30 deg/s at 16.4 LSB/(deg/s)
    EXPECT_EQ(power_up(1), Status::kOk);                         // a reset mid-run
    run(500);
    imu_base[4] = 0;
  }
};

TEST(NodeFaults, GivenANodeThatTurnsDuringItsCalibrationWhenRunThenItCalibratesAgainOnceStill) {
  // GIVEN a node reset while turning at 30 deg/s for the first 0.5 s of its 1 s calibration
  TurningStartRig r{NodeParams{}};
  // WHEN it runs on, still, for two more calibration periods
  r.run(1501);
  // THEN the first period is refused (30 deg/s for half of it: a mean of 15 deg/s, above the
  // 3 deg/s a zero-rate offset can be), flagged
  // and counted, and the second, still one gives the true zero drift: the mean of noise within
  // +-2 counts, below 0.15 (deg/s) = 2/16.4
  EXPECT_EQ(r.counters().calibration_restarts, 1u);
  EXPECT_TRUE(r.core.health().record(HealthBit::kCalibrationMotion).seen);
  EXPECT_EQ(r.action(HealthBit::kCalibrationMotion), HealthAction::kRecalibrate);
  EXPECT_EQ(r.core.phase(), NodePhase::kRunning);
  for (int i = 0; i < 3; ++i) EXPECT_LT(std::fabs(r.core.gyro_bias_rad_s()[i]), 0.15 * kDeg);
}

TEST(NodeFaults, GivenTheMotionTestOffWhenTheNodeTurnsDuringCalibrationThenTheTurnBecomesTheBias) {
  // GIVEN the same start with the test switched off
  NodeParams p;
  p.health.calibration_mean_max_rad_s = 0.0f;
  TurningStartRig r{p};
  r.run(501);
  // THEN the mean rate of the period, 30 deg/s for half of it = 15 deg/s, is taken as zero drift
  EXPECT_EQ(r.counters().calibration_restarts, 0u);
  EXPECT_EQ(r.core.phase(), NodePhase::kRunning);
  EXPECT_NEAR(r.core.gyro_bias_rad_s()[0], 15.0 * kDeg, 0.2 * kDeg);
}

TEST(NodeFaults, GivenASteadyTurnThroughTheCalibrationWhenRunThenItsMeanRateIsRefusedAsBias) {
  // GIVEN a node reset while it turns at a steady 10 deg/s for 1.5 s
  Rig r{NodeParams{}};
  r.imu_base[5] = static_cast<int>(std::lround(10.0 * 16.4));
  ASSERT_EQ(r.power_up(1), Status::kOk);
  r.run(1500);
  r.imu_base[5] = 0;
  // WHEN it is still from then on, for 1.5 s
  r.run(1501);
  // THEN 10 deg/s is above the 3 deg/s a zero-rate offset can be: refused; the period that ends
  // at 2 s still holds 0.5 s of the turn (mean 5 deg/s): refused too; the third is still
  EXPECT_EQ(r.counters().calibration_restarts, 2u);
  EXPECT_EQ(r.core.phase(), NodePhase::kRunning);
  EXPECT_LT(std::fabs(r.core.gyro_bias_rad_s()[1]), 0.15 * kDeg);
}

TEST(NodeFaults, GivenTapsDuringTheCalibrationWhenRunThenTheyAreNoTurn) {
  // GIVEN a still node whose gyro jolts +-100 deg/s on y for 5 ms every 0.25 s (taps: it turns a
  // little and back)
  Rig r{NodeParams{}};
  ASSERT_EQ(r.power_up(), Status::kOk);
  for (int k = 0; k < 1001; ++k) {
    const int phase = k % 250;
    r.imu_base[5] = phase < 5 ? 1640 : phase < 10 ? -1640 : 0;
    r.run(1);
  }
  // THEN the taps' mean is 0: no restart, and the zero drift is that of the noise
  EXPECT_EQ(r.counters().calibration_restarts, 0u);
  EXPECT_EQ(r.core.phase(), NodePhase::kRunning);
  EXPECT_LT(std::fabs(r.core.gyro_bias_rad_s()[1]), 0.15 * kDeg);
}

TEST(NodeFaults, GivenANodeThatNeverStopsTurningWhenRestartsRunOutThenItComesUpFlagged) {
  // GIVEN a node that keeps turning, and at most 2 restarts
  NodeParams p;
  p.health.calibration_max_restarts = 2;
  Rig r{p};
  r.imu_base[4] = static_cast<int>(std::lround(30.0 * 16.4));
  ASSERT_EQ(r.power_up(1), Status::kOk);
  // WHEN it alternates 30 deg/s and rest every 0.5 s for three calibration periods
  for (int k = 0; k < 6; ++k) {
    r.imu_base[4] = k % 2 == 0 ? static_cast<int>(std::lround(30.0 * 16.4)) : 0;
    r.run(500);
  }
  r.run(1);
  // THEN after two restarts the third period is accepted (the node must come up), and reported
  EXPECT_EQ(r.counters().calibration_restarts, 2u);
  EXPECT_EQ(r.action(HealthBit::kCalibrationMotion), HealthAction::kReport);
  EXPECT_EQ(r.core.phase(), NodePhase::kRunning);
}

}  // namespace
}  // namespace armtwin::firmware::node
