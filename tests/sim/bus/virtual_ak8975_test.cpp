#include "sim/bus/virtual_ak8975.hpp"
#include "tests/sim/bus/chip_time.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace armtwin::sim::bus {
namespace {

namespace r = ak8975_reg;
using sensors::Ak8975Params;

struct Rig {
  explicit Rig(const Ak8975Params& p = Ak8975Params{}) : dev(p, 1) { bus.attach(dev); }
  VirtualAk8975 dev;
  I2cBus bus;
  testing::ChipTime<VirtualAk8975> time{dev};
  NodeTruth& truth = time.truth;
  void run_ms(int ms) { time.run_ms(ms); }
  bool wr(uint8_t reg, uint8_t v) {
    const uint8_t b[2] = {reg, v};
    return bus.write(r::kAddress, b, 2);
  }
  uint8_t rd(uint8_t reg) {
    uint8_t v = 0xEE;
    bus.write(r::kAddress, &reg, 1);
    bus.read(r::kAddress, &v, 1);
    return v;
  }
  void burst(uint8_t reg, uint8_t* out, std::size_t n) {
    bus.write(r::kAddress, &reg, 1);
    bus.read(r::kAddress, out, n);
  }
};

Ak8975Params quiet() {
  Ak8975Params p;
  p.enable.noise = false;
  p.enable.mounting = false;
  p.asa = {128, 128, 128};
  return p;
}

// GIVEN the chip at 0x0C WHEN WIA is read THEN 0x48; an absent address NACKs.
TEST(VirtualAk8975, GivenBusWhenWiaReadThen0x48AndAbsentAddressNacks) {
  Rig rig;
  EXPECT_EQ(rig.rd(r::kWia), 0x48);
  uint8_t v;
  EXPECT_FALSE(rig.bus.read(0x0D, &v, 1));
  const uint8_t reg = 0;
  EXPECT_FALSE(rig.bus.write(0x68, &reg, 1));
}

// GIVEN a single measurement started at t = 0 (conversion 7.3 ms) WHEN ST1 is polled every 1 ms
// THEN DRDY is 0 through 7 ms and 1 at 8 ms; CNTL is back to power-down; the burst 0x02..0x09 gives
// little-endian counts equal to round(m / 0.3) for m = (30, -45, 60) uT; DRDY then clears.
TEST(VirtualAk8975, GivenSingleMeasurementWhenPollingThenDrdyAfterConversionTime) {
  Rig rig(quiet());
  rig.truth.m_S = {30.0, -45.0, 60.0};
  EXPECT_TRUE(rig.wr(r::kCntl, r::kModeSingle));
  for (int ms = 1; ms <= 7; ++ms) {
    rig.run_ms(1);
    EXPECT_EQ(rig.rd(r::kSt1) & r::kSt1Drdy, 0) << ms << " ms";
  }
  rig.run_ms(1);
  EXPECT_EQ(rig.rd(r::kSt1) & r::kSt1Drdy, 1);
  EXPECT_EQ(rig.rd(r::kCntl), r::kModePowerDown);
  uint8_t b[8];
  rig.burst(r::kSt1, b, 8);
  EXPECT_EQ(b[0], r::kSt1Drdy);
  auto le = [&](int i) { return static_cast<int16_t>(b[i] | (b[i + 1] << 8)); };
  EXPECT_EQ(le(1), 100);
  EXPECT_EQ(le(3), -150);
  EXPECT_EQ(le(5), 200);
  EXPECT_EQ(b[7], 0);  // ST2: no overflow, no error
  EXPECT_EQ(rig.rd(r::kSt1), 0);
}

// GIVEN a field beyond +-1229 uT WHEN measured THEN ST2 has HOFL and the data are clamped.
TEST(VirtualAk8975, GivenOverflowWhenMeasuredThenHoflSet) {
  Rig rig(quiet());
  rig.truth.m_S = {0.0, 0.0, 2000.0};
  rig.wr(r::kCntl, r::kModeSingle);
  rig.run_ms(8);
  uint8_t b[8];
  rig.burst(r::kSt1, b, 8);
  EXPECT_EQ(b[7] & r::kSt2Hofl, r::kSt2Hofl);
  EXPECT_EQ(static_cast<int16_t>(b[5] | (b[6] << 8)), 4095);
}

// GIVEN power-down mode WHEN ASA is read THEN 0; in fuse-ROM mode the fuse values; back in
// power-down 0 again.
TEST(VirtualAk8975, GivenModesWhenAsaReadThenOnlyFuseRomModeShowsValues) {
  Rig rig;
  uint8_t b[3];
  rig.burst(r::kAsax, b, 3);
  EXPECT_EQ(b[0] | b[1] | b[2], 0);
  rig.wr(r::kCntl, r::kModeFuseRom);
  rig.burst(r::kAsax, b, 3);
  EXPECT_EQ(b[0], 0xAD);
  EXPECT_EQ(b[1], 0xAF);
  EXPECT_EQ(b[2], 0xA3);
  rig.wr(r::kCntl, r::kModePowerDown);
  EXPECT_EQ(rig.rd(r::kAsax), 0);
}

// GIVEN ASTC SELF set and self-test mode WHEN the measurement ends THEN the ASA-adjusted values
// meet the datasheet self-test criteria (-100 <= X, Y <= 100, -1000 <= Z <= -300).
TEST(VirtualAk8975, GivenSelfTestWhenMeasuredThenWithinDatasheetCriteria) {
  Rig rig;
  rig.truth.m_S = {20, 30, -40};
  rig.wr(r::kAstc, r::kAstcSelf);
  rig.wr(r::kCntl, r::kModeSelfTest);
  rig.run_ms(8);
  uint8_t b[6];
  rig.burst(r::kHxl, b, 6);
  const auto adj = rig.dev.model().adjustment();
  for (int i = 0; i < 3; ++i) {
    const double h = static_cast<int16_t>(b[2 * i] | (b[2 * i + 1] << 8)) * adj[i];
    if (i < 2) {
      EXPECT_GE(h, -100);
      EXPECT_LE(h, 100);
    } else {
      EXPECT_GE(h, -1000);
      EXPECT_LE(h, -300);
    }
  }
  rig.wr(r::kAstc, 0);
}

// GIVEN no fresh data WHEN the data registers are read THEN ST2 reports DERR once, then it clears.
TEST(VirtualAk8975, GivenNoFreshDataWhenDataReadThenDerrThenCleared) {
  Rig rig(quiet());
  uint8_t b[7];
  rig.burst(r::kHxl, b, 7);  // HXL..HZH, ST2
  EXPECT_EQ(b[6] & r::kSt2Derr, r::kSt2Derr);
  EXPECT_EQ(rig.rd(r::kSt2) & r::kSt2Derr, 0);
}

// GIVEN I2CDIS written WHEN the bus is used again THEN the chip NACKs until power-cycled.
TEST(VirtualAk8975, GivenI2cDisabledWhenAccessedThenNack) {
  Rig rig;
  rig.wr(r::kI2cDis, 0x01);
  uint8_t v;
  EXPECT_FALSE(rig.bus.read(r::kAddress, &v, 1));
  rig.dev.power_cycle();
  EXPECT_EQ(rig.rd(r::kWia), 0x48);
}

// GIVEN a chip at 0x0C on the bus WHEN a second device claims 0x0C THEN attach throws.
TEST(I2cBus, GivenTakenAddressWhenAttachingThenThrows) {
  Rig rig;
  VirtualAk8975 other(Ak8975Params{}, 2);
  EXPECT_THROW(rig.bus.attach(other), std::invalid_argument);
  VirtualAk8975 third(Ak8975Params{}, 3, 0x0D);
  rig.bus.attach(third);
  EXPECT_EQ(rig.bus.write(0x0D, nullptr, 0), true);
}

// GIVEN a WIA override WHEN read THEN the override (the firmware tests a wrong chip with it).
TEST(VirtualAk8975, GivenWiaOverrideWhenReadThenOverride) {
  Ak8975Params p;
  p.wia = 0x00;
  Rig rig(p);
  EXPECT_EQ(rig.rd(r::kWia), 0x00);
}

// GIVEN the register pointer at 0x0C WHEN two bytes are read THEN it wraps to 0x00 (WIA).
TEST(VirtualAk8975, GivenPointerAtAstcWhenReadingOnThenWrapsToWia) {
  Rig rig;
  uint8_t b[2];
  rig.burst(r::kAstc, b, 2);
  EXPECT_EQ(b[1], 0x48);
}

}  // namespace
}  // namespace armtwin::sim::bus
