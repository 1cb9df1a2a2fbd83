// sim/truth/truth_io: the CSV stream round-trips exactly, is deterministic, and never leaves a
// half-written output behind.
#include "sim/truth/truth_generator.hpp"
#include "sim/truth/truth_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

namespace armtwin::sim {
namespace {

namespace fs = std::filesystem;
const std::string kUrdf = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";

std::string temp_path(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("armtwin_truth_io_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return (dir / name).string();
}

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TruthConfig scenario() {
  TruthConfig c;
  c.arm_urdf_path = kUrdf;
  SmoothRandom s;
  s.seed = 2026;
  c.motion = s;
  c.duration_s = 0.5;
  return c;
}

std::string write_run(const TruthConfig& c, const std::string& path) {
  TruthGenerator g(c);
  TruthCsvWriter w(path, g.joint_names());
  TruthSample s;
  while (g.next(s)) w.write(s);
  w.commit();
  return slurp(path);
}

TEST(TruthIo, GivenSameScenarioTwiceWhenWrittenThenFilesAreByteIdentical) {
  const std::string a = write_run(scenario(), temp_path("a.csv"));
  const std::string b = write_run(scenario(), temp_path("b.csv"));
  EXPECT_GT(a.size(), 100000u);
  EXPECT_TRUE(a == b);
  // A different seed really changes the output (the comparison above can fail).
  TruthConfig other = scenario();
  std::get<SmoothRandom>(other.motion).seed = 2027;
  EXPECT_FALSE(a == write_run(other, temp_path("c.csv")));
}

TEST(TruthIo, GivenWrittenFileWhenReadBackThenEverySampleIsExactlyEqual) {
  const TruthConfig c = scenario();
  std::vector<TruthSample> written;
  {
    TruthGenerator g(c);
    TruthCsvWriter w(temp_path("rt.csv"), g.joint_names());
    TruthSample s;
    while (g.next(s)) {
      w.write(s);
      written.push_back(s);
    }
    w.commit();
  }
  std::vector<std::string> names;
  const auto read = read_truth_csv(temp_path("rt.csv"), &names);
  ASSERT_EQ(read.size(), written.size());
  ASSERT_EQ(names.size(), 5u);
  EXPECT_EQ(names[3], "elbow_flexion");
  for (size_t i = 0; i < read.size(); ++i) {
    const TruthSample &r = read[i], &w = written[i];
    EXPECT_EQ(r.k, w.k);
    EXPECT_EQ(r.t_ns, w.t_ns);
    ASSERT_EQ(r.joint_count, w.joint_count);
    for (int n = 0; n < kNodeCount; ++n) {
      EXPECT_EQ(r.node[n].q_WS.coeffs(), w.node[n].q_WS.coeffs());
      EXPECT_EQ(r.node[n].p_WS_W, w.node[n].p_WS_W);
      EXPECT_EQ(r.node[n].v_WS_W, w.node[n].v_WS_W);
      EXPECT_EQ(r.node[n].omega_S, w.node[n].omega_S);
      EXPECT_EQ(r.node[n].alpha_S, w.node[n].alpha_S);
      EXPECT_EQ(r.node[n].f_S, w.node[n].f_S);
      EXPECT_EQ(r.node[n].m_S, w.node[n].m_S);
      EXPECT_EQ(r.node[n].rpy, w.node[n].rpy);
    }
    for (int j = 0; j < r.joint_count; ++j) {
      EXPECT_EQ(r.q_joint[j], w.q_joint[j]);
      EXPECT_EQ(r.qd_joint[j], w.qd_joint[j]);
    }
  }
}

TEST(TruthIo, GivenWriterDestroyedWithoutCommitThenEarlierOutputIsUntouched) {
  const std::string path = temp_path("keep.csv");
  { std::ofstream(path) << "earlier output\n"; }
  {
    TruthCsvWriter w(path, {"rig_axis"});
    TruthSample s;
    s.joint_count = 1;
    w.write(s);
    EXPECT_TRUE(fs::exists(path + ".tmp"));
  }  // e.g. an exception unwound the run
  EXPECT_EQ(slurp(path), "earlier output\n");
  EXPECT_FALSE(fs::exists(path + ".tmp"));
}

TEST(TruthIo, GivenHeaderRowWhenWrittenThenColumnsAreTheDocumentedOnes) {
  const auto cols = truth_csv_columns({"rig_axis"});
  ASSERT_EQ(cols.size(), 2u + 2 * 25 + 2);
  EXPECT_EQ(cols[0], "k");
  EXPECT_EQ(cols[1], "t_ns");
  EXPECT_EQ(cols[2], "ua_qw");
  EXPECT_EQ(cols[5], "ua_qz");
  EXPECT_EQ(cols[6], "ua_px_m");
  EXPECT_EQ(cols[9], "ua_vx_m_s");
  EXPECT_EQ(cols[12], "ua_wx_rad_s");
  EXPECT_EQ(cols[15], "ua_ax_rad_s2");
  EXPECT_EQ(cols[18], "ua_fx_m_s2");
  EXPECT_EQ(cols[21], "ua_mx_uT");
  EXPECT_EQ(cols[24], "ua_roll_rad");
  EXPECT_EQ(cols[26], "ua_yaw_rad");
  EXPECT_EQ(cols[27], "fa_qw");
  EXPECT_EQ(cols[52], "q_rig_axis_rad");
  EXPECT_EQ(cols[53], "qd_rig_axis_rad_s");
}

TEST(TruthIo, GivenCorruptRowWhenReadThenErrorNamesFileAndLine) {
  const std::string path = temp_path("bad.csv");
  {
    TruthCsvWriter w(path, {"rig_axis"});
    TruthSample s;
    s.joint_count = 1;
    w.write(s);
    w.commit();
  }
  { std::ofstream(path, std::ios::app) << "1,1000000,abc\n"; }
  TruthCsvReader r(path);
  TruthSample s;
  EXPECT_TRUE(r.next(s));
  try {
    r.next(s);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armtwin::sim
