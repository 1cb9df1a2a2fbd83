#include "experiments/twin/live_feed.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>

#include <atomic>
#include <thread>

namespace armtwin::experiments::twin {
namespace {

TwinSample sample(uint64_t index, int64_t t_us, float elbow_rad) {
  TwinSample s;
  s.index = index;
  s.seq = static_cast<uint16_t>(index);
  s.t_device_us = t_us;
  s.frame.joint_relative[1] = -elbow_rad;  // flexion = -b
  return s;
}

void put(const Eigen::Quaterniond& q, float* out) {
  out[0] = static_cast<float>(q.w());
  out[1] = static_cast<float>(q.x());
  out[2] = static_cast<float>(q.y());
  out[3] = static_cast<float>(q.z());
}

TEST(LiveFeed, GivenHeadingAlignment_WhenTheWearerHoldsTheZeroPoseTurned_ThenTheTurnBackIsKeptFromHalfASecondOn) {
  // GIVEN a feed told the zero-pose site attitudes (two tilted sensors), and a wearer holding
  // that pose while facing 130 deg from the model's +x: every frame is Rz(130 deg) * zero
  constexpr double kDeg = M_PI / 180.0;
  const Eigen::Quaterniond zero_U(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const Eigen::Quaterniond zero_F(Eigen::AngleAxisd(-0.4, Eigen::Vector3d(0, 1, 1).normalized()));
  const Eigen::Quaterniond turn(Eigen::AngleAxisd(130 * kDeg, Eigen::Vector3d::UnitZ()));
  LiveFeed feed(1000);
  feed.align_heading({zero_U.toRotationMatrix(), zero_F.toRotationMatrix()});
  auto held = [&](uint64_t i) {
    TwinSample s = sample(i, 1000000 + 2000 * static_cast<int64_t>(i), 0.0f);
    put(turn * zero_U, s.frame.q_WU);
    put(turn * zero_F, s.frame.q_WF);
    return s;
  };
  // WHEN frames up to 0.498 s into the stream are published
  for (uint64_t i = 0; i < 250; ++i) feed.publish(held(i));
  // THEN the turn is asked for but not yet known
  EXPECT_TRUE(feed.status().align_heading);
  EXPECT_FALSE(feed.status().heading_alignment_deg.has_value());
  EXPECT_FALSE(feed.heading_alignment().has_value());
  // WHEN the frame at 0.5 s and more come, the wearer now turned elsewhere
  feed.publish(held(250));
  TwinSample other = held(251);
  put(Eigen::Quaterniond(Eigen::AngleAxisd(-20 * kDeg, Eigen::Vector3d::UnitZ())) * zero_U, other.frame.q_WU);
  feed.publish(other);
  // THEN the turn is -130 deg about +z, taken from the 0.5 s frame alone, and it brings that
  // frame's attitudes back onto the zero pose (float frames: 1e-6 rad)
  ASSERT_TRUE(feed.heading_alignment().has_value());
  const Eigen::Quaterniond q_align = *feed.heading_alignment();
  EXPECT_NEAR(*feed.status().heading_alignment_deg, -130.0, 1e-4);
  EXPECT_LT(q_align.angularDistance(turn.conjugate()), 1e-6);
  EXPECT_LT((q_align * (turn * zero_U)).angularDistance(zero_U), 1e-6);
  EXPECT_LT((q_align * (turn * zero_F)).angularDistance(zero_F), 1e-6);
  // and the points keep the attitudes as received
  const auto points = feed.points_from(250, 1);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_NEAR(points[0].q_WU[3], static_cast<float>((turn * zero_U).z()), 1e-7);
}

TEST(LiveFeed, GivenNoHeadingAlignment_WhenFramesCome_ThenNoTurnIsReported) {
  // GIVEN a feed not told to align, WHEN a second of frames comes
  LiveFeed feed(1000);
  for (uint64_t i = 0; i < 500; ++i) feed.publish(sample(i, 2000 * static_cast<int64_t>(i), 0.0f));
  // THEN
  EXPECT_FALSE(feed.status().align_heading);
  EXPECT_FALSE(feed.status().heading_alignment_deg.has_value());
  EXPECT_FALSE(feed.heading_alignment().has_value());
}

TEST(LiveFeed, GivenMorePointsThanItsCapacity_WhenRead_ThenTheNewestAreKeptInOrder) {
  // GIVEN a ring of 100 points and 250 published at 500 Hz
  LiveFeed feed(100);
  for (uint64_t i = 0; i < 250; ++i) feed.publish(sample(i, 1000000 + 2000 * i, 0.01f * i));
  // WHEN
  const auto all = feed.all_points(1000);
  const auto after = feed.points_after(240, 1000);
  const auto capped = feed.points_after(UINT64_MAX, 5);
  // THEN
  ASSERT_EQ(all.size(), 100u);
  EXPECT_EQ(all.front().index, 150u);
  EXPECT_EQ(all.back().index, 249u);
  ASSERT_EQ(after.size(), 9u);
  EXPECT_EQ(after.front().index, 241u);
  ASSERT_EQ(capped.size(), 5u);
  EXPECT_EQ(capped.front().index, 245u);
  // Time from the first frame ever published; flexion = -b in degrees.
  EXPECT_DOUBLE_EQ(all.back().t_s, 249 * 2e-3);
  EXPECT_NEAR(all.back().elbow_flexion_deg, 2.49 * 57.29577951308232, 1e-3);
  EXPECT_TRUE(feed.points_after(249, 10).empty());
  // 500 frames per second of device time.
  EXPECT_NEAR(feed.status().rate_hz, 500.0, 1e-9);
}

TEST(LiveFeed, GivenMorePointsThanItsCapacity_WhenPagedFromAnIndex_ThenTheOldestFromThereComeFirst) {
  // GIVEN a ring of 100 points and 250 published, the first 50 of them with the truth
  LiveFeed feed(100);
  FrameTruth t;
  t.q_WU[0] = 0.0;
  t.q_WU[2] = 1.0;
  t.elbow_flexion_rad = 0.5;
  for (uint64_t i = 0; i < 250; ++i)
    feed.publish(sample(i, 1000000 + 2000 * i, 0.01f * i), i >= 200 ? &t : nullptr);
  // WHEN
  const auto gone = feed.points_from(0, 30);
  const auto page = feed.points_from(190, 30);
  const auto tail = feed.points_from(240, 30);
  // THEN from the oldest held when the index is gone, from the index otherwise, at most 30
  ASSERT_EQ(gone.size(), 30u);
  EXPECT_EQ(gone.front().index, 150u);
  EXPECT_EQ(gone.back().index, 179u);
  ASSERT_EQ(page.size(), 30u);
  EXPECT_EQ(page.front().index, 190u);
  EXPECT_EQ(page.back().index, 219u);
  ASSERT_EQ(tail.size(), 10u);
  EXPECT_EQ(tail.back().index, 249u);
  EXPECT_TRUE(feed.points_from(250, 30).empty());
  // and the truth where it was published, in degrees
  EXPECT_FALSE(page[9].has_truth);  // 199
  ASSERT_TRUE(page[10].has_truth);  // 200
  EXPECT_EQ(page[10].q_WU_true[0], 0.0f);
  EXPECT_EQ(page[10].q_WU_true[2], 1.0f);
  EXPECT_EQ(page[10].q_WF_true[0], 1.0f);
  EXPECT_NEAR(page[10].elbow_flexion_true_deg, 28.64788975654116, 1e-4);
}

TEST(LiveFeed, GivenTheFrameRateDrops_WhenMeasured_ThenTheRateIsThatOfTheLastSecond) {
  // GIVEN 3 s at 500 Hz, then 2 s at 100 Hz (every 5th frame arriving)
  LiveFeed feed(20000);
  uint64_t i = 0;
  int64_t t_us = 0;
  for (; i < 1500; ++i, t_us += 2000) feed.publish(sample(i, t_us, 0.0f));
  EXPECT_NEAR(feed.status().rate_hz, 500.0, 1.0);
  for (int k = 0; k < 200; ++k, ++i, t_us += 10000) feed.publish(sample(i, t_us, 0.0f));
  // THEN
  EXPECT_NEAR(feed.status().rate_hz, 100.0, 1.5);
}

TEST(LiveFeed, GivenAQuaternion_WhenConverted_ThenTheZyxAnglesAreThoseOfTheRotation) {
  // GIVEN q_WU = a 30 deg turn about z (yaw), w-x-y-z
  TwinSample s = sample(0, 0, 0.0f);
  s.frame.q_WU[0] = 0.96592583f;
  s.frame.q_WU[3] = 0.25881905f;
  // WHEN
  const LivePoint p = to_live_point(s, 0);
  // THEN
  EXPECT_NEAR(p.ua_rpy_deg[0], 0.0, 1e-4);
  EXPECT_NEAR(p.ua_rpy_deg[1], 0.0, 1e-4);
  EXPECT_NEAR(p.ua_rpy_deg[2], 30.0, 1e-4);
}

TEST(LiveFeed, GivenAReaderHammeringTheFeed_WhenTheWriterPublishes_ThenEveryPointArrivesInOrder) {
  // GIVEN a reader that copies everything in a tight loop
  LiveFeed feed(50000);
  std::atomic<bool> stop{false};
  std::thread reader([&] {
    while (!stop) (void)feed.all_points(50000);
  });
  // WHEN 20 000 points are published
  for (uint64_t i = 0; i < 20000; ++i) feed.publish(sample(i, 2000 * i, 0.0f));
  stop = true;
  reader.join();
  // THEN none is lost or reordered
  const auto all = feed.all_points(50000);
  ASSERT_EQ(all.size(), 20000u);
  for (uint64_t i = 0; i < all.size(); ++i) ASSERT_EQ(all[i].index, i);
}

}  // namespace
}  // namespace armtwin::experiments::twin
