// The node's fault handling (node/health.hpp, docs/firmware.md "Health"): each fault on scripted
// chips (fake_chips.hpp), the flag it raises, the action taken and the counters; then random
// registers and random faults through the whole node for millions of ticks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "firmware/node/node_core.hpp"
#include "sim/sensors/random.hpp"
#include "tests/firmware/node/node_rig.hpp"

namespace armtwin::firmware::node {
namespace {

using drivers::Status;
using testing::has;
using testing::kDeg;
using testing::Rig;
using testing::RunningRig;

TEST(NodeHealth, GivenAnEventAndAConditionWhenRaisedThenTheWordKeepsEachForItsHold) {
  NodeHealth h;  // hold_ticks 1000
  // WHEN a bus error (event) and holding (condition) are raised on tick 10
  h.raise(HealthBit::kImuBusError, 10, HealthAction::kRetry);
  h.raise(HealthBit::kHolding, 10, HealthAction::kHold);
  const uint32_t both = health_mask(HealthBit::kImuBusError) | health_mask(HealthBit::kHolding);
  // THEN both are in the word on ticks 10 and 11; the condition is gone on 12, the event stays
  // until tick 1010
  EXPECT_EQ(h.word(10), both);
  EXPECT_EQ(h.word(11), both);
  EXPECT_EQ(h.word(12), health_mask(HealthBit::kImuBusError));
  EXPECT_EQ(h.word(1010), health_mask(HealthBit::kImuBusError));
  EXPECT_EQ(h.word(1011), 0u);
  EXPECT_EQ(h.latched(), both);
  // AND a second event 2000 ticks later starts a new episode, the first occurrence kept
  h.raise(HealthBit::kImuBusError, 2010, HealthAction::kRetry);
  const BitHistory& r = h.record(HealthBit::kImuBusError);
  EXPECT_EQ(r.first_tick, 10u);
  EXPECT_EQ(r.since_tick, 2010u);
  EXPECT_EQ(r.last_tick, 2010u);
  EXPECT_EQ(r.count, 2u);
  EXPECT_EQ(r.action, HealthAction::kRetry);
}

TEST(NodeHealth, GivenEveryBitWhenNamedThenEachHasItsOwnSnakeCaseName) {
  for (int i = 0; i < kHealthBitCount; ++i) {
    const char* a = health_bit_name(i);
    ASSERT_NE(a, nullptr);
    for (const char* c = a; *c; ++c)
      EXPECT_TRUE((*c >= 'a' && *c <= 'z') || *c == '_' || (*c >= '0' && *c <= '9')) << a;
    for (int j = 0; j < i; ++j) EXPECT_STRNE(a, health_bit_name(j));
  }
  EXPECT_EQ(health_bit_name(kHealthBitCount), nullptr);
  EXPECT_STREQ(health_action_name(HealthAction::kFallback6Axis), "fallback_6axis");
}

TEST(NodeFaults, GivenNoImuWhenPoweredUpThenTheNodeRunsWithoutAttitudeAndRetriesTheImu) {
  // GIVEN an SPI bus with nothing on it
  Rig r;
  r.imu.present = false;
  // WHEN it powers up and ticks for 2 s
  EXPECT_EQ(r.power_up(), Status::kNoDevice);
  r.run(2000);
  // THEN it keeps running without attitude, flagged
  EXPECT_EQ(r.core.phase(), NodePhase::kFault);
  EXPECT_FALSE(r.core.output().valid);
  EXPECT_TRUE(has(r.word(), HealthBit::kImuAbsent));
  EXPECT_TRUE(has(r.word(), HealthBit::kNoAttitude));
  EXPECT_EQ(r.action(HealthBit::kImuAbsent), HealthAction::kReinitialise);
  // AND it tries the IMU again 500 ticks after its first tick t0, then 500 ticks after each
  // attempt ended: an attempt ends at its first poll, 100 ms after the reset write (the bus
  // reads 0xFF), so they start on t0 + 500, t0 + 1100, t0 + 1700: three within the 2000 ticks
  EXPECT_EQ(r.counters().imu_reinit_attempts, 3u);
  EXPECT_EQ(r.counters().imu_reinit_ok, 0u);
}

TEST(NodeFaults, GivenAWrongWhoAmIWhenPoweredUpThenItIsFlaggedAndNeverUsed) {
  Rig r;
  r.imu.who_am_i = 0x11;
  EXPECT_EQ(r.power_up(), Status::kWrongId);
  r.run(1500);
  EXPECT_EQ(r.core.phase(), NodePhase::kFault);
  EXPECT_TRUE(has(r.word(), HealthBit::kImuWrongId));
  EXPECT_TRUE(has(r.word(), HealthBit::kNoAttitude));
  EXPECT_EQ(r.imu.bursts, 0);  // never read
}

TEST(NodeFaults, GivenAnImuThatAppearsLaterWhenRetriedThenTheNodeCalibratesAndRuns) {
  Rig r;
  r.imu.present = false;
  EXPECT_EQ(r.power_up(), Status::kNoDevice);
  r.run(300);
  r.imu.present = true;
  // WHEN the first attempt (500 ticks in: reset, 100 ms, wake, 10.5 ms) and 1000 calibration ticks
  // have passed
  r.run(2000);
  // THEN it runs with an estimate, level
  EXPECT_EQ(r.core.phase(), NodePhase::kRunning);
  EXPECT_TRUE(r.core.output().valid);
  EXPECT_EQ(r.counters().imu_reinit_ok, 1u);
  EXPECT_FALSE(has(r.word(), HealthBit::kImuAbsent));
  EXPECT_FALSE(has(r.word(), HealthBit::kNoAttitude));
  EXPECT_LT(std::fabs(r.core.output().rpy_after[0]), 0.5 * kDeg);
  EXPECT_LT(std::fabs(r.core.output().rpy_after[1]), 0.5 * kDeg);
}

TEST(NodeFaults, GivenOneFailedBurstWhenReadThenItIsRetriedInTheTickAndCounted) {
  RunningRig r;
  r.imu.fail_bursts = 1;
  const int bursts = r.imu.bursts;
  r.step();
  // THEN the tick read twice and updated with the second burst
  EXPECT_EQ(r.imu.bursts, bursts + 2);
  EXPECT_TRUE(r.core.output().updated);
  EXPECT_EQ(r.counters().imu_bus_errors, 1u);
  EXPECT_EQ(r.counters().imu_retries, 1u);
  EXPECT_TRUE(has(r.word(), HealthBit::kImuBusError));  // an event: shown for 1 s
  EXPECT_EQ(r.action(HealthBit::kImuBusError), HealthAction::kRetry);
  EXPECT_FALSE(has(r.word(), HealthBit::kHolding));
  r.run(1001);
  EXPECT_FALSE(has(r.word(), HealthBit::kImuBusError));
}

TEST(NodeFaults, GivenThreeFailedBurstsInATickWhenReadThenTheTickHoldsTheEstimate) {
  RunningRig r;
  const float roll = r.core.output().rpy_after[0];
  r.imu.fail_bursts = 3;  // the read and both retries
  r.step();
  EXPECT_FALSE(r.core.output().updated);
  EXPECT_EQ(r.core.output().rpy_after[0], roll);
  EXPECT_EQ(r.counters().imu_bus_errors, 3u);
  EXPECT_EQ(r.counters().imu_retries, 2u);
  EXPECT_TRUE(has(r.word(), HealthBit::kHolding));
  r.step();
  EXPECT_TRUE(r.core.output().updated);  // the next tick reads again
}

TEST(NodeFaults, GivenAnImuThatStopsAnsweringWhenRunThenItHoldsReinitialisesAndComesBack) {
  RunningRig r;
  r.run(500);
  const NodeOutput before = r.core.output();
  // WHEN the chip stops answering for 1 s
  r.imu.dead = true;
  r.run(19);
  EXPECT_FALSE(has(r.word(), HealthBit::kImuLost));  // 19 failed ticks: not yet lost
  r.run(981);
  // THEN lost after 20 ticks: holding the last estimate, reinitialising every 500 ticks
  EXPECT_TRUE(has(r.word(), HealthBit::kImuLost));
  EXPECT_TRUE(has(r.word(), HealthBit::kHolding));
  EXPECT_TRUE(r.core.output().valid);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r.core.output().rpy_after[i], before.rpy_after[i]);
  EXPECT_GE(r.counters().imu_reinit_attempts, 2u);
  EXPECT_EQ(r.counters().held_ticks, 1000u);
  // WHEN it answers again
  r.imu.dead = false;
  r.run(800);
  // THEN the next attempt brings it back and the fusion runs on (no recalibration)
  EXPECT_GE(r.counters().imu_reinit_ok, 1u);
  EXPECT_EQ(r.core.phase(), NodePhase::kRunning);
  EXPECT_TRUE(r.core.output().updated);
  EXPECT_FALSE(has(r.word(), HealthBit::kImuLost));
  EXPECT_FALSE(has(r.word(), HealthBit::kHolding));
  EXPECT_GE(r.imu.resets, 2);  // power-up and the reinitialisation
}

TEST(NodeFaults, GivenALongHoldWhileTheBodyTiltedWhenTheImuAnswersThenTheFilterRestartsAtTheNewTilt) {
  // GIVEN a level node running
  RunningRig r;
  r.run(500);
  // WHEN the chip stops answering for 1 s, while the body rolls by 30 deg
  r.imu.dead = true;
  r.run(1000);
  const double roll = 30.0 * kDeg;
  r.imu_base[1] = static_cast<int16_t>(std::lround(4096 * std::sin(roll)));
  r.imu_base[2] = static_cast<int16_t>(std::lround(4096 * std::cos(roll)));
  r.imu.dead = false;
  r.run(800);
  // THEN the held estimate is dropped: the filter starts again from the accelerometer, so the
  // roll is 30 deg at once (converging from 0 at the Mahony gain would take seconds)
  EXPECT_EQ(r.counters().filter_reseeds, 1u);
  EXPECT_EQ(r.action(HealthBit::kHolding), HealthAction::kResetFilter);
  EXPECT_NEAR(r.core.output().rpy_before[0], roll, 0.5 * kDeg);
  EXPECT_TRUE(r.core.output().valid);
}

TEST(NodeFaults, GivenAShortHoldWhenTheImuAnswersThenTheFilterRunsOnFromItsEstimate) {
  // GIVEN a running node WHEN three failed bursts in a tick hold its estimate for one tick
  RunningRig r;
  r.imu.fail_bursts = 3;  // the read and both retries
  r.run(10);
  // THEN a hold shorter than reseed_after_hold_ticks does not restart the filter
  EXPECT_EQ(r.counters().filter_reseeds, 0u);
  EXPECT_GE(r.counters().held_ticks, 1u);
}

TEST(NodeFaults,
     GivenStuckRegistersWhenTheyRepeat50SamplesThenTheSampleIsIgnoredAndTheEstimateHeld) {
  RunningRig r;
  // WHEN the registers stop changing: the last noisy burst starts a run of identical samples,
  // each frozen tick adds one
  r.noisy = false;
  r.run(48);  // run length 49
  EXPECT_TRUE(r.core.output().updated);
  EXPECT_FALSE(has(r.word(), HealthBit::kImuStuck));
  r.step();  // run length 50
  // THEN flagged, and the stuck gyro is not integrated: the estimate is held
  EXPECT_TRUE(has(r.word(), HealthBit::kImuStuck));
  EXPECT_TRUE(has(r.word(), HealthBit::kHolding));
  EXPECT_FALSE(r.core.output().updated);
  EXPECT_EQ(r.action(HealthBit::kImuStuck), HealthAction::kHold);
  // AND when it moves again the node updates
  r.noisy = true;
  r.step();
  EXPECT_TRUE(r.core.output().updated);
}

TEST(NodeFaults, GivenAStuckAccelerometerWhenRepeatedThenOnlyTheTiltCorrectionIsGated) {
  RunningRig r;
  // WHEN the accelerometer's counts freeze while the gyro's still change
  r.noisy = false;
  uint64_t x = 5;
  for (int i = 0; i < 200; ++i) {
    for (int a = 4; a < 7; ++a)
      r.imu.raw[a] = static_cast<int16_t>(sim::sensors::splitmix64(x) % 5) - 2;
    r.step();
  }
  // THEN the node updates, the accelerometer reaches the filter as zero, flagged
  EXPECT_TRUE(r.core.output().updated);
  EXPECT_TRUE(has(r.word(), HealthBit::kImuStuck));
  EXPECT_TRUE(has(r.word(), HealthBit::kAccGated));
  EXPECT_EQ(r.action(HealthBit::kImuStuck), HealthAction::kGate);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(r.core.last_sample().f_S[i], 0.0f);
}

TEST(NodeFaults, GivenASaturatedAccelerometerWhenRunThenItDoesNotPullTheEstimate) {
  // GIVEN a level node at rest, the gyro still
  RunningRig r;
  // WHEN its accelerometer reads +full scale on x for 3 s (what a hard knock or a broken axis
  // gives): an 8 g vector 83 deg from vertical
  r.imu_base[0] = INT16_MAX + 100;  // clamped: always full scale
  r.run(3000);
  // THEN it is flagged and counted, and the attitude stays level: the gyro reads 0, and no
  // accelerometer correction was applied
  EXPECT_TRUE(has(r.word(), HealthBit::kAccSaturated));
  EXPECT_TRUE(has(r.word(), HealthBit::kAccGated));
  EXPECT_EQ(r.counters().acc_saturated_samples, 3000u);
  EXPECT_LT(std::fabs(r.core.output().rpy_after[0]), 0.2 * kDeg);
  EXPECT_LT(std::fabs(r.core.output().rpy_after[1]), 0.2 * kDeg);
  EXPECT_TRUE(r.core.output().valid);
}

TEST(NodeFaults, GivenZeroGWhenRunThenTheAccelerometerIsGatedAndTheEstimateKept) {
  RunningRig r;
  r.imu_base[2] = 0;  // free fall, or a chip reading zeros on its accelerometer
  r.run(500);
  EXPECT_TRUE(has(r.word(), HealthBit::kAccGated));
  EXPECT_FALSE(has(r.word(), HealthBit::kAccSaturated));
  EXPECT_TRUE(r.core.output().updated);
  EXPECT_LT(std::fabs(r.core.output().rpy_after[0]), 0.2 * kDeg);
  EXPECT_LT(std::fabs(r.core.output().rpy_after[1]), 0.2 * kDeg);
}

TEST(NodeFaults, GivenASaturatedGyroWhenRunThenItIsFlaggedCountedAndTheEstimateHeld) {
  RunningRig r;
  r.step();
  const float yaw_before = r.core.output().rpy_after[2];
  r.imu.raw[6] = INT16_MIN;  // -2000 dps about z: integrated, 2 deg in one tick
  r.noisy = false;
  r.step();
  EXPECT_TRUE(has(r.word(), HealthBit::kGyroSaturated));
  EXPECT_TRUE(has(r.word(), HealthBit::kHolding));
  EXPECT_EQ(r.counters().gyro_saturated_samples, 1u);
  EXPECT_EQ(r.action(HealthBit::kGyroSaturated), HealthAction::kHold);
  EXPECT_FALSE(r.core.output().updated);
  EXPECT_EQ(r.core.output().rpy_after[2], yaw_before);
}

TEST(NodeFaults, GivenNoMagnetometerWhenRunThenSixAxisIsFlagged) {
  Rig r;
  r.mag.present = false;
  EXPECT_EQ(r.power_up(), Status::kOk);
  r.run(2000);
  EXPECT_EQ(r.core.mag_status(), Status::kNoDevice);
  EXPECT_TRUE(has(r.word(), HealthBit::kMagAbsent));
  EXPECT_TRUE(has(r.word(), HealthBit::kFallback6Axis));
  EXPECT_EQ(r.action(HealthBit::kMagAbsent), HealthAction::kFallback6Axis);
  EXPECT_FALSE(r.core.output().mag_used);
  EXPECT_TRUE(r.core.output().valid);
  EXPECT_FALSE(r.core.fusion().mahony().params().use_magnetometer);
}

TEST(NodeFaults, GivenAMagnetometerThatAppearsLaterWhenRestartedThenNineAxisResumes) {
  Rig r;
  r.mag.present = false;
  EXPECT_EQ(r.power_up(), Status::kOk);
  r.run(1500);
  r.mag.present = true;
  r.run(1500);  // the next restart, once a second
  EXPECT_EQ(r.core.mag_status(), Status::kOk);
  EXPECT_TRUE(r.core.fusion().mahony().params().use_magnetometer);
  EXPECT_FALSE(has(r.word(), HealthBit::kFallback6Axis));
  EXPECT_FALSE(has(r.word(), HealthBit::kMagAbsent));
}

TEST(NodeFaults, GivenADataErrorAndAnOverflowWhenMeasuredThenEachIsCountedAndDropped) {
  RunningRig r;
  const int samples = r.mag.samples;
  // WHEN one sample has DERR, then one HOFL (a sample every 10 ticks)
  r.mag.derr = true;
  while (r.mag.samples == samples) r.step();
  r.mag.derr = false;
  r.mag.hofl = true;
  while (r.mag.samples == samples + 1) r.step();
  r.mag.hofl = false;
  // THEN each is flagged and counted once, the action: dropped
  EXPECT_EQ(r.counters().mag_data_errors, 1u);
  EXPECT_EQ(r.counters().mag_overflows, 1u);
  EXPECT_TRUE(has(r.word(), HealthBit::kMagDataError));
  EXPECT_TRUE(has(r.word(), HealthBit::kMagOverflow));
  EXPECT_EQ(r.action(HealthBit::kMagOverflow), HealthAction::kCount);
  // AND two lost samples (30 ms without one) do not yet mean 6-axis
  EXPECT_FALSE(has(r.word(), HealthBit::kFallback6Axis));
}

TEST(NodeFaults, GivenPersistentDataErrorsWhenRunThenSixAxisIsFlaggedAndTheChipRestarted) {
  RunningRig r;
  r.mag.derr = true;
  r.run(1200);
  EXPECT_TRUE(has(r.word(), HealthBit::kFallback6Axis));
  EXPECT_GT(r.counters().mag_data_errors, 50u);
  // the restarts re-read WIA and the fuse ROM: the chip still answers, so it stays in use
  EXPECT_EQ(r.core.mag_status(), Status::kOk);
  r.mag.derr = false;
  r.run(100);
  EXPECT_FALSE(has(r.word(), HealthBit::kFallback6Axis));
  EXPECT_TRUE(r.core.output().mag_used);
}

TEST(NodeFaults, GivenAStuckMagnetometerWhenItRepeats20SamplesThenItsSamplesAreIgnored) {
  RunningRig r;
  r.noisy = false;  // both chips frozen: keep the gyro moving by hand
  uint64_t x = 9;
  for (int i = 0; i < 300; ++i) {
    for (int a = 0; a < 7; ++a)
      if (a != 3)
        r.imu.raw[a] = static_cast<int16_t>(r.imu_base[a] +
                                            static_cast<int>(sim::sensors::splitmix64(x) % 5) - 2);
    r.step();
  }
  EXPECT_TRUE(has(r.word(), HealthBit::kMagStuck));
  EXPECT_EQ(r.action(HealthBit::kMagStuck), HealthAction::kIgnore);
  EXPECT_TRUE(has(r.word(), HealthBit::kFallback6Axis));
  // 30 samples, the first 19 used: 11 and more ignored
  EXPECT_GE(r.counters().mag_stuck_samples, 10u);
  EXPECT_FALSE(r.core.output().mag_used);
}

TEST(NodeFaults, GivenAMagnetometerNackWhenPolledThenItIsRetriedOrCountedAndTheChipKeptInUse) {
  RunningRig r;
  // WHEN the magnetometer's next transaction is not acknowledged, once
  r.mag.nack_next = 1;
  r.run(30);
  // THEN a repeated read (status or data) or a counted bus error, and samples go on
  EXPECT_EQ(r.core.mag_counters().retries + r.core.mag_counters().bus_errors, 1u);
  EXPECT_EQ(r.core.mag_status(), Status::kOk);
  EXPECT_TRUE(r.core.output().mag_used);
}

TEST(NodeFaults, GivenAPreviousBootWhenPoweredUpThenResetSeenStaysInTheWord) {
  Rig r;
  EXPECT_EQ(r.power_up(1), Status::kOk);
  r.run(3000);
  EXPECT_TRUE(has(r.word(), HealthBit::kResetSeen));
  EXPECT_EQ(r.counters().boots, 1u);
  Rig first;
  EXPECT_EQ(first.power_up(0), Status::kOk);
  first.run(3000);
  EXPECT_FALSE(has(first.word(), HealthBit::kResetSeen));
  EXPECT_EQ(first.word(), 0u);  // a healthy node reports nothing
}

TEST(NodeFaults, GivenAPowerUpAgainWhenRunThenTheNodeStartsFromScratch) {
  RunningRig r;
  r.imu.fail_bursts = 1;
  r.run(100);
  EXPECT_EQ(r.counters().imu_bus_errors, 1u);
  // WHEN the port restarts its firmware
  EXPECT_EQ(r.power_up(1), Status::kOk);
  EXPECT_EQ(r.core.phase(), NodePhase::kCalibrating);
  EXPECT_EQ(r.counters().imu_bus_errors, 0u);
  r.run(1001);
  EXPECT_EQ(r.core.phase(), NodePhase::kRunning);
  EXPECT_TRUE(has(r.word(), HealthBit::kResetSeen));
}

// Random registers and random faults through the whole node: every output finite, the status
// word consistent with the node's state, the counters never going back.
TEST(NodeFaults,
     GivenRandomRegistersAndFaultsFor2MillionTicksThenEveryOutputIsFiniteAndConsistent) {
  NodeParams p;
  p.calibration_ticks = 200;
  Rig r(p, 20261220);
  r.noisy = false;
  sim::sensors::Rng& g = r.rng;
  ASSERT_EQ(r.power_up(), Status::kOk);
  const int64_t kTicks = 2'000'000;
  int mode = 0;  // 0 plausible readings, 1 random registers, 2 extremes
  bool frozen = false;
  HealthCounters prev = r.counters();
  int64_t updated = 0, invalid = 0;
  NodePhase prev_phase = r.core.phase();
  for (int64_t k = 0; k < kTicks; ++k) {
    // A new fault scene every 1..2000 ticks.
    if (g.next_u64() % 1000 == 0) {
      mode = static_cast<int>(g.next_u64() % 3);
      r.imu.dead = g.next_u64() % 8 == 0;
      r.imu.present = g.next_u64() % 16 != 0;
      r.mag.present = g.next_u64() % 8 != 0;
      r.mag.derr = g.next_u64() % 8 == 0;
      r.mag.hofl = g.next_u64() % 8 == 0;
      frozen = g.next_u64() % 6 == 0;  // both chips' registers stuck for the scene
    }
    if (g.next_u64() % 500 == 0) r.imu.fail_bursts = static_cast<int>(g.next_u64() % 4);
    if (g.next_u64() % 500 == 0) r.mag.nack_next = static_cast<int>(g.next_u64() % 3);
    const bool stuck = frozen || g.next_u64() % 4 == 0;  // keep the last registers
    if (!stuck) {
      for (int i = 0; i < 7; ++i) {
        const uint64_t u = g.next_u64();
        int v = 0;
        if (mode == 0) v = (i == 2 ? 4096 : 0) + static_cast<int>(u % 801) - 400;
        if (mode == 1) v = static_cast<int>(static_cast<int16_t>(u));
        if (mode == 2) v = (u & 1) ? INT16_MAX : INT16_MIN;
        r.imu.raw[i] = static_cast<int16_t>(v);
      }
      for (int i = 0; i < 3; ++i)
        r.mag.raw[i] = static_cast<int16_t>(static_cast<int>(g.next_u64() % 8192) - 4096);
    }
    r.step();
    const NodeOutput& o = r.core.output();
    for (int i = 0; i < 3; ++i) {
      ASSERT_TRUE(std::isfinite(o.rpy_after[i])) << "tick " << k;
      ASSERT_TRUE(std::isfinite(o.rpy_before[i])) << "tick " << k;
      ASSERT_TRUE(std::isfinite(r.core.last_sample().f_S[i]));
    }
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(std::isfinite(o.q_before_WS[i])) << "tick " << k;
    const uint32_t w = r.word();
    // The word against the node's state.
    ASSERT_EQ((w & ~r.core.health().latched()), 0u);
    const NodePhase ph = r.core.phase();
    if (!o.valid && (ph == NodePhase::kFault || ph == NodePhase::kRunning)) {
      ASSERT_TRUE(has(w, HealthBit::kNoAttitude)) << "tick " << k;
    }
    if (ph == NodePhase::kFault) {
      ASSERT_FALSE(o.valid);
      ASSERT_FALSE(o.updated);
    }
    if (o.updated) {
      ASSERT_EQ(ph, NodePhase::kRunning);
    }
    // Running since the previous tick (calibration ends on a tick without an update) and no
    // update: holding.
    if (ph == NodePhase::kRunning && prev_phase == NodePhase::kRunning && !o.updated) {
      ASSERT_TRUE(has(w, HealthBit::kHolding)) << "tick " << k;
    }
    prev_phase = ph;
    if (r.core.mag_status() != Status::kOk) {
      ASSERT_TRUE(has(w, HealthBit::kFallback6Axis)) << "tick " << k;
    }
    updated += o.updated;
    invalid += !o.valid;
    // Counters only grow.
    const HealthCounters& c = r.counters();
    ASSERT_GE(c.imu_bus_errors, prev.imu_bus_errors);
    ASSERT_GE(c.imu_reinit_attempts, prev.imu_reinit_attempts);
    ASSERT_GE(c.held_ticks, prev.held_ticks);
    ASSERT_GE(c.mag_data_errors, prev.mag_data_errors);
    ASSERT_LE(c.imu_reinit_ok, c.imu_reinit_attempts);
    prev = c;
  }
  const HealthCounters& c = r.counters();
  std::printf(
      "2M random ticks: %lld updates, %lld without attitude; bus errors %u, reinit %u/%u, "
      "stuck %u, acc sat %u, gyro sat %u, gated %u, held %u, DERR %u, HOFL %u, "
      "mag bus %u, guard %u\n",
      static_cast<long long>(updated), static_cast<long long>(invalid), c.imu_bus_errors,
      c.imu_reinit_ok, c.imu_reinit_attempts, c.imu_stuck_samples, c.acc_saturated_samples,
      c.gyro_saturated_samples, c.acc_gated_samples, c.held_ticks, c.mag_data_errors,
      c.mag_overflows, c.mag_bus_errors, c.nonfinite_trips);
  // Every kind of fault happened, and the node ran through it.
  EXPECT_GT(updated, kTicks / 4);
  EXPECT_GT(c.imu_reinit_ok, 0u);
  EXPECT_GT(c.imu_stuck_samples, 0u);
  EXPECT_GT(c.acc_saturated_samples, 0u);
  EXPECT_GT(c.mag_data_errors, 0u);
  EXPECT_GT(c.mag_overflows, 0u);
}

}  // namespace
}  // namespace armtwin::firmware::node
