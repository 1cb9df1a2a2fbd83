// The two roles with faults (docs/firmware.md, "Health"): nodes without their IMU still send,
// flagged; the master runs without a slave, notices a slave that restarts and a damaged link;
// both nodes' status words reach the host frame.
#include <gtest/gtest.h>

#include <deque>
#include <vector>

#include "firmware/link/decoder.hpp"
#include "firmware/node/roles.hpp"
#include "sim/sensors/random.hpp"
#include "tests/firmware/node/node_rig.hpp"

namespace armtwin::firmware::node {
namespace {

using drivers::Status;
using testing::FakeAk;
using testing::FakeClock;
using testing::FakeIcm;
using testing::has;

// A byte pipe: everything sent arrives at the next receive (the line's timing is not the
// subject here). `corrupt_every` > 0 flips a bit in every n-th byte.
class Pipe final : public hal::Uart {
 public:
  std::size_t send(const uint8_t* d, std::size_t n) override {
    if (cut) return n;  // the line is broken: the bytes go nowhere
    for (std::size_t i = 0; i < n; ++i) {
      uint8_t b = d[i];
      if (corrupt_every > 0 && ++count_ % corrupt_every == 0) b ^= 0x10;
      q_.push_back(b);
    }
    return n;
  }
  std::size_t receive(uint8_t* d, std::size_t max) override {
    std::size_t n = 0;
    while (n < max && !q_.empty()) {
      d[n++] = q_.front();
      q_.pop_front();
    }
    return n;
  }
  bool cut = false;
  uint64_t corrupt_every = 0;

 private:
  std::deque<uint8_t> q_;
  uint64_t count_ = 0;
};

struct Chips {
  FakeClock clock;
  FakeIcm imu{clock};
  FakeAk mag;
};

// Master and slave on scripted chips (a little noise each tick), ticking together.
struct System {
  System()
      : master_core(m.imu, m.mag, m.clock, {}),
        slave_core(s.imu, s.mag, s.clock, {}),
        master(master_core, link, host),
        slave(slave_core, link) {}

  void power_up() {
    master.power_up();
    slave.power_up();
    tick = static_cast<uint32_t>((std::max(m.clock.t_us, s.clock.t_us) + 999) / 1000);
  }
  void step() {
    for (Chips* c : {&m, &s}) {
      c->clock.t_us = uint64_t{tick} * 1000;
      for (int i : {0, 1, 4, 5, 6}) c->imu.raw[i] = static_cast<int16_t>(noise());
      c->imu.raw[2] = static_cast<int16_t>(4096 + noise());
      for (int i = 0; i < 3; ++i) c->mag.raw[i] = static_cast<int16_t>(50 * (i + 1) + noise());
    }
    if (slave_on) slave.tick(tick, uint64_t{tick} * 1000);
    master.tick(tick, uint64_t{tick} * 1000);
    uint8_t buf[256];
    for (std::size_t n; (n = host.receive(buf, sizeof buf)) > 0;) decoder.push(buf, n);
    ++tick;
  }
  void run(int n) {
    for (int i = 0; i < n; ++i) step();
  }
  int noise() { return static_cast<int>(rng.next_u64() % 5) - 2; }
  static void on_frame(const link::DecodedFrame& f, void* self) {
    if (f.header.type != link::FrameType::kHostJoint) return;
    link::HostJointPayload p;
    link::parse(f.payload, p);
    static_cast<System*>(self)->frames.push_back(p);
    static_cast<System*>(self)->seqs.push_back(f.header.seq);
  }

  Chips m, s;
  Pipe link, host;
  NodeCore master_core, slave_core;
  MasterNode master;
  SlaveNode slave;
  link::Decoder decoder{&System::on_frame, this};
  std::vector<link::HostJointPayload> frames;
  std::vector<uint16_t> seqs;
  sim::sensors::Rng rng{7};
  uint32_t tick = 0;
  bool slave_on = true;
};

TEST(RolesFaults, GivenAHealthyPairWhenRunThenBothStatusWordsAreZeroInTheHostFrames) {
  System sys;
  sys.power_up();
  sys.run(2000);
  ASSERT_FALSE(sys.frames.empty());
  const auto& f = sys.frames.back();
  EXPECT_EQ(f.status_U, 0u);
  EXPECT_EQ(f.status_F, 0u);
  EXPECT_EQ(f.fault_events_U, 0u);
  EXPECT_EQ(f.flags & (link::kFlagAttitudeInvalid | link::kFlagSlaveAttitudeInvalid), 0);
}

TEST(RolesFaults, GivenASlaveWithoutItsImuWhenRunThenTheMasterSendsFramesCarryingItsFault) {
  System sys;
  sys.s.imu.present = false;
  sys.power_up();
  sys.run(2000);
  // THEN the slave sends from its first tick, the master starts on its sync and sends
  EXPECT_EQ(sys.master.phase(), MasterPhase::kRunning);
  ASSERT_FALSE(sys.frames.empty());
  const auto& f = sys.frames.back();
  EXPECT_TRUE(has(f.status_F, HealthBit::kImuAbsent));
  EXPECT_TRUE(has(f.status_F, HealthBit::kNoAttitude));
  EXPECT_TRUE(f.flags & link::kFlagSlaveAttitudeInvalid);
  EXPECT_FALSE(f.flags & link::kFlagAttitudeInvalid);  // the master's own angles are fine
  EXPECT_EQ(f.status_U, 0u);
}

TEST(RolesFaults, GivenAMasterWithoutItsImuWhenRunThenItsFramesAreFlaggedInvalid) {
  System sys;
  sys.m.imu.who_am_i = 0x00;  // reads as nothing on the bus
  sys.power_up();
  sys.run(2000);
  ASSERT_FALSE(sys.frames.empty());
  const auto& f = sys.frames.back();
  EXPECT_TRUE(f.flags & link::kFlagAttitudeInvalid);
  EXPECT_TRUE(has(f.status_U, HealthBit::kImuAbsent));
  EXPECT_TRUE(has(f.status_U, HealthBit::kNoAttitude));
  EXPECT_FALSE(f.flags & link::kFlagSlaveAttitudeInvalid);
}

TEST(RolesFaults, GivenNoSlaveWhenTheSyncWaitEndsThenTheMasterRunsWithTheLinkLost) {
  System sys;
  sys.slave_on = false;
  sys.power_up();
  // calibration (1000 ticks) and the 2000-tick sync wait
  sys.run(2990);
  EXPECT_EQ(sys.master.phase(), MasterPhase::kWaitingForSync);
  EXPECT_TRUE(sys.frames.empty());
  sys.run(100);
  EXPECT_EQ(sys.master.phase(), MasterPhase::kRunning);
  ASSERT_FALSE(sys.frames.empty());
  const auto& f = sys.frames.back();
  EXPECT_TRUE(has(f.status_U, HealthBit::kSlaveLinkLost));
  EXPECT_TRUE(f.flags & link::kFlagSlaveAttitudeInvalid);
  EXPECT_EQ(sys.master_core.health().counters().link_timeouts, 1u);
}

TEST(RolesFaults, GivenASlaveThatRestartsWhenRunThenTheMasterFlagsItAndResynchronises) {
  System sys;
  sys.power_up();
  sys.run(3000);
  // the slave runs from the tick its 1000-tick calibration ends (the 1000th tick of the 3000),
  // with a sync then and every 1000 ticks: three
  ASSERT_EQ(sys.master.slave_clock().count(), 3u);
  // WHEN the slave's firmware starts again (its second boot)
  sys.slave.power_up(1);
  sys.run(500);
  // THEN while it calibrates the link is lost
  EXPECT_TRUE(has(sys.frames.back().status_U, HealthBit::kSlaveLinkLost));
  sys.run(1000);
  // AND its first sync (count 0 again) is taken as a restart: flagged, the clock estimate new
  const auto& f = sys.frames.back();
  EXPECT_TRUE(has(f.status_U, HealthBit::kSlaveReset));
  EXPECT_FALSE(has(f.status_U, HealthBit::kSlaveLinkLost));
  EXPECT_TRUE(has(f.status_F, HealthBit::kResetSeen));
  EXPECT_EQ(sys.master_core.health().counters().slave_resets, 1u);
  EXPECT_EQ(sys.master.slave_clock().count(), 1u);
  EXPECT_FALSE(f.flags & link::kFlagSlaveAttitudeInvalid);
}

TEST(RolesFaults, GivenAMasterThatRestartsWhenRunThenItStartsAgainFlaggedResetSeen) {
  System sys;
  sys.power_up();
  sys.run(3000);
  const std::size_t before = sys.frames.size();
  ASSERT_GT(before, 0u);
  // WHEN the master's firmware starts again (its second boot)
  sys.master.power_up(1);
  sys.run(3000);
  // THEN after its calibration and the slave's next sync it sends again, its sequence from 0,
  // its word saying it booted before
  ASSERT_GT(sys.frames.size(), before);
  EXPECT_EQ(sys.seqs[before], 0u);
  EXPECT_TRUE(has(sys.frames.back().status_U, HealthBit::kResetSeen));
  EXPECT_EQ(sys.master.phase(), MasterPhase::kRunning);
  EXPECT_EQ(sys.master_core.health().counters().boots, 1u);
  EXPECT_FALSE(sys.frames.back().flags & link::kFlagAttitudeInvalid);
}

TEST(RolesFaults, GivenADamagedLinkWhenRunThenTheMasterCountsAndFlagsIt) {
  System sys;
  sys.power_up();
  sys.run(1500);
  sys.link.corrupt_every = 500;  // one bit in every 500 bytes: about one frame in 13
  sys.run(1000);
  const HealthCounters& c = sys.master_core.health().counters();
  EXPECT_GT(c.link_crc_errors, 0u);
  EXPECT_EQ(c.link_crc_errors, sys.master.slave_link().crc_errors);
  EXPECT_TRUE(has(sys.frames.back().status_U, HealthBit::kSlaveLinkCrc));
  EXPECT_FALSE(has(sys.frames.back().status_U, HealthBit::kSlaveLinkLost));
  EXPECT_GT(sys.frames.back().fault_events_U, 0u);
}

TEST(RolesFaults, GivenACutLinkWhenRunThenTheMasterFlagsItLostAndCountsOneTimeout) {
  System sys;
  sys.power_up();
  sys.run(1500);
  sys.link.cut = true;
  sys.run(100);
  EXPECT_TRUE(has(sys.frames.back().status_U, HealthBit::kSlaveLinkLost));
  EXPECT_EQ(sys.master_core.health().counters().link_timeouts, 1u);
  sys.link.cut = false;
  sys.run(100);
  EXPECT_FALSE(has(sys.frames.back().status_U, HealthBit::kSlaveLinkLost));
  EXPECT_EQ(sys.master_core.health().counters().link_timeouts, 1u);
}

}  // namespace
}  // namespace armtwin::firmware::node
