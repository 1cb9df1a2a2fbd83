// The drivers against the register-level virtual chips of sim/bus.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/drivers/ak8975.hpp"
#include "firmware/drivers/icm20602.hpp"
#include "firmware/ports/host/bus_adapters.hpp"
#include "firmware/ports/host/synthetic_truth.hpp"
#include "sim/bus/virtual_ak8975.hpp"
#include "sim/bus/virtual_icm20602.hpp"

namespace armtwin::firmware::drivers {
namespace {

using host::HostI2c;
using host::HostSpi;

// A clock whose delays let the chips' simulated time pass with the truth held still.
class ChipClock final : public hal::Clock {
 public:
  ChipClock(sim::bus::VirtualIcm20602* imu, sim::bus::VirtualAk8975* mag, sim::NodeTruth truth)
      : imu_(imu), mag_(mag), truth_(truth) {
    run_to(0);
  }
  uint64_t micros() const override { return static_cast<uint64_t>(t_ns_ / 1000); }
  void delay_us(uint32_t us) override { run_to(t_ns_ + int64_t{us} * 1000); }
  void run_to(int64_t t_ns) {
    t_ns_ = t_ns;
    if (imu_) imu_->advance(truth_, t_ns);
    if (mag_) mag_->advance(truth_, t_ns);
  }

 private:
  sim::bus::VirtualIcm20602* imu_;
  sim::bus::VirtualAk8975* mag_;
  sim::NodeTruth truth_;
  int64_t t_ns_ = 0;
};

sim::NodeTruth level_at_rest() {
  return host::synthetic_node_truth({}, 0.0);
}

// An ICM-20602 driver on the virtual chip over SPI, the chip level at rest.
struct ImuRig {
  ImuRig(const sim::sensors::Icm20602Params& p, uint64_t seed) : chip(p, seed) {}
  sim::bus::VirtualIcm20602 chip;
  HostSpi spi{&chip};
  ChipClock clock{&chip, nullptr, level_at_rest()};
  Icm20602 imu{spi, clock};
};

// An AK8975 driver on the virtual chip, attached to the I2C bus before the driver is made, the
// chip held at `truth`.
struct MagRig {
  MagRig(const sim::sensors::Ak8975Params& p, uint64_t seed,
         const sim::NodeTruth& truth = level_at_rest())
      : chip(p, seed), attached((bus.attach(chip), true)), clock(nullptr, &chip, truth) {}
  sim::bus::VirtualAk8975 chip;
  sim::bus::I2cBus bus;
  bool attached;
  HostI2c i2c{bus};
  ChipClock clock;
  Ak8975 mag{i2c, clock};
};

TEST(Icm20602Driver, GivenTheVirtualChipWhenInitialisedThenItIsConfiguredAsThePaperUsesIt) {
  ImuRig rig(sim::sensors::Icm20602Params{}, 7);
  ASSERT_EQ(rig.imu.init(), Status::kOk);
  EXPECT_EQ(rig.imu.who_am_i(), 0x12);
  EXPECT_EQ(rig.chip.peek(icm20602::kPwrMgmt1), 0x01);      // awake, CLKSEL = 1
  EXPECT_EQ(rig.chip.peek(icm20602::kI2cIf) & 0x40, 0x40);  // I2C disabled
  EXPECT_EQ(rig.chip.peek(icm20602::kGyroConfig), 0x18);    // FS_SEL 3: +-2000 dps
  EXPECT_EQ(rig.chip.peek(icm20602::kAccelConfig), 0x10);   // ACCEL_FS_SEL 2: +-8 g
  EXPECT_EQ(rig.chip.peek(icm20602::kConfig) & 0x07, 1);    // DLPF_CFG 1
  EXPECT_EQ(rig.chip.peek(icm20602::kSmplrtDiv), 0);        // 1 kHz
  EXPECT_FALSE(rig.chip.asleep());
}

TEST(Icm20602Driver, GivenALevelChipAtRestWhenReadThenCountsMatchTheChipAndSiValuesShowGravity) {
  ImuRig rig(sim::sensors::Icm20602Params{}, 11);
  ASSERT_EQ(rig.imu.init(), Status::kOk);
  rig.clock.run_to(200000000);  // 200 ms: the DLPF has settled
  ImuSample s;
  ASSERT_EQ(rig.imu.read(s), Status::kOk);
  const auto& shown = rig.chip.shown();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(s.raw[i], shown.accel_counts[i]);  // big-endian decode
    EXPECT_EQ(s.raw[4 + i], shown.gyro_counts[i]);
    // SI by hand: counts * 9.80665 / 4096 and counts / 16.4 * pi / 180.
    EXPECT_NEAR(s.f_S[i], shown.accel_counts[i] * 9.80665 / 4096.0, 1e-5);
    EXPECT_NEAR(s.omega_S[i], shown.gyro_counts[i] / 16.4 * M_PI / 180.0, 1e-6);
  }
  EXPECT_EQ(s.raw[3], shown.temp_counts);
  // Gravity on +z within the chip's offsets (tens of mg): 0.1 g.
  EXPECT_NEAR(s.f_S[2], 9.80665, 0.98);
  EXPECT_NEAR(s.f_S[0], 0.0, 0.98);
  // Gyro at rest within a few dps of offset.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(s.omega_S[i], 0.0, 5.0 * M_PI / 180.0);
}

TEST(Icm20602Driver, GivenAChipWithAnotherWhoAmIWhenInitialisedThenWrongIdIsReported) {
  sim::sensors::Icm20602Params p;
  p.who_am_i = 0x11;
  ImuRig rig(p, 7);
  EXPECT_EQ(rig.imu.init(), Status::kWrongId);
  ImuSample s;
  EXPECT_EQ(rig.imu.read(s), Status::kNotInitialised);  // never used after a failed init
}

TEST(Icm20602Driver, GivenNoChipOnTheBusWhenInitialisedThenNoDeviceIsReported) {
  HostSpi spi(nullptr);
  ChipClock clock(nullptr, nullptr, level_at_rest());
  Icm20602 imu(spi, clock);
  EXPECT_EQ(imu.init(), Status::kNoDevice);
  ImuSample s;
  EXPECT_EQ(imu.read(s), Status::kNotInitialised);
}

TEST(Ak8975Driver, GivenTheVirtualChipWhenInitialisedThenWiaAndTheFuseRomAreRead) {
  MagRig rig(sim::sensors::Ak8975Params{}, 3);
  ASSERT_EQ(rig.mag.init(), Status::kOk);
  EXPECT_EQ(rig.mag.wia(), 0x48);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(rig.mag.asa()[i], rig.chip.model().fuse_asa()[i]);
  EXPECT_EQ(rig.chip.mode(), ak8975::kModePowerDown);
}

TEST(Ak8975Driver, GivenAChipWithAnotherWiaWhenInitialisedThenWrongIdIsReported) {
  sim::sensors::Ak8975Params p;
  p.wia = 0x49;
  MagRig rig(p, 3);
  EXPECT_EQ(rig.mag.init(), Status::kWrongId);
  MagSample m;
  EXPECT_FALSE(rig.mag.poll(20000, m));
}

TEST(Ak8975Driver, GivenNoChipAtTheAddressWhenInitialisedThenNoDeviceIsReported) {
  sim::bus::I2cBus bus;
  HostI2c i2c(bus);
  ChipClock clock(nullptr, nullptr, level_at_rest());
  Ak8975 mag(i2c, clock);
  EXPECT_EQ(mag.init(), Status::kNoDevice);
}

// Run the 1 kHz poll for `ms` milliseconds; returns the samples.
std::vector<MagSample> run_cycle(Ak8975& mag, ChipClock& clock, int64_t t0_us, int ms) {
  std::vector<MagSample> out;
  for (int k = 1; k <= ms; ++k) {
    const int64_t t_us = t0_us + k * 1000;
    clock.run_to(t_us * 1000);
    MagSample m;
    if (mag.poll(static_cast<uint64_t>(t_us), m)) out.push_back(m);
  }
  return out;
}

TEST(Ak8975Driver, GivenA1kHzLoopWhenPolledForOneSecondThenItMeasuresAboutEvery10msInSAxes) {
  const sim::NodeTruth truth = level_at_rest();
  MagRig rig(sim::sensors::Ak8975Params{}, 5, truth);
  ASSERT_EQ(rig.mag.init(), Status::kOk);
  const auto samples = run_cycle(rig.mag, rig.clock, 1000, 1000);
  // Start at tick k, first DRDY poll 9 ms later (conversion takes 7.3 ms), restart next tick:
  // one sample per 10 ticks.
  EXPECT_EQ(samples.size(), 100u);
  EXPECT_EQ(rig.mag.counters().timeouts + rig.mag.counters().bus_errors, 0u);
  // The last sample equals the chip's own decoding (ASA, then the mounting matrix into S).
  const auto& chip_sample = rig.chip.last_sample();
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(samples.back().raw[i], chip_sample.counts[i]);
    EXPECT_NEAR(samples.back().m_S[i], chip_sample.m_S_uT[i], 1e-3);
  }
  // And the field is the Earth's at a level node, within noise and quantisation (~1 uT).
  const Eigen::Vector3d m_W = host::earth_field_W_uT();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(samples.back().m_S[i], m_W[i], 1.5);
}

TEST(Ak8975Driver, GivenAFieldBeyondTheRangeWhenMeasuredThenTheOverflowIsCountedAndNotUsed) {
  sim::NodeTruth truth = level_at_rest();
  truth.m_S = Eigen::Vector3d(3000.0, 3000.0, 3000.0);  // far beyond +-1229 uT
  MagRig rig(sim::sensors::Ak8975Params{}, 5, truth);
  ASSERT_EQ(rig.mag.init(), Status::kOk);
  const auto samples = run_cycle(rig.mag, rig.clock, 1000, 100);
  EXPECT_EQ(samples.size(), 0u);
  EXPECT_GE(rig.mag.counters().overflows, 9u);
}

}  // namespace
}  // namespace armtwin::firmware::drivers
