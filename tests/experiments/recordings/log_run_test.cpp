#include "experiments/recordings/log_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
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
                        {"15_undisturbed_fast_translation_A.csv", 9.20, 6.95, 6.04},
                        {"30_disturbed_stationary_magnet_C.csv", 10.93, 7.39, 8.07}};
  for (const auto& c : cases) {
    const LogScore s = run_log(std::string(ARMTWIN_BINARY_DIR) + "/data/broad/" + c.file,
                               broad_format(), broad_benchmark_mahony());
    // Float vs the reference's double, and their filter's initialisation details: 0.3 deg.
    EXPECT_NEAR(s.before.total_deg, c.total, 0.3) << c.file;
    EXPECT_NEAR(s.before.heading_deg, c.heading, 0.3) << c.file;
    EXPECT_NEAR(s.before.inclination_deg, c.inclination, 0.3) << c.file;
  }
}

}  // namespace
}  // namespace armtwin::experiments
