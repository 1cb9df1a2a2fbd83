#include "experiments/twin/truth_match.hpp"

#include "experiments/twin/session.hpp"
#include "models/arm_model.hpp"
#include "twin_test_util.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace armtwin::experiments::twin {
namespace {

namespace fs = std::filesystem;

// Sample k of the test's truth: at 1 ms steps from 1 s, the upper arm turned k mrad about z, the
// forearm k mrad about x, the elbow at k mrad, the pronation at -k mrad.
sim::TruthSample truth_sample(int64_t k) {
  sim::TruthSample s;
  s.k = k;
  s.t_ns = 1'000'000'000 + 1'000'000 * k;
  s.node[0].q_WS = Eigen::Quaterniond(Eigen::AngleAxisd(1e-3 * k, Eigen::Vector3d::UnitZ()));
  s.node[1].q_WS = Eigen::Quaterniond(Eigen::AngleAxisd(1e-3 * k, Eigen::Vector3d::UnitX()));
  s.joint_count = 5;
  s.q_joint[3] = 1e-3 * k;   // elbow_flexion
  s.q_joint[4] = -1e-3 * k;  // forearm_pronation
  return s;
}

// 1 kHz of it for 1 s, with the arm's joint names.
std::string write_truth(const fs::path& dir) {
  const std::string path = (dir / "truth.csv").string();
  const std::vector<std::string> joints(models::kArmJointNames.begin(), models::kArmJointNames.end());
  sim::TruthCsvWriter w(path, joints);
  for (int64_t k = 0; k < 1000; ++k) w.write(truth_sample(k));
  w.commit();
  return path;
}

TEST(TruthMatcher, GivenA1kHzTruth_WhenFramesAsk_ThenTheNearestSampleWithin1msIsTheirs) {
  // GIVEN
  TruthMatcher m(write_truth(testing::test_dir()), kTruthMatchS);
  ASSERT_EQ(m.elbow_index(), 3);
  ASSERT_EQ(m.pronation_index(), 4);
  // WHEN a frame before the first sample by 2 ms asks THEN nothing is near enough
  EXPECT_EQ(m.nearest(998'000'000), nullptr);
  // WHEN frames at 1.0004 s and 1.0006 s ask THEN samples 0 and 1, 0.4 ms away each
  const sim::TruthSample* a = m.nearest(1'000'400'000);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(a->k, 0);
  EXPECT_NEAR(m.last_mismatch_s(), 0.4e-3, 1e-12);
  const sim::TruthSample* b = m.nearest(1'000'600'000);
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(b->k, 1);
  // WHEN a frame at 1.5 s asks THEN sample 500, with its joints and attitudes
  const sim::TruthSample* c = m.nearest(1'500'000'000);
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(c->k, 500);
  const FrameTruth t = frame_truth(*c, m.elbow_index(), m.pronation_index());
  EXPECT_NEAR(t.elbow_flexion_rad, 0.5, 1e-12);
  EXPECT_NEAR(t.pronation_rad, -0.5, 1e-12);
  EXPECT_NEAR(t.q_WU[0], std::cos(0.25), 1e-12);
  EXPECT_NEAR(t.q_WU[3], std::sin(0.25), 1e-12);
  EXPECT_NEAR(t.q_WF[1], std::sin(0.25), 1e-12);
  // WHEN frames past the last sample ask THEN the last one while within 1 ms, nothing after
  ASSERT_NE(m.nearest(1'999'900'000), nullptr);
  EXPECT_EQ(m.nearest(1'999'900'000)->k, 999);
  EXPECT_EQ(m.nearest(2'001'000'000), nullptr);
}

TEST(TruthMatcher, GivenATruthCsvWithABadRow_WhenOpenedAndWalked_ThenTheErrorNamesFileAndLine) {
  // GIVEN a truth whose third row is cut short
  const fs::path dir = testing::test_dir();
  const std::string path = write_truth(dir);
  std::ifstream in(path);
  std::string header, row1, row2;
  std::getline(in, header);
  std::getline(in, row1);
  std::getline(in, row2);
  in.close();
  std::ofstream(path) << header << "\n" << row1 << "\n" << row2 << "\n" << "2,1002000000,1\n";
  // WHEN walked to it THEN the reader's error names the file and line 4
  try {
    TruthMatcher m(path, kTruthMatchS);
    for (int64_t t = 1'000'000'000; t < 1'010'000'000; t += 1'000'000) m.nearest(t);
    ADD_FAILURE() << "a short row was accepted";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(":4"), std::string::npos) << what;
  }
  // WHEN a session is given it THEN it refuses before writing anything
  SessionParams sp;
  sp.out_dir = (dir / "rec").string();
  sp.truth_csv = path;
  try {
    Session session(sp, nullptr);
    ADD_FAILURE() << "a session took a truth with a short row";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":4"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(sp.out_dir));
}

TEST(Session, GivenATruthCsv_WhenFramesArrive_ThenTheFeedGetsEachFramesTruthAndTheRecordingSaysHowMany) {
  // GIVEN a session recording into a directory, with a truth and a live feed
  const fs::path dir = testing::test_dir();
  SessionParams sp;
  sp.out_dir = (dir / "rec").string();
  sp.truth_csv = write_truth(dir);
  LiveFeed feed(1000);
  Session session(sp, &feed);
  // WHEN host frames at device times 1.000 s, 1.002 s, ... 1.398 s come, and one at 5 s (past
  // the truth's end)
  std::vector<uint8_t> bytes;
  for (uint16_t i = 0; i < 200; ++i) {
    const auto f = testing::host_frame(i, 1'000'000 + 2000u * i);
    bytes.insert(bytes.end(), f.begin(), f.end());
  }
  const auto late = testing::host_frame(200, 5'000'000);
  bytes.insert(bytes.end(), late.begin(), late.end());
  session.on_bytes(bytes.data(), bytes.size(), 1);
  const IngestCounters c = session.finish();
  // THEN each of the first 200 points carries the truth sample at its time (frame i: sample 2i),
  // the last none
  ASSERT_EQ(c.accepted, 201u);
  EXPECT_EQ(session.frames_with_truth(), 200u);
  const auto points = feed.all_points(1000);
  ASSERT_EQ(points.size(), 201u);
  for (int i : {0, 1, 99, 199}) {
    SCOPED_TRACE(i);
    ASSERT_TRUE(points[i].has_truth);
    EXPECT_NEAR(points[i].elbow_flexion_true_deg, 2e-3 * i * 180.0 / M_PI, 1e-4);
    EXPECT_NEAR(points[i].q_WU_true[3], std::sin(1e-3 * i), 1e-6);
  }
  EXPECT_FALSE(points[200].has_truth);
  // and stats.json names the truth and counts the frames that had one
  std::ifstream stats(fs::path(sp.out_dir) / "stats.json");
  const nlohmann::json j = nlohmann::json::parse(stats);
  EXPECT_EQ(j["truth"]["file"], sp.truth_csv);
  EXPECT_EQ(j["truth"]["frames_with_truth"], 200);
}

}  // namespace
}  // namespace armtwin::experiments::twin
