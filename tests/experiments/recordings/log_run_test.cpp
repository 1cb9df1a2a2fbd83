#include "experiments/recordings/log_run.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <numbers>

namespace armtwin::experiments {
namespace {

// GIVEN a synthetic log of a level sensor turning about z at a constant rate, with a perfect
// accelerometer and magnetometer and the exact reference, the fusion tracks it closely.
TEST(RunLog, GivenExactConstantYawRateLogWhenFusedThenErrorSmall) {
  const std::string path = ::testing::TempDir() + "/yaw_rate.csv";
  {
    std::ofstream out(path);
    out << "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,ref_qw,ref_qx,ref_qy,ref_qz,"
           "movement\n";
    const double rate = 0.5;  // rad/s
    const Eigen::Vector3d m_W(-2.58, 33.95, -37.01);
    const double yaw0 = 0.3;
    for (int k = 0; k < 4000; ++k) {
      const double t = k * 0.005;
      const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw0 + rate * t, Eigen::Vector3d::UnitZ()));
      const Eigen::Vector3d m_S = q.conjugate() * m_W;
      out << t << ",0,0," << rate << ",0,0,9.80665," << m_S.x() << ',' << m_S.y() << ',' << m_S.z()
          << ',' << q.w() << ',' << q.x() << ',' << q.y() << ',' << q.z() << ",1\n";
    }
  }
  // The field points 4.35 deg west of north: with that declination the filter's heading is
  // geographic, as the reference's is.
  LogFusionParams p;
  p.mahony.declination_rad = static_cast<fusion::Scalar>(std::atan2(-2.58, 33.95));
  const LogScore s = run_log(path, broad_format(), p);
  EXPECT_EQ(s.samples, 4000);
  EXPECT_EQ(s.scored, 4000);  // the first sample initialises the filter and counts, as in BROAD
  EXPECT_LT(s.before.total_deg, 0.2);
  EXPECT_LT(s.after.total_deg, 0.5);
  EXPECT_LT(s.before.inclination_deg, 0.05);
  // Without the declination the whole field offset shows as heading error.
  const LogScore magnetic = run_log(path, broad_format(), LogFusionParams{});
  EXPECT_NEAR(magnetic.before.heading_deg, 4.35, 0.2);
}

// GIVEN the real BROAD trials and the benchmark's own Mahony setting, WHEN our firmware Mahony runs
// them, THEN it reproduces the benchmark's published Mahony figures (experiments/data/README.md).
TEST(RunLog, GivenBroadTrialsWhenRunAsBenchmarkMahonyThenPublishedFiguresReproduced) {
  struct Case {
    const char* file;
    double total, heading, inclination;
  };
  const Case cases[] = {{"02_undisturbed_slow_rotation_B.csv", 2.97, 2.89, 0.66},
                        {"06_undisturbed_fast_rotation_A.csv", 4.29, 3.84, 1.90},
                        {"15_undisturbed_fast_translation_A.csv", 9.20, 6.95, 6.04},
                        {"24_disturbed_tapping_A.csv", 2.15, 1.89, 1.01},
                        {"30_disturbed_stationary_magnet_C.csv", 10.93, 7.39, 8.07},
                        {"33_disturbed_attached_magnet_2cm.csv", 10.96, 8.39, 7.07}};
  for (const auto& c : cases) {
    const LogScore s = run_log(std::string(ARMTWIN_BINARY_DIR) + "/data/broad/" + c.file,
                               broad_format(), broad_benchmark_mahony());
    // Float vs the reference's double, and their filter's initialisation details: 0.3 deg.
    EXPECT_NEAR(s.before.total_deg, c.total, 0.3) << c.file;
    EXPECT_NEAR(s.before.heading_deg, c.heading, 0.3) << c.file;
    EXPECT_NEAR(s.before.inclination_deg, c.inclination, 0.3) << c.file;
  }
}

std::string error_of(const std::function<void()>& f) {
  return ::armtwin::test::message_of(f);
}

// A level, still sensor in a field pointing north, at 200 Hz; its reference is turned `ref_yaw`
// about up, so every scored sample is off by that much in heading and not at all in inclination.
ImuLog still_log(int n, double ref_yaw_rad, double accel_scale = 1.0) {
  ImuLog log;
  log.rate_hz = 200.0;
  const Eigen::Vector3d m_W(0.0, 30.0, -40.0);
  for (int k = 0; k < n; ++k) {
    ImuLogSample s;
    s.line = k + 1;
    s.t_s = k / 200.0;
    s.f_S = Eigen::Vector3d(0, 0, 9.80665) * accel_scale;
    s.m_S = m_W;
    s.has_mag = true;
    s.has_reference = true;
    s.q_ref_WS = Eigen::Quaterniond(Eigen::AngleAxisd(ref_yaw_rad, Eigen::Vector3d::UnitZ()));
    s.scored = k % 2 == 0;
    log.rows.push_back(s);
  }
  log.has_reference = true;
  return log;
}

// GIVEN a log built in memory whose reference is 10 deg off in heading, WHEN scored with a trace,
// THEN one trace entry per scored row, each 10 deg heading and 0 inclination, and the score is the
// RMS of the trace.
TEST(ScoreLog, GivenInMemoryLogWithHeadingOffsetWhenScoredThenTraceAndRmsAgree) {
  const double yaw = 10.0 * std::numbers::pi / 180.0;
  const ImuLog log = still_log(400, yaw);
  LogTrace trace;
  const LogScore s = score_log(log, LogFusionParams{}, &trace);
  EXPECT_EQ(s.samples, 400);
  EXPECT_EQ(s.scored, 200);
  ASSERT_EQ(trace.t_s.size(), 200u);
  ASSERT_EQ(trace.err_before.size(), 200u);
  ASSERT_EQ(trace.err_after.size(), 200u);
  double sum2 = 0.0;
  for (size_t i = 0; i < trace.t_s.size(); ++i) {
    EXPECT_DOUBLE_EQ(trace.t_s[i], static_cast<double>(2 * i) / 200.0);
    EXPECT_NEAR(trace.err_before[i].heading_deg, 10.0, 0.05) << i;
    EXPECT_NEAR(trace.err_before[i].inclination_deg, 0.0, 0.05) << i;
    EXPECT_NEAR(trace.err_after[i].heading_deg, 10.0, 0.05) << i;
    sum2 += trace.err_before[i].total_deg * trace.err_before[i].total_deg;
  }
  EXPECT_NEAR(s.before.total_deg, std::sqrt(sum2 / 200.0), 1e-9);
  EXPECT_DOUBLE_EQ(s.duration_s, 399.0 / 200.0);
}

// GIVEN the same rows in memory and written as a CSV, WHEN scored and run, THEN the same numbers.
TEST(ScoreLog, GivenRowsInMemoryAndAsCsvWhenScoredThenIdentical) {
  const ImuLog log = still_log(300, 0.2);
  const std::string path = ::testing::TempDir() + "/still.csv";
  {
    std::FILE* f = std::fopen(path.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs(
        "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,ref_qw,ref_qx,ref_qy,"
        "ref_qz,movement\n",
        f);
    for (const auto& r : log.rows) {
      const auto& q = r.q_ref_WS;
      std::fprintf(f,
                   "%.17g,0,0,0,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n",
                   r.t_s, r.f_S.x(), r.f_S.y(), r.f_S.z(), r.m_S.x(), r.m_S.y(), r.m_S.z(), q.w(),
                   q.x(), q.y(), q.z(), r.scored ? 1 : 0);
    }
    std::fclose(f);
  }
  const LogScore a = score_log(log, LogFusionParams{});
  const LogScore b = run_log(path, broad_format(), LogFusionParams{});
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.scored, b.scored);
  EXPECT_EQ(a.before.total_deg, b.before.total_deg);
  EXPECT_EQ(a.after.heading_deg, b.after.heading_deg);
  EXPECT_EQ(a.after.inclination_deg, b.after.inclination_deg);
}

// GIVEN a log whose accelerometer reads zero throughout, WHEN scored, THEN an error (not a score
// of 0 rows) naming the log.
TEST(ScoreLog, GivenAllZeroAccelerometerWhenScoredThenError) {
  ImuLog log = still_log(50, 0.0, 0.0);
  log.path = "zero_acc.csv";
  const std::string e = error_of([&] { score_log(log, LogFusionParams{}); });
  EXPECT_NE(e.find("zero_acc.csv: the filter never started"), std::string::npos) << e;
}

// GIVEN rows in memory whose time goes back or jumps by 1e12 s, WHEN scored, THEN the error names
// the row.
TEST(ScoreLog, GivenBadTimeStepsInMemoryWhenScoredThenErrorNamesRow) {
  ImuLog log = still_log(10, 0.0);
  log.path = "mem";
  log.rows[4].t_s = log.rows[3].t_s;
  std::string e = error_of([&] { score_log(log, LogFusionParams{}); });
  EXPECT_NE(e.find("mem:5: time does not increase"), std::string::npos) << e;
  log = still_log(10, 0.0);
  log.path = "mem";
  for (size_t k = 6; k < log.rows.size(); ++k) log.rows[k].t_s += 1e12;
  e = error_of([&] { score_log(log, LogFusionParams{}); });
  EXPECT_NE(e.find("mem:7: time jumps by"), std::string::npos) << e;
  log.rows.resize(1);
  e = error_of([&] { score_log(log, LogFusionParams{}); });
  EXPECT_NE(e.find("mem: fewer than two rows"), std::string::npos) << e;
}

// GIVEN a log file whose accelerometer is all zero, WHEN run, THEN the error names the file.
TEST(RunLog, GivenAllZeroAccelerometerFileWhenRunThenErrorNamesFile) {
  const std::string path = ::testing::TempDir() + "/zero_acc_file.csv";
  {
    std::ofstream out(path);
    out << "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n";
    for (int k = 0; k < 20; ++k) out << k * 0.01 << ",0,0,0,0,0,0\n";
  }
  ImuLogFormat f = broad_format();
  f.mag = {"", "", ""};
  f.reference = {"", "", "", ""};
  f.scored.clear();
  const std::string e = error_of([&] { run_log(path, f, LogFusionParams{}); });
  EXPECT_NE(e.find(path + ": the filter never started"), std::string::npos) << e;
}

}  // namespace
}  // namespace armtwin::experiments
