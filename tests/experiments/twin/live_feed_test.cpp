#include "experiments/twin/live_feed.hpp"

#include <gtest/gtest.h>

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
