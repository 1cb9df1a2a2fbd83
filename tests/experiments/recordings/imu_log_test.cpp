#include "experiments/recordings/imu_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

namespace armtwin::experiments {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  ADD_FAILURE() << "nothing thrown";
  return "";
}

TEST(ImuLogReader, GivenBroadLayoutWhenReadThenValuesNanReferenceAndScoredFlag) {
  const std::string path = write_temp("broad_like.csv",
                                      "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,"
                                      "ref_qw,ref_qx,ref_qy,ref_qz,movement\n"
                                      "0.0,0.1,0.2,0.3,0,0,9.81,1,2,3,nan,nan,nan,nan,0\n"
                                      "0.0035,0.1,0.2,0.3,0,0,9.81,1,2,3,2,0,0,0,1\n");
  ImuLogReader r(path, broad_format());
  ImuLogSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_EQ(s.line, 2);
  EXPECT_DOUBLE_EQ(s.omega_S.y(), 0.2);
  EXPECT_DOUBLE_EQ(s.f_S.z(), 9.81);
  EXPECT_TRUE(s.has_mag);
  EXPECT_FALSE(s.has_reference);
  EXPECT_FALSE(s.scored);
  ASSERT_TRUE(r.next(s));
  EXPECT_TRUE(s.has_reference);
  EXPECT_DOUBLE_EQ(s.q_ref_WS.w(), 1.0);  // normalised
  EXPECT_TRUE(s.scored);
  EXPECT_FALSE(r.next(s));
}

TEST(ImuLogReader, GivenFormatFileWithUnitsAxesAndNedWhenReadThenConvertedToOurFrames) {
  const std::string fmt = write_temp("fmt.toml", R"([columns]
time = "time_ms"
gyro = ["gx", "gy", "gz"]
accel = ["ax", "ay", "az"]
mag = []
reference = ["qw", "qx", "qy", "qz"]
scored = ""
[units]
time = "1 ms"
gyro = "1 deg/s"
accel = "g"
[frame]
reference_world = "NED"
axes = ["+y", "+x", "-z"]
)");
  const ImuLogFormat f = load_imu_log_format(fmt);
  const std::string path = write_temp("ned.csv",
                                      "time_ms,gx,gy,gz,ax,ay,az,qw,qx,qy,qz\n"
                                      "10,90,180,45,0,0,-1,1,0,0,0\n");
  ImuLogReader r(path, f);
  ImuLogSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_DOUBLE_EQ(s.t_s, 0.010);
  const double d = std::numbers::pi / 180.0;
  EXPECT_NEAR(s.omega_S.x(), 180 * d, 1e-12);  // S x = log y
  EXPECT_NEAR(s.omega_S.y(), 90 * d, 1e-12);   // S y = log x
  EXPECT_NEAR(s.omega_S.z(), -45 * d, 1e-12);  // S z = -log z
  EXPECT_NEAR(s.f_S.z(), 9.80665, 1e-12);
  EXPECT_FALSE(s.has_mag);
  EXPECT_TRUE(s.scored);
  // A sensor aligned with NED, seen from ENU: its x (north) is ENU y, its z (down) is -ENU z.
  const Eigen::Vector3d x_W = s.q_ref_WS * Eigen::Vector3d::UnitX();
  const Eigen::Vector3d z_W = s.q_ref_WS * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR((x_W - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((z_W + Eigen::Vector3d::UnitZ()).norm(), 0.0, 1e-12);
}

TEST(ImuLogReader, GivenBadCellWhenReadThenErrorNamesFileLineAndColumn) {
  const std::string path = write_temp("bad.csv",
                                      "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z\n"
                                      "0,0,0,0,0,0,9.8\n"
                                      "0.01,0,zero,0,0,0,9.8\n");
  ImuLogFormat f = broad_format();
  f.mag = {"", "", ""};
  f.reference = {"", "", "", ""};
  f.scored.clear();
  ImuLogReader r(path, f);
  ImuLogSample s;
  ASSERT_TRUE(r.next(s));
  const std::string e = error_of([&] { r.next(s); });
  EXPECT_NE(e.find("bad.csv:3: column 'gyr_y'"), std::string::npos) << e;
}

TEST(ImuLogReader, GivenMissingColumnWhenOpenedThenErrorNamesIt) {
  const std::string path = write_temp("nocol.csv", "t_s,gyr_x\n0,0\n");
  const std::string e = error_of([&] { ImuLogReader r(path, broad_format()); });
  EXPECT_NE(e.find("column 'gyr_y': no such column"), std::string::npos) << e;
}

TEST(ImuLogFormat, GivenUnknownKeyWhenLoadedThenErrorWithLine) {
  const std::string fmt = write_temp("badfmt.toml", "[units]\ngyro = \"1 deg/s\"\nacel = \"g\"\n");
  const std::string e = error_of([&] { load_imu_log_format(fmt); });
  EXPECT_NE(e.find("badfmt.toml:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("units.acel"), std::string::npos) << e;
}

}  // namespace
}  // namespace armtwin::experiments
