// The twin's view of both nodes' health: the status words and fault counts the host frames carry
// (firmware/node/health.hpp), kept by the ingest and written as stats.json's "node_status".
#include <gtest/gtest.h>

#include <vector>

#include "experiments/twin/ingest.hpp"
#include "experiments/twin/session.hpp"
#include "firmware/link/frames.hpp"

namespace armtwin::experiments::twin {
namespace {

namespace link = firmware::link;
namespace node = firmware::node;

std::vector<uint8_t> host_frame(uint16_t seq, uint32_t t_us, uint32_t status_U, uint32_t status_F,
                                uint16_t events_U, uint8_t flags) {
  link::HostJointPayload p;
  p.status_U = status_U;
  p.status_F = status_F;
  p.fault_events_U = events_U;
  p.flags = flags;
  std::vector<uint8_t> b(link::kMaxFrameBytes);
  b.resize(link::encode({link::FrameType::kHostJoint, seq, t_us}, p, b.data()));
  return b;
}

TEST(TwinNodeStatus, GivenFramesWithStatusWordsWhenIngestedThenTheNewestTheSeenAndTheTimesAreKept) {
  const uint32_t bus = node::health_mask(node::HealthBit::kImuBusError);
  const uint32_t absent = node::health_mask(node::HealthBit::kImuAbsent) |
                          node::health_mask(node::HealthBit::kNoAttitude);
  const uint32_t reset = node::health_mask(node::HealthBit::kResetSeen);
  Ingest in(nullptr);
  // GIVEN five frames 2 ms apart: the master reports a bus error in the second and third, the
  // slave has no IMU throughout (angles invalid), the master boots again at the fifth
  const struct {
    uint32_t u, f;
    uint16_t ev;
  } rows[5] = {
      {0, absent, 0}, {bus, absent, 1}, {bus, absent, 1}, {0, absent, 1}, {reset, absent, 1}};
  for (int k = 0; k < 5; ++k) {
    const auto b = host_frame(static_cast<uint16_t>(k), 1000000 + 2000 * k, rows[k].u, rows[k].f,
                              rows[k].ev, link::kFlagSlaveAttitudeInvalid);
    in.push(b.data(), b.size(), 0);
  }
  const IngestCounters c = in.counters();
  ASSERT_EQ(c.accepted, 5u);
  // THEN the upper arm: newest word reset_seen, seen both, 3 flagged frames, one reset
  EXPECT_EQ(c.node[0].status, reset);
  EXPECT_EQ(c.node[0].seen, bus | reset);
  EXPECT_EQ(c.node[0].frames_flagged, 3u);
  EXPECT_EQ(c.node[0].frames_invalid, 0u);
  EXPECT_EQ(c.node[0].resets, 1u);
  const int b = static_cast<int>(node::HealthBit::kImuBusError);
  EXPECT_EQ(c.node[0].first_us[b], 1002000);
  EXPECT_EQ(c.node[0].last_us[b], 1004000);
  // AND the forearm: absent in every frame, its angles invalid in every frame
  EXPECT_EQ(c.node[1].status, absent);
  EXPECT_EQ(c.node[1].frames_flagged, 5u);
  EXPECT_EQ(c.node[1].frames_invalid, 5u);
  EXPECT_EQ(c.node[1].resets, 0u);

  // AND the JSON names the bits
  const nlohmann::json j = node_status_json(c);
  EXPECT_EQ(j["upper"]["flags"], nlohmann::json::array({"reset_seen"}));
  EXPECT_EQ(j["upper"]["seen"], nlohmann::json::array({"imu_bus_error", "reset_seen"}));
  EXPECT_EQ(j["forearm"]["flags"], nlohmann::json::array({"imu_absent", "no_attitude"}));
  EXPECT_DOUBLE_EQ(j["upper"]["since"]["imu_bus_error"]["first_s"].get<double>(), 1.002);
  EXPECT_DOUBLE_EQ(j["upper"]["since"]["imu_bus_error"]["last_s"].get<double>(), 1.004);
  EXPECT_EQ(j["upper"]["status_word"].get<uint32_t>(), reset);
  EXPECT_EQ(j["upper"]["fault_events"].get<int>(), 1);
  EXPECT_EQ(j["upper"]["resets"].get<int>(), 1);
  EXPECT_EQ(j["forearm"]["frames_invalid"].get<int>(), 5);
  // and stats.json carries it
  EXPECT_EQ(stats_json(c, "test", 0, 1.0)["node_status"], j);
}

TEST(TwinNodeStatus, GivenAFaultEventCountThatGoesBackWhenIngestedThenItCountsAsAReset) {
  Ingest in(nullptr);
  const uint16_t events[3] = {5, 7, 2};
  for (int k = 0; k < 3; ++k) {
    const auto b = host_frame(static_cast<uint16_t>(k), 2000 * (k + 1), 0, 0, events[k], 0);
    in.push(b.data(), b.size(), 0);
  }
  EXPECT_EQ(in.counters().node[0].resets, 1u);
  EXPECT_EQ(in.counters().node[0].fault_events, 2u);
}

TEST(TwinNodeStatus, GivenAStatusWordWhenNamedThenEveryBitHasItsNameInBitOrder) {
  EXPECT_TRUE(status_flag_names(0).empty());
  const auto all = status_flag_names(0xFFFFFFFFu);
  ASSERT_EQ(all.size(), static_cast<std::size_t>(node::kHealthBitCount));  // unused bits dropped
  EXPECT_EQ(all.front(), "imu_absent");
  EXPECT_EQ(all.back(), "calibration_motion");
}

}  // namespace
}  // namespace armtwin::experiments::twin
