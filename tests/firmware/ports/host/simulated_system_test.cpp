// The two-node system on the host: truth -> virtual chips -> firmware -> UART -> host frames.
#include "firmware/ports/host/simulated_system.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "firmware/ports/host/byte_buffers.hpp"
#include "firmware/ports/host/synthetic_truth.hpp"
#include "firmware/record/record_format.hpp"
#include "firmware/record/replayer.hpp"

namespace armtwin::firmware::host {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Magnetic north lies at atan2(E, N) of the field; give the filters the declination so that
// their yaw is referred to geographic north, as the truth is.
SimulatedSystemParams default_params() {
  SimulatedSystemParams p;
  p.seed = 2026;
  const Eigen::Vector3d m = earth_field_W_uT();
  for (auto& n : p.node) {
    n.firmware.fusion.mahony.declination_rad = static_cast<float>(std::atan2(m.x(), m.y()));
  }
  return p;
}

void run(SimulatedSystem& sys, const SyntheticNodeMotion& up, const SyntheticNodeMotion& fore,
         int64_t samples, std::vector<HostFrame>* frames = nullptr) {
  for (int64_t k = 0; k < samples; ++k) {
    sys.step(synthetic_sample(up, fore, k));
    if (frames) {
      auto f = sys.take_host_frames();
      frames->insert(frames->end(), f.begin(), f.end());
    }
  }
}

double wrap(double a) {
  return std::remainder(a, 2 * M_PI);
}

TEST(SimulatedSystem, GivenBothNodesAtRestWhenRunFor3sThenTheHostGetsFramesAt500HzAndTrueAngles) {
  // The accelerometers' static errors (offsets of tens of mg, scale, cross-axis) tilt a level
  // start by degrees and no calibration at rest can see them; switch them off so the test
  // checks the chain itself. The gyros keep all their errors: the zero-drift calibration must
  // remove their turn-on bias.
  auto p = default_params();
  for (auto& n : p.node) {
    auto& e = n.imu.accel.enable;
    e.bias = e.turn_on_bias = e.scale_factor = e.misalignment = e.temperature = false;
  }
  SimulatedSystem sys(p);
  SyntheticNodeMotion up, fore;
  up.q_WS0 = Eigen::Quaterniond(Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()));
  fore.q_WS0 =
      up.q_WS0 * Eigen::Quaterniond(Eigen::AngleAxisd(-40 * kDeg, Eigen::Vector3d::UnitY()));
  std::vector<HostFrame> frames;
  run(sys, up, fore, 3000, &frames);

  ASSERT_EQ(sys.power_up_status(sim::Node::kUpperArm), drivers::Status::kOk);
  ASSERT_EQ(sys.power_up_status(sim::Node::kForearm), drivers::Status::kOk);
  EXPECT_EQ(sys.master().phase(), node::MasterPhase::kRunning);
  EXPECT_GE(sys.master().syncs_received(), 2u);  // at ~1.1 s and ~2.1 s
  // Boot ~110 ms + 1000 calibration ticks, then every second tick until 3 s: ~(3000-1112)/2.
  EXPECT_NEAR(static_cast<double>(frames.size()), 944.0, 5.0);
  const auto& hc = sys.host_link();
  EXPECT_EQ(hc.crc_errors + hc.truncated + hc.bad_header + hc.lost + hc.out_of_order, 0u);
  const auto& sc = sys.master().slave_link();
  EXPECT_EQ(sc.crc_errors + sc.truncated + sc.bad_header + sc.lost + sc.out_of_order, 0u);
  EXPECT_GT(sc.frames, 900u);
  for (std::size_t i = 1; i < frames.size(); ++i) {
    ASSERT_EQ(frames[i].header.t_us - frames[i - 1].header.t_us, 2000u);
  }

  // The last frame: both segments' attitudes and the joint angles against the truth. Left:
  // accelerometer noise, 0.3 uT magnetometer quantisation (~0.5 deg of heading per LSB) and the
  // gyro's residual drift: within the paper's 0.5 deg static figure.
  const HostFrame& last = frames.back();
  EXPECT_TRUE(last.payload.flags & link::kFlagSlaveFresh);
  EXPECT_TRUE(last.payload.flags & link::kFlagMagValid);
  const Eigen::Quaterniond q_WU(last.payload.q_WU[0], last.payload.q_WU[1], last.payload.q_WU[2],
                                last.payload.q_WU[3]);
  const Eigen::Quaterniond q_WF(last.payload.q_WF[0], last.payload.q_WF[1], last.payload.q_WF[2],
                                last.payload.q_WF[3]);
  EXPECT_LT(q_WU.angularDistance(up.q_WS0), 0.5 * kDeg);
  EXPECT_LT(q_WF.angularDistance(fore.q_WS0), 0.5 * kDeg);
  EXPECT_NEAR(last.payload.joint_relative[1], -40 * kDeg, 0.5 * kDeg);
  EXPECT_NEAR(last.payload.joint_relative[0], 0.0, 0.5 * kDeg);
  EXPECT_NEAR(wrap(last.payload.joint_relative[2]), 0.0, 0.5 * kDeg);
}

TEST(SimulatedSystem, GivenASlaveWithoutItsImuWhenRunThenTheHostFramesReportItsFault) {
  auto p = default_params();
  p.node[1].imu_attached = false;
  SimulatedSystem sys(p);
  std::vector<HostFrame> frames;
  run(sys, {}, {}, 2500, &frames);
  EXPECT_EQ(sys.power_up_status(sim::Node::kForearm), drivers::Status::kNoDevice);
  // The slave keeps running without attitude and sends from its first tick: the master starts
  // on its sync and its host frames carry the slave's status word, its angles flagged invalid.
  EXPECT_EQ(sys.core(sim::Node::kForearm).phase(), node::NodePhase::kFault);
  EXPECT_EQ(sys.master().phase(), node::MasterPhase::kRunning);
  EXPECT_GT(sys.master().syncs_received(), 0u);
  ASSERT_FALSE(frames.empty());
  const auto& last = frames.back().payload;
  const uint32_t absent = node::health_mask(node::HealthBit::kImuAbsent) |
                          node::health_mask(node::HealthBit::kNoAttitude);
  EXPECT_EQ(last.status_F & absent, absent);
  EXPECT_TRUE(last.flags & link::kFlagSlaveAttitudeInvalid);
  EXPECT_FALSE(last.flags & link::kFlagAttitudeInvalid);
}

TEST(SimulatedSystem, GivenAWrongMagnetometerOnTheMasterWhenRunThenItIsReportedAndNotUsed) {
  auto p = default_params();
  p.node[0].mag.wia = 0x00;
  SimulatedSystem sys(p);
  std::vector<HostFrame> frames;
  run(sys, {}, {}, 2000, &frames);
  EXPECT_EQ(sys.core(sim::Node::kUpperArm).mag_status(), drivers::Status::kWrongId);
  EXPECT_EQ(sys.master().phase(), node::MasterPhase::kRunning);
  ASSERT_FALSE(frames.empty());
  EXPECT_FALSE(frames.back().payload.flags & link::kFlagMagValid);  // 6-axis
  EXPECT_TRUE(frames.back().payload.flags & link::kFlagSlaveMagValid);
}

TEST(SimulatedSystem, GivenAForearmSwingWhenRunThenTheMahonyEkfTracksTheTruth) {
  SimulatedSystem sys(default_params());
  SyntheticNodeMotion up, fore;
  fore.axis_W = Eigen::Vector3d(0, 1, 0);  // pitch swing of the forearm
  fore.amplitude_rad = 30 * kDeg;
  fore.frequency_hz = 0.5;
  fore.t_start_s = 1.5;
  double worst = 0;
  for (int64_t k = 0; k < 4000; ++k) {
    const auto s = synthetic_sample(up, fore, k);
    sys.step(s);
    const auto& o = sys.core(sim::Node::kForearm).output();
    if (k > 2000 && o.updated) {
      worst = std::max(worst, std::abs(o.rpy_after[1] - s.node[1].rpy[1]));
    }
  }
  EXPECT_LT(worst, 4 * kDeg);
}

// Output bytes of one tick, as run_replay writes them.
void append_output(std::vector<uint8_t>& out, const node::NodeOutput& o) {
  uint8_t r[record::kOutputTickBytes];
  record::put_u32(r, o.tick);
  auto f = [&](int at, float v) { std::memcpy(r + at, &v, 4); };
  for (int i = 0; i < 3; ++i) {
    f(4 + 4 * i, o.rpy_before[i]);
    f(16 + 4 * i, o.rpy_after[i]);
  }
  for (int i = 0; i < 4; ++i) f(28 + 4 * i, o.q_before_WS[i]);
  out.insert(out.end(), r, r + sizeof r);
}

using armtwin::firmware::host::VecSink;
using armtwin::firmware::host::VecSource;

TEST(SimulatedSystem, GivenARecordedRunWhenReplayedOnTheHostThenTheOutputsAreBitIdentical) {
  auto p = default_params();
  p.record = true;
  SimulatedSystem sys(p);
  SyntheticNodeMotion up, fore;
  fore.axis_W = Eigen::Vector3d(0.6, 0.0, 0.8);
  fore.amplitude_rad = 50 * kDeg;
  fore.t_start_s = 1.3;
  std::vector<uint8_t> live;
  for (int64_t k = 0; k < 2500; ++k) {
    sys.step(synthetic_sample(up, fore, k));
    const auto& core = sys.core(sim::Node::kForearm);
    if (core.phase() == node::NodePhase::kRunning && core.output().updated &&
        core.output().tick == static_cast<uint32_t>(k)) {
      append_output(live, core.output());
    }
  }
  ASSERT_GT(live.size(), 1000u * record::kOutputTickBytes);
  // Node defaults in the replay: use the same parameters in the live run's node.
  const std::vector<uint8_t> rec = sys.record(sim::Node::kForearm);
  VecSource src(rec);
  VecSink out;
  ASSERT_EQ(record::run_replay(src, out, nullptr, p.node[1].firmware, nullptr),
            record::ReplayError::kOk);
  ASSERT_EQ(out.v.size(), record::kOutputHeaderBytes + live.size() + record::kOutputTrailerBytes);
  EXPECT_EQ(std::memcmp(out.v.data() + record::kOutputHeaderBytes, live.data(), live.size()), 0);
  EXPECT_EQ(out.v[6], static_cast<uint8_t>(drivers::Status::kOk));
}

// The default system, recording its nodes' inputs.
SimulatedSystemParams recording_params() {
  auto p = default_params();
  p.record = true;
  return p;
}

// The forearm's record of a run of 300 ticks at rest.
std::vector<uint8_t> forearm_record_of_300_ticks(const SimulatedSystemParams& p) {
  SimulatedSystem sys(p);
  run(sys, {}, {}, 300);
  return sys.record(sim::Node::kForearm);
}

// The forearm's firmware replaying `rec` on the host; its outputs are discarded.
record::ReplayError replay_forearm(const std::vector<uint8_t>& rec,
                                   const SimulatedSystemParams& p) {
  VecSource src(rec);
  VecSink out;
  return record::run_replay(src, out, nullptr, p.node[1].firmware, nullptr);
}

TEST(SimulatedSystem, GivenARecordShortOfOneInitByteWhenReplayedThenTheMismatchIsReported) {
  const SimulatedSystemParams p = recording_params();
  std::vector<uint8_t> rec = forearm_record_of_300_ticks(p);
  // The init block starts after the 8-byte file header; drop its last byte.
  ASSERT_EQ(rec[8], record::kKindInit);
  const uint16_t n = record::get_u16(&rec[8 + 5]);
  record::put_u16(&rec[8 + 5], static_cast<uint16_t>(n - 1));
  rec.erase(rec.begin() + 8 + 7 + n - 1);
  EXPECT_EQ(replay_forearm(rec, p), record::ReplayError::kMismatch);
}

TEST(SimulatedSystem, GivenARecordCutInsideItsEndBlockWhenReplayedThenItIsReported) {
  const SimulatedSystemParams p = recording_params();
  std::vector<uint8_t> rec = forearm_record_of_300_ticks(p);
  rec.resize(rec.size() - 1);
  EXPECT_EQ(replay_forearm(rec, p), record::ReplayError::kBadBlock);
}

}  // namespace
}  // namespace armtwin::firmware::host
