// Faults injected by the host port: bytes dropped or corrupted on a UART line, a node reset
// mid-run, and chip faults seen through the whole two-node system.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "firmware/ports/host/serial_line.hpp"
#include "firmware/ports/host/simulated_system.hpp"
#include "firmware/ports/host/synthetic_truth.hpp"

namespace armtwin::firmware::host {
namespace {

constexpr int64_t kMs = 1'000'000;

// 500 kbit/s: a byte takes 20 us on the wire. Bytes 0..199 are sent one per 100 us from t0, the
// line advanced every 100 us; returns what arrived by t0 + 30 ms.
std::vector<uint8_t> send_and_receive(SerialLine& line, int64_t t0_ns) {
  std::vector<uint8_t> got;
  int64_t t = t0_ns;
  for (int i = 0; i < 300; ++i, t += 100'000) {
    line.advance(t);
    if (i < 200) {
      const uint8_t b = static_cast<uint8_t>(i);
      line.send(&b, 1);
    }
    uint8_t buf[64];
    for (std::size_t n; (n = line.receive(buf, sizeof buf)) > 0;)
      got.insert(got.end(), buf, buf + n);
  }
  return got;
}

LinkFault link_fault(LinkFault::Kind k, int64_t start_ns, int64_t stop_ns, double rate) {
  LinkFault f;
  f.kind = k;
  f.start_ns = start_ns;
  f.stop_ns = stop_ns;
  f.rate = rate;
  return f;
}

// GIVEN a line that drops bytes at rate 0.25 over [0, 100 ms) WHEN bytes 0..199 are sent inside
// the window and again after it THEN inside, what arrives is the sent sequence with gaps (in
// order, nothing changed), the gaps equal bytes_dropped() and their share lies within
// 0.25 +- 0.1 (3.3 sigma); after the window all 200 arrive; a line of the same seed drops the same
// bytes.
TEST(SerialLineFaults, GivenDroppedBytesWhenSentThenAnOrderedSubsequenceArrivesInTheWindowOnly) {
  auto run = [](std::vector<uint8_t>* after) {
    SerialLine line(500000);
    line.set_faults({link_fault(LinkFault::Kind::kDrop, 0, 100 * kMs, 0.25)}, {42});
    std::vector<uint8_t> got = send_and_receive(line, 0);
    const uint64_t dropped = line.bytes_dropped();
    *after = send_and_receive(line, 200 * kMs);
    EXPECT_EQ(line.bytes_dropped(), dropped);
    return got;
  };
  std::vector<uint8_t> after;
  const std::vector<uint8_t> got = run(&after);
  size_t j = 0;
  for (int i = 0; i < 200 && j < got.size(); ++i)
    if (got[j] == static_cast<uint8_t>(i)) ++j;
  EXPECT_EQ(j, got.size()) << "the bytes that arrived are not the sent ones in order";
  const size_t lost = 200 - got.size();
  EXPECT_NEAR(static_cast<double>(lost) / 200.0, 0.25, 0.1);
  ASSERT_EQ(after.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(after[i], i);
  std::vector<uint8_t> after2;
  EXPECT_EQ(run(&after2), got);
}

// GIVEN a line that corrupts bytes at rate 0.2 over [0, 100 ms) WHEN bytes 0..199 are sent THEN
// all 200 arrive, each equal to the sent byte or one bit from it, the changed ones exactly
// bytes_corrupted(); none after the window.
TEST(SerialLineFaults, GivenCorruptedBytesWhenSentThenEachDiffersByOneBitAtMost) {
  SerialLine line(500000);
  line.set_faults({link_fault(LinkFault::Kind::kCorrupt, 0, 100 * kMs, 0.2)}, {7});
  const std::vector<uint8_t> got = send_and_receive(line, 0);
  ASSERT_EQ(got.size(), 200u);
  int changed = 0;
  for (int i = 0; i < 200; ++i) {
    const unsigned diff = got[i] ^ static_cast<uint8_t>(i);
    EXPECT_EQ(diff & (diff - 1), 0u) << "byte " << i << " has more than one bit flipped";
    changed += diff != 0;
  }
  EXPECT_EQ(static_cast<uint64_t>(changed), line.bytes_corrupted());
  EXPECT_NEAR(changed / 200.0, 0.2, 0.1);
  const std::vector<uint8_t> after = send_and_receive(line, 200 * kMs);
  ASSERT_EQ(after.size(), 200u);
  for (int i = 0; i < 200; ++i) EXPECT_EQ(after[i], i);
  EXPECT_EQ(line.bytes_corrupted(), static_cast<uint64_t>(changed));
}

// ---------------------------------------------------------------------------------------------
// The two-node system

SimulatedSystemParams params() {
  SimulatedSystemParams p;
  p.seed = 2026;
  const Eigen::Vector3d m = earth_field_W_uT();
  for (auto& n : p.node)
    n.firmware.fusion.mahony.declination_rad = static_cast<float>(std::atan2(m.x(), m.y()));
  return p;
}

struct SystemRun {
  std::vector<HostFrame> frames;
  std::vector<int64_t> frame_t_ns;  // the sample at which each frame was taken
};

// `samples` 1 kHz samples of a slow turn from `turn_start_s` on; `each` is called after every
// step.
template <class F>
SystemRun run(SimulatedSystem& sys, int64_t samples, F each, double turn_start_s = 1.5) {
  SyntheticNodeMotion up, fore;
  up.amplitude_rad = fore.amplitude_rad = 0.3;
  up.t_start_s = fore.t_start_s = turn_start_s;
  SystemRun r;
  for (int64_t k = 0; k < samples; ++k) {
    const sim::TruthSample s = synthetic_sample(up, fore, k);
    sys.step(s);
    for (const auto& f : sys.take_host_frames()) {
      r.frames.push_back(f);
      r.frame_t_ns.push_back(s.t_ns);
    }
    each(s.t_ns);
  }
  return r;
}

// GIVEN the forearm node reset at 2.5 s, at rest (the turn starts at 4 s: a node reset on the
// move calibrates only once it is still, NodeFaults' calibration tests) WHEN the system runs 5 s
// THEN it resets once: it is calibrating again 50 ms later (a power-on: boot and zero-drift
// calibration), running again at the end; the master keeps sending host frames throughout, and
// the slave's time stamps in them start again from the slave's power-on.
TEST(NodeReset, GivenTheForearmResetMidRunWhenRunThenItBootsAgainAndTheMasterKeepsSending) {
  auto p = params();
  p.node[1].reset_at_ns = {2500 * kMs};
  SimulatedSystem sys(p);
  node::NodePhase phase_after = node::NodePhase::kOff;
  const SystemRun r = run(
      sys, 5000,
      [&](int64_t t) {
        if (t == 2550 * kMs) phase_after = sys.core(sim::Node::kForearm).phase();
      },
      4.0);
  EXPECT_EQ(sys.resets(sim::Node::kForearm), 1u);
  EXPECT_EQ(sys.resets(sim::Node::kUpperArm), 0u);
  EXPECT_NE(phase_after, node::NodePhase::kRunning);
  EXPECT_EQ(sys.core(sim::Node::kForearm).phase(), node::NodePhase::kRunning);
  int64_t last_before = -1, first_after = -1;
  int after = 0;
  for (size_t i = 0; i < r.frames.size(); ++i) {
    if (r.frame_t_ns[i] < 2500 * kMs) last_before = r.frames[i].payload.slave_t_us;
    if (r.frame_t_ns[i] > 4500 * kMs) {
      ++after;
      if (first_after < 0) first_after = r.frames[i].payload.slave_t_us;
    }
  }
  EXPECT_GE(after, 249);  // 500 Hz over the last 0.5 s, give or take the frame in flight
  // Slave time after the reset counts from its power-on at 2.5 s: about 2 s by 4.5 s, less than
  // the 2.5 s it had reached before.
  EXPECT_LT(first_after, last_before);
  EXPECT_NEAR(first_after * 1e-6, 2.0, 0.05);
}

// GIVEN the upper-arm (master) node reset at 2.5 s, at rest (the turn starts at 4 s) WHEN the
// system runs 5 s THEN no host frame arrives for its boot and calibration (over 1 s), then they
// come again.
TEST(NodeReset, GivenTheMasterResetMidRunWhenRunThenHostFramesPauseAndResume) {
  auto p = params();
  p.node[0].reset_at_ns = {2500 * kMs};
  SimulatedSystem sys(p);
  const SystemRun r = run(sys, 5000, [](int64_t) {}, 4.0);
  EXPECT_EQ(sys.resets(sim::Node::kUpperArm), 1u);
  int64_t gap_ns = 0;
  for (size_t i = 1; i < r.frames.size(); ++i)
    gap_ns = std::max(gap_ns, r.frame_t_ns[i] - r.frame_t_ns[i - 1]);
  EXPECT_GT(gap_ns, 1000 * kMs);
  ASSERT_FALSE(r.frame_t_ns.empty());
  EXPECT_GT(r.frame_t_ns.back(), 4900 * kMs);
  EXPECT_EQ(sys.master().phase(), node::MasterPhase::kRunning);
}

// GIVEN the forearm's IMU absent from power-on WHEN the system runs 3 s THEN the forearm never
// runs, every absent-chip transaction is counted, and no host frame carries a forearm attitude
// (each says the slave's angles are invalid).
TEST(SystemFaults, GivenAnAbsentForearmImuWhenRunThenNoHostFrameCarriesItsAttitude) {
  auto p = params();
  sim::bus::ChipFault f;
  f.kind = sim::bus::ChipFaultKind::kAbsent;
  p.node[1].imu_faults = {f};
  SimulatedSystem sys(p);
  const SystemRun r = run(sys, 3000, [](int64_t) {});
  for (const auto& h : r.frames)
    ASSERT_NE(h.payload.flags & link::kFlagSlaveAttitudeInvalid, 0) << "seq " << h.header.seq;
  EXPECT_NE(sys.core(sim::Node::kForearm).phase(), node::NodePhase::kRunning);
  EXPECT_GT(sys.imu_chip(sim::Node::kForearm)->faults().injected(sim::bus::ChipFaultKind::kAbsent),
            0u);
}

// GIVEN transient IMU errors, magnetometer NACKs and a lossy slave link WHEN the same system runs
// twice THEN the host frames are byte-identical and faults were injected on every part.
TEST(SystemFaults, GivenRandomFaultsWhenRunTwiceThenTheHostFramesAreIdentical) {
  auto p = params();
  sim::bus::ChipFault imu, mag;
  imu.kind = mag.kind = sim::bus::ChipFaultKind::kTransient;
  imu.start_ns = mag.start_ns = 2000 * kMs;
  imu.rate = 0.01;
  mag.rate = 0.05;
  p.node[1].imu_faults = {imu};
  p.node[0].mag_faults = {mag};
  p.node[1].link_faults = {link_fault(LinkFault::Kind::kDrop, 2000 * kMs, 2500 * kMs, 0.01)};
  auto once = [&] {
    SimulatedSystem sys(p);
    SystemRun r = run(sys, 3000, [](int64_t) {});
    EXPECT_GT(
        sys.imu_chip(sim::Node::kForearm)->faults().injected(sim::bus::ChipFaultKind::kTransient),
        0u);
    EXPECT_GT(
        sys.mag_chip(sim::Node::kUpperArm)->faults().injected(sim::bus::ChipFaultKind::kTransient),
        0u);
    EXPECT_GT(sys.tx_line(sim::Node::kForearm).bytes_dropped(), 0u);
    std::vector<uint8_t> bytes;
    auto put = [&](const void* v, std::size_t n) {
      const auto* b = static_cast<const uint8_t*>(v);
      bytes.insert(bytes.end(), b, b + n);
    };
    for (const auto& f : r.frames) {
      const auto& q = f.payload;
      put(&f.header.seq, sizeof f.header.seq);
      put(q.q_WU, sizeof q.q_WU);
      put(q.q_WF, sizeof q.q_WF);
      put(q.joint_relative, sizeof q.joint_relative);
      put(&q.slave_t_us, sizeof q.slave_t_us);
      put(&q.flags, sizeof q.flags);
    }
    return bytes;
  };
  const auto a = once();
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(once(), a);
}

}  // namespace
}  // namespace armtwin::firmware::host
