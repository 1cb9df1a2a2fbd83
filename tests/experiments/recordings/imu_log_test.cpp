#include "experiments/recordings/imu_log.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>

namespace armtwin::experiments {
namespace {

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  return ::armtwin::test::message_of(f);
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

// The BROAD header with positions, and one valid row to go with it.
const char* kBroadHeader =
    "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,ref_qw,ref_qx,ref_qy,ref_qz,"
    "movement,ref_px,ref_py,ref_pz\n";

TEST(ImuLogReader, GivenBroadPositionsWhenReadThenMetresInEnuAndNanMeansNone) {
  const std::string path =
      write_temp("broad_pos.csv", std::string(kBroadHeader) +
                                      "0.0,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,0.0947,-0.5619,1.2237\n"
                                      "0.0035,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,nan,nan,nan\n");
  ImuLogReader r(path, broad_format());
  ImuLogSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_TRUE(s.has_position);
  EXPECT_DOUBLE_EQ(s.p_ref_W.x(), 0.0947);
  EXPECT_DOUBLE_EQ(s.p_ref_W.y(), -0.5619);
  EXPECT_DOUBLE_EQ(s.p_ref_W.z(), 1.2237);
  ASSERT_TRUE(r.next(s));
  EXPECT_FALSE(s.has_position);
}

TEST(ImuLogReader, GivenDefaultFormatAndNoPositionColumnsWhenReadThenNoPositions) {
  const std::string path = write_temp("broad_nopos.csv",
                                      "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,"
                                      "ref_qw,ref_qx,ref_qy,ref_qz,movement\n"
                                      "0.0,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1\n");
  ImuLogReader r(path, broad_format());
  ImuLogSample s;
  ASSERT_TRUE(r.next(s));
  EXPECT_FALSE(s.has_position);
}

// GIVEN positions in mm in a NED world, WHEN read, THEN metres in ENU: (north, east, down) becomes
// (east, north, up).
TEST(ImuLogReader, GivenMillimetreNedPositionsWhenReadThenMetresEnu) {
  const std::string fmt = write_temp("fmt_pos.toml", R"([columns]
mag = []
reference = []
scored = ""
position = ["pn", "pe", "pd"]
[units]
position = "1 mm"
[frame]
reference_world = "NED"
)");
  const ImuLogFormat f = load_imu_log_format(fmt);
  EXPECT_TRUE(f.position_required);
  const std::string path = write_temp("ned_pos.csv",
                                      "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,pn,pe,pd\n"
                                      "0,0,0,0,0,0,9.8,1000,2000,3000\n");
  ImuLogReader r(path, f);
  ImuLogSample s;
  ASSERT_TRUE(r.next(s));
  ASSERT_TRUE(s.has_position);
  EXPECT_NEAR(s.p_ref_W.x(), 2.0, 1e-12);
  EXPECT_NEAR(s.p_ref_W.y(), 1.0, 1e-12);
  EXPECT_NEAR(s.p_ref_W.z(), -3.0, 1e-12);
}

TEST(ImuLogReader, GivenNamedPositionColumnMissingFromHeaderWhenOpenedThenErrorNamesIt) {
  const std::string fmt =
      write_temp("fmt_pos_missing.toml", "[columns]\nposition = [\"px\", \"py\", \"pz\"]\n");
  const std::string path = write_temp("pos_missing.csv",
                                      "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,"
                                      "ref_qw,ref_qx,ref_qy,ref_qz,movement,px,py\n");
  const ImuLogFormat f = load_imu_log_format(fmt);
  const std::string e = error_of([&] { ImuLogReader r(path, f); });
  EXPECT_NE(e.find("pos_missing.csv:1: column 'pz': no such column"), std::string::npos) << e;
}

TEST(ImuLogFormat, GivenRepeatedAxisWhenLoadedThenErrorNamesFrameAxes) {
  const std::string fmt =
      write_temp("axes_repeat.toml", "[frame]\naxes = [\"+x\", \"+x\", \"+z\"]\n");
  const std::string e = error_of([&] { load_imu_log_format(fmt); });
  EXPECT_NE(e.find("axes_repeat.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("frame.axes"), std::string::npos) << e;
  EXPECT_NE(e.find("exactly once"), std::string::npos) << e;
}

TEST(ImuLogFormat, GivenReflectedAxesWhenLoadedThenErrorSaysNotARotation) {
  const std::string fmt =
      write_temp("axes_reflect.toml", "[frame]\naxes = [\"+x\", \"+y\", \"-z\"]\n");
  const std::string e = error_of([&] { load_imu_log_format(fmt); });
  EXPECT_NE(e.find("axes_reflect.toml:2:"), std::string::npos) << e;
  EXPECT_NE(e.find("frame.axes"), std::string::npos) << e;
  EXPECT_NE(e.find("not a rotation"), std::string::npos) << e;
}

TEST(ImuLogFormat, GivenZeroUnitsWhenLoadedThenErrorNamesTheKey) {
  struct Case {
    const char* text;
    int line;
    const char* key;
  };
  for (const Case& c : {Case{"[units]\ngyro = \"0 deg/s\"\n", 2, "units.gyro"},
                        Case{"[units]\naccel = \"g\"\ntime = \"0 s\"\n", 3, "units.time"},
                        Case{"[units]\nmag = \"-1 uT\"\n", 2, "units.mag"},
                        Case{"[units]\nposition = \"0 mm\"\n", 2, "units.position"}}) {
    const std::string fmt = write_temp("zero_unit.toml", c.text);
    const std::string e = error_of([&] { load_imu_log_format(fmt); });
    EXPECT_NE(e.find("zero_unit.toml:" + std::to_string(c.line) + ":"), std::string::npos) << e;
    EXPECT_NE(e.find(c.key), std::string::npos) << e;
    EXPECT_NE(e.find("positive"), std::string::npos) << e;
  }
}

TEST(ImuLogFormat, GivenPositionUnitNotALengthWhenLoadedThenError) {
  const std::string fmt = write_temp("pos_unit.toml", "[units]\nposition = \"1 s\"\n");
  const std::string e = error_of([&] { load_imu_log_format(fmt); });
  EXPECT_NE(e.find("units.position"), std::string::npos) << e;
}

// GIVEN a nan in acc_x, WHEN read, THEN the error names acc_x (not a gyro column).
TEST(ImuLogReader, GivenNanAccelWhenReadThenErrorNamesThatColumn) {
  const std::string path = write_temp(
      "nan_acc.csv", std::string(kBroadHeader) + "0.0,0,0,0,nan,0,9.81,1,2,3,1,0,0,0,1,0,0,0\n");
  ImuLogReader r(path, broad_format());
  ImuLogSample s;
  const std::string e = error_of([&] { r.next(s); });
  EXPECT_NE(e.find("nan_acc.csv:2: column 'acc_x': accelerometer values must be finite"),
            std::string::npos)
      << e;
}

TEST(ImuLogReader, GivenTimeJumpOf1e12SecondsWhenReadThenErrorNamesLineAndColumn) {
  const std::string path =
      write_temp("jump.csv", std::string(kBroadHeader) +
                                 "0.0,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,0,0,0\n"
                                 "0.01,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,0,0,0\n"
                                 "1e12,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,0,0,0\n");
  const std::string e = error_of([&] { read_imu_log(path, broad_format()); });
  EXPECT_NE(e.find("jump.csv:4: column 't_s': time jumps by"), std::string::npos) << e;
}

TEST(ImuLogReader, GivenRepeatedTimeWhenReadThenErrorNamesLine) {
  const std::string path =
      write_temp("repeat_t.csv", std::string(kBroadHeader) +
                                     "0.5,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,0,0,0\n"
                                     "0.5,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,0,0,0\n");
  const std::string e = error_of([&] { read_imu_log(path, broad_format()); });
  EXPECT_NE(e.find("repeat_t.csv:3: column 't_s': time does not increase"), std::string::npos) << e;
}

// GIVEN a CSV log, WHEN read whole, THEN every row in order, the rate from its span, and what the
// log carries.
TEST(ReadImuLog, GivenCsvWhenReadWholeThenRowsRateAndContents) {
  std::string text = kBroadHeader;
  for (int k = 0; k < 5; ++k)
    text += std::to_string(k * 0.004) + ",0,0,0,0,0,9.81,1,2,3," +
            (k == 0 ? "nan,nan,nan,nan" : "1,0,0,0") + ",1,nan,nan,nan\n";
  const ImuLog log = read_imu_log(write_temp("whole.csv", text), broad_format());
  ASSERT_EQ(log.rows.size(), 5u);
  EXPECT_EQ(log.rows[4].line, 6);
  EXPECT_NEAR(log.rate_hz, 250.0, 1e-9);
  EXPECT_TRUE(log.has_reference);
  EXPECT_FALSE(log.has_position);
  EXPECT_FALSE(log.rows[0].has_reference);
}

TEST(ReadTrial, GivenUnknownExtensionWhenReadThenErrorNamesFile) {
  const std::string p = write_temp("trial.txt", "x\n");
  const std::string e = error_of([&] { read_trial(p); });
  EXPECT_NE(e.find(p + ": expected a .csv log or a BROAD .mat file"), std::string::npos) << e;
}

TEST(ReadTrial, GivenCsvAndFormatWhenReadThenFormatUsed) {
  const std::string fmt = write_temp("trial_fmt.toml", "[units]\ntime = \"1 ms\"\n");
  const ImuLogFormat f = load_imu_log_format(fmt);
  const std::string p = write_temp("trial_ms.CSV", std::string(kBroadHeader) +
                                                       "0,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,0,0,0\n"
                                                       "4,0,0,0,0,0,9.81,1,2,3,1,0,0,0,1,0,0,0\n");
  EXPECT_DOUBLE_EQ(read_trial(p, &f).rows[1].t_s, 0.004);
  EXPECT_DOUBLE_EQ(read_trial(p).rows[1].t_s, 4.0);
}

TEST(ListTrials, GivenDirectoryWhenListedThenSortedCsvAndMatOnly) {
  const std::string dir = ::testing::TempDir() + "/trials_dir";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir + "/sub.csv");  // a directory, not a trial
  for (const char* name : {"b.mat", "a.csv", "c.csv.xz", "notes.md", "C.CSV"})
    std::ofstream(dir + "/" + name) << "x";
  const std::vector<std::string> got = list_trials(dir);
  const std::vector<std::string> want = {dir + "/C.CSV", dir + "/a.csv", dir + "/b.mat"};
  EXPECT_EQ(got, want);
}

TEST(ListTrials, GivenNoTrialsWhenListedThenError) {
  const std::string dir = ::testing::TempDir() + "/no_trials_dir";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/readme.md") << "x";
  std::string e = error_of([&] { list_trials(dir); });
  EXPECT_NE(e.find(dir + ": no trials"), std::string::npos) << e;
  e = error_of([&] { list_trials(dir + "/missing"); });
  EXPECT_NE(e.find("not a directory"), std::string::npos) << e;
}

}  // namespace
}  // namespace armtwin::experiments
