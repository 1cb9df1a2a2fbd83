// The drivers' start-up waits on a node clock that runs fast (docs/firmware.md, "Drivers"): no
// padding of the firmware's parameters, the ICM-20602's reset is polled until it has ended, so
// the chip takes the wake-up write and its data registers run.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/ports/host/simulated_system.hpp"
#include "firmware/ports/host/synthetic_truth.hpp"
#include "sim/bus/virtual_icm20602.hpp"

namespace armtwin::firmware::host {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The nodes at rest for 2.5 s with the given clock errors; the last estimates.
struct Booted {
  bool awake[2] = {};
  drivers::Status status[2] = {};
  node::NodePhase phase[2] = {};
  float rpy[2][3] = {};
  node::MasterPhase master = node::MasterPhase::kPowerUp;
};
Booted boot(double master_ppm, double slave_ppm) {
  SimulatedSystemParams p;
  p.seed = 5;
  p.node[0].clock.frequency_error_ppm = master_ppm;
  p.node[1].clock.frequency_error_ppm = slave_ppm;
  SimulatedSystem sys(p);
  SyntheticNodeMotion still;
  for (int64_t k = 0; k < 2500; ++k) sys.step(synthetic_sample(still, still, k));
  Booted b;
  for (int n = 0; n < 2; ++n) {
    const auto node = static_cast<sim::Node>(n);
    b.awake[n] = !sys.imu_chip(node)->asleep();
    b.status[n] = sys.power_up_status(node);
    b.phase[n] = sys.core(node).phase();
    for (int i = 0; i < 3; ++i) b.rpy[n][i] = sys.core(node).output().rpy_after[i];
  }
  b.master = sys.master().phase();
  return b;
}

TEST(ClockMargin, GivenNodeClocksRunningFastWhenTheNodesBootUnpaddedThenBothImusRun) {
  // GIVEN the reference: ideal clocks, the same chips (seed)
  const Booted ideal = boot(0, 0);
  // WHEN the master runs 40 ppm and the slave 40 ppm or 2 % fast (an HSI twice beyond its
  // tolerance): their 100 ms waits end 4 us and about 2 ms inside the chips' 100 ms reset
  for (const double slave_ppm : {40.0, 20000.0}) {
    const Booted b = boot(40, slave_ppm);
    // THEN both chips are awake and both nodes run, with the attitude of the ideal-clock run
    // (the chips' own offsets tilt both alike; the clocks change the samples' instants only)
    for (int n = 0; n < 2; ++n) {
      EXPECT_EQ(b.status[n], drivers::Status::kOk) << slave_ppm;
      EXPECT_TRUE(b.awake[n]) << slave_ppm;
      EXPECT_EQ(b.phase[n], node::NodePhase::kRunning) << slave_ppm;
      for (int i = 0; i < 2; ++i)
        EXPECT_NEAR(b.rpy[n][i], ideal.rpy[n][i], 0.2 * kDeg) << slave_ppm;
    }
    EXPECT_EQ(b.master, node::MasterPhase::kRunning);
  }
}

}  // namespace
}  // namespace armtwin::firmware::host
