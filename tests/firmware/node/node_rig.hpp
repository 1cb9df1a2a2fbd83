// A node on scripted chips (fake_chips.hpp) for the fault and calibration tests: it ticks at
// 1 kHz on node time and the chips' readings get a little noise each tick, as real ones do.
#pragma once

#include <cmath>
#include <cstdint>

#include "firmware/node/node_core.hpp"
#include "sim/sensors/random.hpp"
#include "tests/firmware/node/fake_chips.hpp"

namespace armtwin::firmware::node::testing {

using drivers::Status;
using firmware::testing::FakeAk;
using firmware::testing::FakeClock;
using firmware::testing::FakeIcm;

inline constexpr double kDeg = M_PI / 180.0;

inline bool has(uint32_t word, HealthBit b) {
  return (word & health_mask(b)) != 0;
}

// One node on the scripted chips, ticking at 1 kHz on node time; the chips' readings get a
// little noise each tick (as real ones do: the stuck checks must not fire on them).
struct Rig {
  explicit Rig(const NodeParams& p = NodeParams{}, uint64_t seed = 1)
      : core(imu, mag, clock, p), rng(seed) {}

  Status power_up(uint32_t boots = 0) {
    const Status s = core.power_up(boots);
    tick = static_cast<uint32_t>((clock.t_us + 999) / 1000);  // the first tick after the boot
    return s;
  }
  void step() {
    clock.t_us = uint64_t{tick} * 1000;
    if (noisy) {
      for (int i = 0; i < 7; ++i) {
        if (i == 3) continue;
        imu.raw[i] = clamp16(imu_base[i] + noise(2));
      }
      for (int i = 0; i < 3; ++i) mag.raw[i] = clamp16(mag_base[i] + noise(1));
    }
    core.tick(tick, clock.t_us);
    ++tick;
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) step();
  }
  static int16_t clamp16(int v) {
    return static_cast<int16_t>(v > INT16_MAX ? INT16_MAX : v < INT16_MIN ? INT16_MIN : v);
  }
  int noise(int amplitude) {
    return static_cast<int>(rng.next_u64() % static_cast<uint64_t>(2 * amplitude + 1)) - amplitude;
  }
  uint32_t word() const { return core.status_word(); }
  const HealthCounters& counters() const { return core.health().counters(); }
  HealthAction action(HealthBit b) const { return core.health().record(b).action; }

  FakeClock clock;
  FakeIcm imu{clock};
  FakeAk mag;
  NodeCore core;
  sim::sensors::Rng rng;
  uint32_t tick = 0;
  bool noisy = true;
  int imu_base[7] = {0, 0, 4096, 0, 0, 0, 0};  // level at rest, +1 g on z
  int mag_base[3] = {100, 10, -120};
};

// A rig after power-up and calibration (1000 ticks), running.
struct RunningRig : Rig {
  explicit RunningRig(const NodeParams& p = NodeParams{}) : Rig(p) {
    EXPECT_EQ(power_up(), Status::kOk);
    run(1001);
    EXPECT_EQ(core.phase(), NodePhase::kRunning);
  }
};

}  // namespace armtwin::firmware::node::testing
