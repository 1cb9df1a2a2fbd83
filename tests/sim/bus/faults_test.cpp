// Faults injected into the virtual chips (sim/bus/faults.hpp): each kind changes what the bus
// reads inside its window as specified and nothing outside it. The reference is a second chip of
// the same seed without faults, driven by the same transactions.
#include "sim/bus/faults.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <tuple>
#include <utility>
#include <vector>

#include "sim/bus/virtual_ak8975.hpp"
#include "sim/bus/virtual_icm20602.hpp"
#include "tests/sim/bus/icm_access.hpp"

namespace armtwin::sim::bus {
namespace {

constexpr int64_t kMs = 1'000'000;

// ---------------------------------------------------------------------------------------------
// ICM-20602

namespace ir = icm20602_reg;

using testing::rd;
using testing::wr;
using Burst = std::array<uint8_t, 14>;
Burst burst(SpiDevice& d) {
  Burst b{};
  testing::burst(d, ir::kAccelXoutH, b.data(), static_cast<int>(b.size()));
  return b;
}
int16_t be(const Burst& b, int i) {
  return static_cast<int16_t>(static_cast<uint16_t>(b[i] << 8) | b[i + 1]);
}
bool all_ff(const Burst& b) {
  for (uint8_t v : b)
    if (v != 0xFF) return false;
  return true;
}

// A moving node, so consecutive samples differ.
NodeTruth truth_at(int64_t t_ns) {
  NodeTruth n;
  const double t = static_cast<double>(t_ns) * 1e-9;
  n.omega_S = {0.5 + 20 * t, -0.3, 0.2 * t};
  n.f_S = {1.0 + 20 * t, -2.0, 9.0};
  n.m_S = {20.0 + 500 * t, -30.0, 40.0};
  return n;
}

// The chip and its reference, initialised as the firmware's driver does, then read every 1 ms.
struct ImuPair {
  explicit ImuPair(std::vector<ChipFault> faults, uint64_t seed = 7)
      : dev(sensors::Icm20602Params{}, seed), ref(sensors::Icm20602Params{}, seed) {
    dev.set_faults(ChipFaults(std::move(faults), seed, FaultChip::kIcm20602));
  }
  VirtualIcm20602 dev, ref;
  int64_t t_ns = 0;
  void step() {
    t_ns += kMs;
    dev.advance(truth_at(t_ns), t_ns);
    ref.advance(truth_at(t_ns), t_ns);
  }
  void init() {
    for (VirtualIcm20602* d : {&dev, &ref}) wr(*d, ir::kPwrMgmt1, 0x80);
    for (int i = 0; i < 100; ++i) step();
    for (VirtualIcm20602* d : {&dev, &ref}) {
      wr(*d, ir::kPwrMgmt1, 0x01);
      wr(*d, ir::kGyroConfig, 0x18);
      wr(*d, ir::kAccelConfig, 0x10);
    }
    step();
  }
};

// Bursts of both chips, one per ms, from t = 101 ms to `until_ms`.
struct Trace {
  std::vector<int64_t> t_ns;
  std::vector<Burst> dev, ref;
};
Trace trace(ImuPair& p, int until_ms) {
  Trace tr;
  while (p.t_ns < until_ms * kMs) {
    p.step();
    tr.t_ns.push_back(p.t_ns);
    tr.dev.push_back(burst(p.dev));
    tr.ref.push_back(burst(p.ref));
  }
  return tr;
}

ChipFault fault(ChipFaultKind k, int start_ms, int stop_ms, double rate = 1.0, uint8_t id = 0) {
  ChipFault f;
  f.kind = k;
  f.start_ns = start_ms * kMs;
  f.stop_ns = stop_ms < 0 ? kForever : stop_ms * kMs;
  f.rate = rate;
  f.id = id;
  return f;
}

// GIVEN transient SPI errors at rate 0.3 over [200 ms, 400 ms) WHEN the burst is read every ms
// THEN outside the window every burst equals the reference's; inside, each is either the
// reference's or all 0xFF (MISO floating), the 0xFF ones are exactly the injected count, and
// their share over the 200 reads lies within 0.3 +- 0.1 (3.1 binomial sigma); a second run of the
// same seed gives the same bursts byte for byte.
TEST(ChipFaults, GivenTransientSpiErrorsWhenBurstReadThenSomeReadsFloatHighOnlyInTheWindow) {
  auto run = [] {
    ImuPair p({fault(ChipFaultKind::kTransient, 200, 400, 0.3)});
    p.init();
    Trace tr = trace(p, 500);
    return std::make_pair(tr, p.dev.faults().injected(ChipFaultKind::kTransient));
  };
  const auto [tr, injected] = run();
  int failed = 0, in_window = 0;
  for (size_t i = 0; i < tr.dev.size(); ++i) {
    const bool in = tr.t_ns[i] >= 200 * kMs && tr.t_ns[i] < 400 * kMs;
    if (!in) {
      EXPECT_EQ(tr.dev[i], tr.ref[i]) << "t = " << tr.t_ns[i] / kMs << " ms";
      continue;
    }
    ++in_window;
    if (all_ff(tr.dev[i])) {
      ++failed;
    } else {
      EXPECT_EQ(tr.dev[i], tr.ref[i]) << "t = " << tr.t_ns[i] / kMs << " ms";
    }
  }
  EXPECT_EQ(in_window, 200);
  EXPECT_EQ(static_cast<uint64_t>(failed), injected);
  EXPECT_NEAR(failed / 200.0, 0.3, 0.1);
  const auto [tr2, injected2] = run();
  EXPECT_EQ(tr2.dev, tr.dev);
  EXPECT_EQ(injected2, injected);
}

// GIVEN an absent IMU over [0, 150 ms) WHEN the driver's init runs inside the window THEN
// WHO_AM_I reads 0xFF, the wake-up write is lost (the chip stays asleep); after the window the
// chip answers again: WHO_AM_I 0x12.
TEST(ChipFaults, GivenAbsentImuWhenInitialisedInTheWindowThenNoAnswerAndWritesLost) {
  ImuPair p({fault(ChipFaultKind::kAbsent, 0, 150)});
  p.init();
  EXPECT_EQ(rd(p.dev, ir::kWhoAmI), 0xFF);
  EXPECT_EQ(rd(p.ref, ir::kWhoAmI), 0x12);
  EXPECT_TRUE(p.dev.asleep());
  EXPECT_FALSE(p.ref.asleep());
  while (p.t_ns < 150 * kMs) p.step();
  EXPECT_EQ(rd(p.dev, ir::kWhoAmI), 0x12);
  EXPECT_GT(p.dev.faults().injected(ChipFaultKind::kAbsent), 0u);
}

// GIVEN an IMU that stops answering at 300 ms WHEN the burst is read every ms THEN it equals the
// reference's before and reads all 0xFF from 300 ms on, one injection per burst.
TEST(ChipFaults, GivenImuStopWhenBurstReadThenAllOnesFromTheStart) {
  ImuPair p({fault(ChipFaultKind::kStop, 300, -1)});
  p.init();
  const uint64_t before = p.dev.faults().injected(ChipFaultKind::kStop);
  const Trace tr = trace(p, 400);
  int stopped = 0;
  for (size_t i = 0; i < tr.dev.size(); ++i) {
    if (tr.t_ns[i] < 300 * kMs) {
      EXPECT_EQ(tr.dev[i], tr.ref[i]);
    } else {
      EXPECT_TRUE(all_ff(tr.dev[i])) << "t = " << tr.t_ns[i] / kMs << " ms";
      ++stopped;
    }
  }
  EXPECT_EQ(before, 0u);
  EXPECT_EQ(stopped, 101);  // 300 ms to 400 ms inclusive
  EXPECT_EQ(p.dev.faults().injected(ChipFaultKind::kStop), 101u);
}

// GIVEN a wrong identity 0x71 over [200 ms, 300 ms) WHEN WHO_AM_I is read THEN 0x71 inside the
// window (each read counted) and 0x12 outside.
TEST(ChipFaults, GivenWrongImuIdWhenWhoAmIReadThenTheFaultsIdInTheWindowOnly) {
  ImuPair p({fault(ChipFaultKind::kWrongId, 200, 300, 1.0, 0x71)});
  p.init();
  EXPECT_EQ(rd(p.dev, ir::kWhoAmI), 0x12);
  while (p.t_ns < 200 * kMs) p.step();
  EXPECT_EQ(rd(p.dev, ir::kWhoAmI), 0x71);
  EXPECT_EQ(rd(p.dev, ir::kWhoAmI), 0x71);
  while (p.t_ns < 300 * kMs) p.step();
  EXPECT_EQ(rd(p.dev, ir::kWhoAmI), 0x12);
  EXPECT_EQ(p.dev.faults().injected(ChipFaultKind::kWrongId), 2u);
}

// GIVEN stuck readings over [200 ms, 300 ms) WHEN the burst is read every ms THEN inside the
// window it repeats the last burst before 200 ms (the reference's at 199 ms) while the
// reference's changes; after the window it equals the reference's again.
TEST(ChipFaults, GivenStuckImuWhenBurstReadThenTheLastValueBeforeTheWindowRepeats) {
  ImuPair p({fault(ChipFaultKind::kStuck, 200, 300)});
  p.init();
  const Trace tr = trace(p, 400);
  Burst last_before{};
  for (size_t i = 0; i < tr.dev.size(); ++i) {
    const int64_t t = tr.t_ns[i];
    if (t < 200 * kMs) {
      EXPECT_EQ(tr.dev[i], tr.ref[i]);
      last_before = tr.ref[i];
    } else if (t < 300 * kMs) {
      EXPECT_EQ(tr.dev[i], last_before) << "t = " << t / kMs << " ms";
      EXPECT_NE(tr.ref[i], last_before) << "t = " << t / kMs << " ms";
    } else {
      EXPECT_EQ(tr.dev[i], tr.ref[i]) << "t = " << t / kMs << " ms";
    }
  }
  EXPECT_EQ(p.dev.faults().injected(ChipFaultKind::kStuck), 100u);
}

// GIVEN accelerometer saturation over [200 ms, 300 ms) WHEN the burst is read THEN inside the
// window each accelerometer axis reads 32767 or -32768 with the sign of the reference's count,
// temperature and gyro equal the reference's; outside everything equals the reference's. The
// same for the gyro.
TEST(ChipFaults, GivenSaturationWhenBurstReadThenTheAxesAtFullScaleWithTheReadingsSign) {
  for (const auto kind : {ChipFaultKind::kSaturateAcc, ChipFaultKind::kSaturateGyro}) {
    SCOPED_TRACE(chip_fault_name(kind));
    const int first = kind == ChipFaultKind::kSaturateAcc ? 0 : 8;  // byte of the clipped x axis
    ImuPair p({fault(kind, 200, 300)});
    p.init();
    const Trace tr = trace(p, 400);
    for (size_t i = 0; i < tr.dev.size(); ++i) {
      const int64_t t = tr.t_ns[i];
      if (t < 200 * kMs || t >= 300 * kMs) {
        EXPECT_EQ(tr.dev[i], tr.ref[i]);
        continue;
      }
      for (int b = 0; b < 14; b += 2) {
        const int16_t ref = be(tr.ref[i], b);
        if (b >= first && b < first + 6) {
          EXPECT_EQ(be(tr.dev[i], b), ref >= 0 ? 32767 : -32768) << "byte " << b;
        } else {
          EXPECT_EQ(be(tr.dev[i], b), ref) << "byte " << b;
        }
      }
    }
    EXPECT_EQ(p.dev.faults().injected(kind), 100u);
  }
}

// ---------------------------------------------------------------------------------------------
// AK8975

namespace ar = ak8975_reg;

struct MagPair {
  explicit MagPair(std::vector<ChipFault> faults, uint64_t seed = 7)
      : dev(sensors::Ak8975Params{}, seed), ref(sensors::Ak8975Params{}, seed) {
    dev.set_faults(ChipFaults(std::move(faults), seed, FaultChip::kAk8975));
    bus_dev.attach(dev);
    bus_ref.attach(ref);
  }
  VirtualAk8975 dev, ref;
  I2cBus bus_dev, bus_ref;
  int64_t t_ns = 0;
  void step_ms(int ms) {
    for (int i = 0; i < ms; ++i) {
      t_ns += kMs;
      dev.advance(truth_at(t_ns), t_ns);
      ref.advance(truth_at(t_ns), t_ns);
    }
  }
};

struct MagTrace {
  std::vector<int64_t> t_ns;
  std::vector<std::vector<uint8_t>> dev, ref;
};
// Measurements of both chips, one every 10 ms, until `until_ms`.
MagTrace mag_trace(MagPair& p, int until_ms) {
  MagTrace tr;
  while (p.t_ns < until_ms * kMs) {
    std::vector<uint8_t> d, r;
    const uint8_t start[2] = {ar::kCntl, ar::kModeSingle};
    const bool ok_d = p.bus_dev.write(ar::kAddress, start, 2);
    const bool ok_r = p.bus_ref.write(ar::kAddress, start, 2);
    p.step_ms(9);
    const uint8_t reg = ar::kSt1;
    d.resize(8);
    r.resize(8);
    if (!(ok_d && p.bus_dev.write(ar::kAddress, &reg, 1) &&
          p.bus_dev.read(ar::kAddress, d.data(), 8)))
      d.clear();
    if (!(ok_r && p.bus_ref.write(ar::kAddress, &reg, 1) &&
          p.bus_ref.read(ar::kAddress, r.data(), 8)))
      r.clear();
    tr.t_ns.push_back(p.t_ns);
    tr.dev.push_back(d);
    tr.ref.push_back(r);
    p.step_ms(1);
  }
  return tr;
}

// GIVEN I2C transient errors at rate 0.4 over [100 ms, 300 ms) WHEN single-byte reads are made
// every ms THEN outside the window none NACKs; inside, the NACKs equal the injected count, their
// share of the 200 transactions lies within 0.4 +- 0.1 (2.9 sigma); a second run of the same
// seed NACKs the same transactions.
TEST(ChipFaults, GivenTransientI2cErrorsWhenReadThenNacksOnlyInTheWindow) {
  auto run = [] {
    MagPair p({fault(ChipFaultKind::kTransient, 100, 300, 0.4)});
    std::vector<bool> acked;
    int nacks_outside = 0;
    while (p.t_ns < 400 * kMs) {
      p.step_ms(1);
      uint8_t v = 0;
      const bool ok = p.bus_dev.read(ar::kAddress, &v, 1);
      const bool in = p.t_ns >= 100 * kMs && p.t_ns < 300 * kMs;
      if (in) acked.push_back(ok);
      if (!in && !ok) ++nacks_outside;
    }
    return std::make_tuple(acked, nacks_outside,
                           p.dev.faults().injected(ChipFaultKind::kTransient));
  };
  const auto [acked, nacks_outside, injected] = run();
  int nacks = 0;
  for (bool ok : acked) nacks += ok ? 0 : 1;
  EXPECT_EQ(acked.size(), 200u);
  EXPECT_EQ(nacks_outside, 0);
  EXPECT_EQ(static_cast<uint64_t>(nacks), injected);
  EXPECT_NEAR(nacks / 200.0, 0.4, 0.1);
  EXPECT_EQ(std::get<0>(run()), acked);
}

// GIVEN an absent magnetometer over [0, 50 ms) WHEN WIA is read THEN the address NACKs in the
// window and answers 0x48 after it; a wrong identity 0x00 over [100, 200 ms) reads 0x00 there.
TEST(ChipFaults, GivenAbsentOrWrongMagnetometerWhenWiaReadThenNackOrTheFaultsId) {
  MagPair p(
      {fault(ChipFaultKind::kAbsent, 0, 50), fault(ChipFaultKind::kWrongId, 100, 200, 1.0, 0x00)});
  auto wia = [&](I2cBus& bus, bool* ok) {
    uint8_t v = 0xEE;
    const uint8_t reg = ar::kWia;
    *ok = bus.write(ar::kAddress, &reg, 1) && bus.read(ar::kAddress, &v, 1);
    return v;
  };
  bool ok = true;
  wia(p.bus_dev, &ok);
  EXPECT_FALSE(ok);
  p.step_ms(50);
  EXPECT_EQ(wia(p.bus_dev, &ok), 0x48);
  EXPECT_TRUE(ok);
  p.step_ms(50);
  EXPECT_EQ(wia(p.bus_dev, &ok), 0x00);
  EXPECT_TRUE(ok);
  p.step_ms(100);
  EXPECT_EQ(wia(p.bus_dev, &ok), 0x48);
  EXPECT_EQ(p.dev.faults().injected(ChipFaultKind::kAbsent), 1u);  // the write NACKed
  EXPECT_EQ(p.dev.faults().injected(ChipFaultKind::kWrongId), 1u);
}

// GIVEN DERR (rate 1) over [100 ms, 200 ms) WHEN measurements run every 10 ms THEN those that end
// in the window read ST2 with DERR and the reference's data; the others equal the reference's.
// HOFL alike with ST2.HOFL.
TEST(ChipFaults, GivenDerrOrHoflWhenMeasuredThenSt2FlagsOnlyInTheWindow) {
  for (const auto kind : {ChipFaultKind::kDerr, ChipFaultKind::kHofl}) {
    SCOPED_TRACE(chip_fault_name(kind));
    const uint8_t bit = kind == ChipFaultKind::kDerr ? ar::kSt2Derr : ar::kSt2Hofl;
    MagPair p({fault(kind, 100, 200)});
    const MagTrace tr = mag_trace(p, 300);
    int flagged = 0;
    for (size_t i = 0; i < tr.dev.size(); ++i) {
      ASSERT_EQ(tr.dev[i].size(), 8u);
      ASSERT_EQ(tr.ref[i].size(), 8u);
      // The conversion ends 7.3 ms after the start, 1.7 ms before this read.
      const int64_t end_ns = tr.t_ns[i] - 1 * kMs;
      const bool in = end_ns >= 100 * kMs && end_ns < 200 * kMs;
      std::vector<uint8_t> expect = tr.ref[i];
      if (in) {
        expect[7] |= bit;
        ++flagged;
      }
      EXPECT_EQ(tr.dev[i], expect) << "t = " << tr.t_ns[i] / kMs << " ms";
    }
    EXPECT_EQ(flagged, 10);
    EXPECT_EQ(p.dev.faults().injected(kind), 10u);
  }
}

// GIVEN stuck readings over [100 ms, 200 ms) WHEN measurements run every 10 ms THEN DRDY still
// comes, the data of the measurements ending in the window repeat the last one before it, and
// after the window they equal the reference's again.
TEST(ChipFaults, GivenStuckMagnetometerWhenMeasuredThenTheDataRepeat) {
  MagPair p({fault(ChipFaultKind::kStuck, 100, 200)});
  const MagTrace tr = mag_trace(p, 300);
  std::vector<uint8_t> last;
  for (size_t i = 0; i < tr.dev.size(); ++i) {
    ASSERT_EQ(tr.dev[i].size(), 8u);
    const int64_t end_ns = tr.t_ns[i] - 1 * kMs;
    const bool in = end_ns >= 100 * kMs && end_ns < 200 * kMs;
    EXPECT_EQ(tr.dev[i][0], ar::kSt1Drdy);
    if (in) {
      EXPECT_EQ(std::vector<uint8_t>(tr.dev[i].begin() + 1, tr.dev[i].begin() + 7), last);
      EXPECT_NE(std::vector<uint8_t>(tr.ref[i].begin() + 1, tr.ref[i].begin() + 7), last);
    } else {
      EXPECT_EQ(tr.dev[i], tr.ref[i]);
      if (end_ns < 100 * kMs) last.assign(tr.ref[i].begin() + 1, tr.ref[i].begin() + 7);
    }
  }
  EXPECT_EQ(p.dev.faults().injected(ChipFaultKind::kStuck), 10u);
}

// GIVEN two faults of one kind WHEN their seeds are derived THEN each has its own stream, and the
// chips and nodes get unrelated streams too.
TEST(ChipFaults, GivenFaultsWhenSeededThenEachStreamDiffers) {
  const uint64_t s = sensors::node_seed(1, 0);
  EXPECT_NE(fault_seed(s, FaultChip::kIcm20602, 0), fault_seed(s, FaultChip::kIcm20602, 1));
  EXPECT_NE(fault_seed(s, FaultChip::kIcm20602, 0), fault_seed(s, FaultChip::kAk8975, 0));
  EXPECT_NE(fault_seed(s, FaultChip::kIcm20602, 0),
            fault_seed(sensors::node_seed(1, 1), FaultChip::kIcm20602, 0));
}

}  // namespace
}  // namespace armtwin::sim::bus
