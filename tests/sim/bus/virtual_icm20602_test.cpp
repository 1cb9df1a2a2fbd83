#include "sim/bus/virtual_icm20602.hpp"

#include "tests/sim/bus/chip_time.hpp"
#include "tests/sim/bus/icm_access.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace armtwin::sim::bus {
namespace {

namespace r = icm20602_reg;
using sensors::Icm20602Params;

using testing::burst;
using testing::rd;
using testing::wr;

// A chip without noise or errors, so register values can be worked out by hand.
Icm20602Params ideal() {
  Icm20602Params p;
  for (auto* e : {&p.gyro, &p.accel}) {
    e->enable = sensors::InertialErrorParams::Enable{false, false, false, false, false, false,
                                                     false, false, false, true,  true};
  }
  p.enable_gyro_g_sensitivity = false;
  p.temperature = {25.0, 0.0, 0.0, 1.0};
  return p;
}

using Clock = testing::ChipTime<VirtualIcm20602>;

// The init sequence of a typical driver: reset, wait, wake with CLKSEL = 1, ranges and filters,
// WHO_AM_I.
void driver_init(Clock& c) {
  wr(c.dev, r::kPwrMgmt1, 0x80);
  c.run_ms(100);
  wr(c.dev, r::kPwrMgmt1, 0x01);
  wr(c.dev, r::kSmplrtDiv, 0x00);
  wr(c.dev, r::kConfig, 0x01);        // DLPF_CFG 1: 176 Hz
  wr(c.dev, r::kGyroConfig, 0x18);    // +-2000 dps
  wr(c.dev, r::kAccelConfig, 0x10);   // +-8 g
  wr(c.dev, r::kAccelConfig2, 0x01);  // 218.1 Hz
}

// GIVEN a chip after power-on WHEN read THEN PWR_MGMT_1 is 0x41 (asleep) and WHO_AM_I 0x12.
TEST(VirtualIcm20602, GivenPowerOnWhenReadThenResetValues) {
  VirtualIcm20602 d(Icm20602Params{}, 1);
  EXPECT_EQ(rd(d, r::kPwrMgmt1), 0x41);
  EXPECT_EQ(rd(d, r::kWhoAmI), 0x12);
  EXPECT_TRUE(d.asleep());
}

// GIVEN a typical driver init sequence WHEN it runs THEN WHO_AM_I reads 0x12, the model runs at
// +-2000 dps / +-8 g / DLPF 1 / 1 kHz, and PWR_MGMT_1 reads back 0x01.
TEST(VirtualIcm20602, GivenDriverInitSequenceWhenRunThenChipConfigured) {
  VirtualIcm20602 d(Icm20602Params{}, 1);
  Clock c{d};
  driver_init(c);
  EXPECT_EQ(rd(d, r::kWhoAmI), 0x12);
  EXPECT_EQ(rd(d, r::kPwrMgmt1), 0x01);
  const auto& cfg = d.model().config();
  EXPECT_EQ(cfg.gyro_fs_sel, 3);
  EXPECT_EQ(cfg.accel_fs_sel, 2);
  EXPECT_EQ(cfg.dlpf_cfg, 1);
  EXPECT_EQ(cfg.a_dlpf_cfg, 1);
  EXPECT_EQ(d.model().odr_period_ns(), 1'000'000);
  EXPECT_FALSE(d.asleep());
}

// GIVEN DEVICE_RESET written WHEN read before 100 ms have passed THEN every register reads 0 and
// writes are ignored; after 100 ms WHO_AM_I is 0x12 and PWR_MGMT_1 is back at 0x41.
TEST(VirtualIcm20602, GivenResetWhenReadDuringResetThenZeroAndWritesIgnored) {
  VirtualIcm20602 d(Icm20602Params{}, 1);
  Clock c{d};
  wr(d, r::kGyroConfig, 0x18);
  wr(d, r::kPwrMgmt1, 0x80);
  c.run_ms(99);
  EXPECT_TRUE(d.in_reset());
  EXPECT_EQ(rd(d, r::kWhoAmI), 0x00);
  wr(d, r::kSmplrtDiv, 7);
  c.run_ms(1);
  EXPECT_FALSE(d.in_reset());
  EXPECT_EQ(rd(d, r::kWhoAmI), 0x12);
  EXPECT_EQ(rd(d, r::kPwrMgmt1), 0x41);
  EXPECT_EQ(rd(d, r::kGyroConfig), 0x00);  // reset cleared the range
  EXPECT_EQ(rd(d, r::kSmplrtDiv), 0x00);   // the write during reset was ignored
}

// GIVEN an awake configured chip WHEN the 14-byte burst from 0x3B is read THEN it decodes
// big-endian to the model's sample, and for omega = (100, -50, 0) dps, f = (0, 0, 9.80665) m/s^2
// the counts are the hand values 1640, -820, 0 (16.4 LSB/dps) and 4096 (4096 LSB/g).
TEST(VirtualIcm20602, GivenAwakeChipWhenBurstReadThenBigEndianCountsDecodeToModelValues) {
  VirtualIcm20602 d(ideal(), 1);
  Clock c{d};
  driver_init(c);
  constexpr double kDeg = std::numbers::pi / 180.0;
  c.truth.omega_S = {100.0 * kDeg, -50.0 * kDeg, 0.0};
  c.truth.f_S = {0.0, 0.0, sensors::kStandardGravity};
  c.run_ms(50);
  uint8_t b[14];
  burst(d, r::kAccelXoutH, b, 14);
  auto be = [&](int i) { return static_cast<int16_t>((b[i] << 8) | b[i + 1]); };
  const auto& s = d.model().latest();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(be(2 * i), s.accel_counts[i]);
    EXPECT_EQ(be(8 + 2 * i), s.gyro_counts[i]);
    EXPECT_NEAR(be(8 + 2 * i) / 16.4 * kDeg, s.omega_S[i], 1e-15);
  }
  EXPECT_EQ(be(6), s.temp_counts);
  EXPECT_EQ(be(8), 1640);
  EXPECT_EQ(be(10), -820);
  EXPECT_EQ(be(12), 0);
  EXPECT_EQ(be(4), 4096);
  EXPECT_EQ(be(6), 0);  // 25 C
}

// GIVEN the same rate WHEN GYRO_CONFIG selects +-250 dps instead of +-2000 THEN 100 dps reads 13100
// (131 LSB/dps), and 300 dps saturates at 32767.
TEST(VirtualIcm20602, GivenRangeRegisterWhenChangedThenCountsFollow) {
  VirtualIcm20602 d(ideal(), 1);
  Clock c{d};
  driver_init(c);
  wr(d, r::kGyroConfig, 0x00);
  constexpr double kDeg = std::numbers::pi / 180.0;
  c.truth.omega_S = {100.0 * kDeg, 300.0 * kDeg, 0.0};
  c.run_ms(20);
  uint8_t b[4];
  burst(d, r::kGyroXoutH, b, 4);
  EXPECT_EQ(static_cast<int16_t>((b[0] << 8) | b[1]), 13100);
  EXPECT_EQ(static_cast<int16_t>((b[2] << 8) | b[3]), 32767);
}

// GIVEN a chip still asleep after power-on WHEN time passes THEN the data registers read 0; after
// wake they update; back to sleep they hold the last values.
TEST(VirtualIcm20602, GivenSleepWhenDataReadThenZeroOrLastValues) {
  VirtualIcm20602 d(ideal(), 1);
  Clock c{d};
  c.truth.f_S = {0.0, 0.0, sensors::kStandardGravity};
  c.run_ms(10);
  EXPECT_EQ(rd(d, r::kAccelXoutH + 4), 0x00);
  EXPECT_EQ(rd(d, r::kAccelXoutH + 5), 0x00);
  wr(d, r::kPwrMgmt1, 0x01);
  c.run_ms(2);
  EXPECT_EQ(rd(d, r::kAccelXoutH + 4), 0x40);  // 16384 LSB/g at +-2 g: 0x4000
  wr(d, r::kPwrMgmt1, 0x41);
  c.truth.f_S = {0.0, 0.0, 0.0};
  c.run_ms(5);
  EXPECT_EQ(rd(d, r::kAccelXoutH + 4), 0x40);
}

// GIVEN read-only and unknown registers WHEN written THEN unchanged; unknown addresses read 0.
TEST(VirtualIcm20602, GivenReadOnlyAndUnknownRegistersWhenWrittenThenIgnored) {
  VirtualIcm20602 d(Icm20602Params{}, 1);
  wr(d, r::kWhoAmI, 0x55);
  wr(d, r::kAccelXoutH, 0x12);
  wr(d, 0x01, 0x99);
  EXPECT_EQ(rd(d, r::kWhoAmI), 0x12);
  EXPECT_EQ(rd(d, r::kAccelXoutH), 0x00);
  EXPECT_EQ(rd(d, 0x01), 0x00);
  EXPECT_EQ(rd(d, 0x7F), 0x00);
}

// GIVEN a WHO_AM_I override WHEN read THEN the override is returned (a wrong chip).
TEST(VirtualIcm20602, GivenWhoAmIOverrideWhenReadThenOverride) {
  Icm20602Params p;
  p.who_am_i = 0x11;
  VirtualIcm20602 d(p, 1);
  EXPECT_EQ(rd(d, r::kWhoAmI), 0x11);
}

// GIVEN SMPLRT_DIV = 9 WHEN INT_STATUS is polled every 1 ms THEN DATA_RDY appears every 10 ms and
// clears on read.
TEST(VirtualIcm20602, GivenSampleRateDividerWhenPollingIntStatusThenDataReadyEveryTenMs) {
  VirtualIcm20602 d(ideal(), 1);
  Clock c{d};
  driver_init(c);
  wr(d, r::kSmplrtDiv, 9);
  rd(d, r::kIntStatus);
  int ready = 0;
  for (int i = 0; i < 100; ++i) {
    c.run_ms(1);
    ready += rd(d, r::kIntStatus) & 1;
  }
  EXPECT_EQ(ready, 10);
  EXPECT_EQ(rd(d, r::kIntStatus), 0);
}

// GIVEN a burst read in progress (+-8 g: 4096 LSB/g) WHEN the chip samples during it THEN the bytes
// still come from one sample (the update waits for CS release).
TEST(VirtualIcm20602, GivenSampleDuringBurstWhenReadingThenBurstIsConsistent) {
  VirtualIcm20602 d(ideal(), 1);
  Clock c{d};
  driver_init(c);
  c.truth.f_S = {1.0, 0, 0};
  c.run_ms(5);
  d.select();
  d.transfer(r::kAccelXoutH | r::kReadFlag);
  const uint8_t hi = d.transfer(0);
  c.truth.f_S = {5.0, 0, 0};
  c.run_ms(5);
  const uint8_t lo = d.transfer(0);
  d.deselect();
  const int16_t v = static_cast<int16_t>((hi << 8) | lo);
  EXPECT_EQ(v, static_cast<int16_t>(std::lround(1.0 / sensors::kStandardGravity * 4096.0)));
  EXPECT_EQ(static_cast<int16_t>((rd(d, r::kAccelXoutH) << 8) | rd(d, r::kAccelXoutH + 1)),
            static_cast<int16_t>(std::lround(5.0 / sensors::kStandardGravity * 4096.0)));
}

}  // namespace
}  // namespace armtwin::sim::bus
