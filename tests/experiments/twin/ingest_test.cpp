#include "experiments/twin/ingest.hpp"

#include "twin_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace armtwin::experiments::twin {
namespace {

namespace link = firmware::link;
using testing::host_frame;

link::HostJointPayload payload_with_elbow(float b_rad) {
  link::HostJointPayload p;
  p.joint_relative[1] = b_rad;
  return p;
}

struct Collected {
  Collected() : ingest([this](const TwinSample& s) { samples.push_back(s); }) {}
  std::vector<TwinSample> samples;
  Ingest ingest;
  void push(const std::vector<uint8_t>& bytes, int64_t rx_ns = 0) {
    ingest.push(bytes.data(), bytes.size(), rx_ns);
  }
};

TEST(Ingest, GivenFramesWithASkippedSequenceNumber_WhenPushed_ThenAllAreDeliveredAndOneIsLost) {
  // GIVEN frames 0, 1, 3 (frame 2 never arrives)
  Collected c;
  // WHEN
  c.push(host_frame(0, 1000, payload_with_elbow(-0.5f)), 11);
  c.push(host_frame(1, 3000, payload_with_elbow(-0.6f)), 22);
  c.push(host_frame(3, 7000, payload_with_elbow(-0.7f)), 33);
  // THEN
  ASSERT_EQ(c.samples.size(), 3u);
  EXPECT_EQ(c.samples[2].index, 2u);
  EXPECT_EQ(c.samples[2].seq, 3);
  EXPECT_EQ(c.samples[2].rx_ns, 33);
  EXPECT_EQ(c.samples[2].t_device_us, 7000);
  EXPECT_FLOAT_EQ(c.samples[1].frame.joint_relative[1], -0.6f);
  const IngestCounters k = c.ingest.counters();
  EXPECT_EQ(k.accepted, 3u);
  EXPECT_EQ(k.link.lost, 1u);
  // The 4 ms step where frame 2 is missing is a gap (above 1.5 x 2 ms); 2 ms steps are not.
  EXPECT_EQ(k.gaps, 1u);
  EXPECT_EQ(k.longest_gap_us, 4000);
}

TEST(Ingest, GivenACrcValidFrameWithANanQuaternion_WhenPushed_ThenItIsRejectedAndCounted) {
  // GIVEN a well-formed frame whose contents no firmware sends
  link::HostJointPayload bad;
  bad.q_WF[2] = std::nanf("");
  link::HostJointPayload not_unit;
  not_unit.q_WU[0] = 2.0f;
  link::HostJointPayload wild_angle;
  wild_angle.joint_paper[0] = 100.0f;
  Collected c;
  // WHEN
  c.push(host_frame(0, 0, bad));
  c.push(host_frame(1, 2000, not_unit));
  c.push(host_frame(2, 4000, wild_angle));
  c.push(host_frame(3, 6000, link::HostJointPayload{}));
  // THEN only the last one is delivered
  ASSERT_EQ(c.samples.size(), 1u);
  EXPECT_EQ(c.samples[0].seq, 3);
  EXPECT_EQ(c.samples[0].index, 0u);
  EXPECT_EQ(c.ingest.counters().rejected, 3u);
  EXPECT_EQ(c.ingest.counters().link.frames, 4u);
}

TEST(Ingest, GivenDeviceTimeStampsAcrossThe32BitWrap_WhenPushed_ThenDeviceTimeKeepsIncreasing) {
  // GIVEN time stamps 2^32 - 1000 us, then 1000 us after the wrap
  Collected c;
  c.push(host_frame(0, 0xFFFFFFFFu - 999u, link::HostJointPayload{}));
  c.push(host_frame(1, 1000u, link::HostJointPayload{}));
  // THEN the unwrapped time moved on by 2000 us
  ASSERT_EQ(c.samples.size(), 2u);
  EXPECT_EQ(c.samples[1].t_device_us - c.samples[0].t_device_us, 2000);
  EXPECT_EQ(c.ingest.counters().time_backwards, 0u);
}

TEST(Ingest, GivenASlaveFrameOnTheHostLink_WhenPushed_ThenItIsCountedAsAnotherType) {
  std::vector<uint8_t> bytes(link::frame_bytes(link::FrameType::kSlaveEuler));
  link::FrameHeader h;
  h.type = link::FrameType::kSlaveEuler;
  bytes.resize(link::encode(h, link::SlaveEulerPayload{}, bytes.data()));
  Collected c;
  c.push(bytes);
  EXPECT_TRUE(c.samples.empty());
  EXPECT_EQ(c.ingest.counters().other_types, 1u);
}

TEST(Ingest, GivenTheSameBytesInAnyChunking_WhenPushed_ThenTheSameSamplesComeOut) {
  // GIVEN garbage, a corrupted frame and two good ones
  std::vector<uint8_t> stream = {0x00, 0xA5, 0x13, 0x5A};
  auto corrupted = host_frame(0, 0, link::HostJointPayload{});
  corrupted[20] ^= 0x40;
  stream.insert(stream.end(), corrupted.begin(), corrupted.end());
  for (uint16_t s : {1, 2}) {
    auto f = host_frame(s, 2000u * s, payload_with_elbow(-0.1f * s));
    stream.insert(stream.end(), f.begin(), f.end());
  }
  // WHEN pushed at once and one byte at a time
  Collected whole, bytewise;
  whole.push(stream);
  for (uint8_t b : stream) bytewise.ingest.push(&b, 1, 0);
  // THEN
  ASSERT_EQ(whole.samples.size(), 2u);
  ASSERT_EQ(bytewise.samples.size(), 2u);
  for (int i = 0; i < 2; ++i)
    EXPECT_EQ(whole.samples[i].frame.joint_relative[1],
              bytewise.samples[i].frame.joint_relative[1]);
  EXPECT_EQ(whole.ingest.counters().link.crc_errors, 1u);
  EXPECT_EQ(bytewise.ingest.counters().link.crc_errors, 1u);
  EXPECT_EQ(whole.ingest.counters().bytes, stream.size());
}

}  // namespace
}  // namespace armtwin::experiments::twin
