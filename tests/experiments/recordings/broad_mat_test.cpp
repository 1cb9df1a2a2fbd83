// BROAD MAT files: fixtures written with matio itself (v5 and v7.3), read back through
// read_broad_mat, and compared with the same numbers written as a BROAD CSV through read_imu_log.
#include "experiments/recordings/broad_mat.hpp"
#include "experiments/recordings/log_run.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>
#include <matio.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <vector>

namespace armtwin::experiments {
namespace {

std::string error_of(const std::function<void()>& f) {
  return ::armtwin::test::message_of(f);
}

// A trial's variables, row-major per sample, as the test writes them.
struct Trial {
  size_t n = 0;
  double rate_hz = 285.714;
  std::vector<std::array<double, 3>> gyr, acc, mag, pos;
  std::vector<std::array<double, 4>> quat;
  std::vector<uint8_t> movement;
};

// A level sensor turning slowly about z, with lost markers on a few rows.
Trial make_trial(size_t n) {
  Trial t;
  t.n = n;
  const double nan = std::nan("");
  const Eigen::Vector3d m_W(-2.58, 33.95, -37.01);
  for (size_t k = 0; k < n; ++k) {
    const double time = static_cast<double>(k) / t.rate_hz;
    const double yaw = 0.3 + 0.4 * time;
    const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
    const Eigen::Vector3d f_S = q.conjugate() * Eigen::Vector3d(0, 0, 9.80665);
    const Eigen::Vector3d m_S = q.conjugate() * m_W;
    t.gyr.push_back({0.001 * static_cast<double>(k % 7), -0.002, 0.4});
    t.acc.push_back({f_S.x(), f_S.y(), f_S.z()});
    t.mag.push_back({m_S.x(), m_S.y(), m_S.z()});
    const bool lost = k % 11 == 5;
    t.quat.push_back(lost ? std::array<double, 4>{nan, nan, nan, nan}
                          : std::array<double, 4>{q.w(), q.x(), q.y(), q.z()});
    t.pos.push_back(lost ? std::array<double, 3>{nan, nan, nan}
                         : std::array<double, 3>{0.1 + 0.001 * k, -0.56, 1.22});
    t.movement.push_back(k >= 3 ? 1 : 0);
  }
  return t;
}

// Column-major N x cols, as MATLAB stores it.
template <size_t C>
std::vector<double> column_major(const std::vector<std::array<double, C>>& rows) {
  std::vector<double> out(rows.size() * C);
  for (size_t r = 0; r < rows.size(); ++r)
    for (size_t c = 0; c < C; ++c) out[r + rows.size() * c] = rows[r][c];
  return out;
}

struct WriteOptions {
  std::string skip;                    // a variable left out
  std::map<std::string, size_t> rows;  // a variable written with fewer rows
  size_t acc_cols = 3;                 // imu_acc written with this many columns
  bool movement_double = false;        // movement as double instead of logical
};

void put(mat_t* mat, const char* name, std::vector<double> data, size_t rows, size_t cols) {
  size_t dims[2] = {rows, cols};
  matvar_t* v = Mat_VarCreate(name, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, data.data(), 0);
  ASSERT_NE(v, nullptr) << name;
  ASSERT_EQ(Mat_VarWrite(mat, v, MAT_COMPRESSION_ZLIB), 0) << name;
  Mat_VarFree(v);
}

void write_mat(const std::string& path, mat_ft version, const Trial& t,
               const WriteOptions& o = {}) {
  std::remove(path.c_str());
  mat_t* mat = Mat_CreateVer(path.c_str(), nullptr, version);
  ASSERT_NE(mat, nullptr) << "matio cannot create " << path;
  auto rows_of = [&](const std::string& name) {
    const auto it = o.rows.find(name);
    return it == o.rows.end() ? t.n : it->second;
  };
  auto matrix = [&](const char* name, const auto& rows, size_t cols) {
    if (o.skip == name) return;
    const size_t n = rows_of(name);
    std::vector<std::array<double, 4>> wide(n);
    for (size_t r = 0; r < n; ++r)
      for (size_t c = 0; c < cols; ++c) wide[r][c] = c < rows[r].size() ? rows[r][c] : 0.0;
    std::vector<double> data(n * cols);
    for (size_t r = 0; r < n; ++r)
      for (size_t c = 0; c < cols; ++c) data[r + n * c] = wide[r][c];
    put(mat, name, data, n, cols);
  };
  matrix("imu_gyr", t.gyr, 3);
  matrix("imu_acc", t.acc, o.acc_cols);
  matrix("imu_mag", t.mag, 3);
  matrix("opt_quat", t.quat, 4);
  matrix("opt_pos", t.pos, 3);
  if (o.skip != "movement") {
    const size_t n = rows_of("movement");
    if (o.movement_double) {
      std::vector<double> d(t.movement.begin(), t.movement.begin() + static_cast<long>(n));
      put(mat, "movement", d, n, 1);
    } else {
      std::vector<uint8_t> d(t.movement.begin(), t.movement.begin() + static_cast<long>(n));
      size_t dims[2] = {n, 1};
      matvar_t* v =
          Mat_VarCreate("movement", MAT_C_UINT8, MAT_T_UINT8, 2, dims, d.data(), MAT_F_LOGICAL);
      ASSERT_NE(v, nullptr);
      ASSERT_EQ(Mat_VarWrite(mat, v, MAT_COMPRESSION_NONE), 0);
      Mat_VarFree(v);
    }
  }
  if (o.skip != "sampling_rate") put(mat, "sampling_rate", {t.rate_hz}, 1, 1);
  Mat_Close(mat);
}

// The same trial as a BROAD CSV, every number to 17 digits so it reads back to the same double.
void write_csv(const std::string& path, const Trial& t) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs(
      "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,ref_qw,ref_qx,ref_qy,ref_qz,"
      "movement,ref_px,ref_py,ref_pz\n",
      f);
  for (size_t k = 0; k < t.n; ++k) {
    std::fprintf(f, "%.17g", static_cast<double>(k) / t.rate_hz);
    for (double v : t.gyr[k]) std::fprintf(f, ",%.17g", v);
    for (double v : t.acc[k]) std::fprintf(f, ",%.17g", v);
    for (double v : t.mag[k]) std::fprintf(f, ",%.17g", v);
    for (double v : t.quat[k]) std::fprintf(f, ",%.17g", v);
    std::fprintf(f, ",%d", t.movement[k]);
    for (double v : t.pos[k]) std::fprintf(f, ",%.17g", v);
    std::fputc('\n', f);
  }
  std::fclose(f);
}

void expect_same_rows(const ImuLog& a, const ImuLog& b) {
  ASSERT_EQ(a.rows.size(), b.rows.size());
  EXPECT_EQ(a.has_reference, b.has_reference);
  EXPECT_EQ(a.has_position, b.has_position);
  for (size_t k = 0; k < a.rows.size(); ++k) {
    const ImuLogSample& x = a.rows[k];
    const ImuLogSample& y = b.rows[k];
    SCOPED_TRACE("row " + std::to_string(k));
    EXPECT_EQ(x.t_s, y.t_s);
    EXPECT_EQ(x.omega_S, y.omega_S);
    EXPECT_EQ(x.f_S, y.f_S);
    EXPECT_EQ(x.has_mag, y.has_mag);
    EXPECT_EQ(x.m_S, y.m_S);
    EXPECT_EQ(x.has_reference, y.has_reference);
    EXPECT_EQ(x.q_ref_WS.coeffs(), y.q_ref_WS.coeffs());
    EXPECT_EQ(x.has_position, y.has_position);
    EXPECT_EQ(x.p_ref_W, y.p_ref_W);
    EXPECT_EQ(x.scored, y.scored);
  }
}

class BroadMat : public ::testing::TestWithParam<mat_ft> {
 protected:
  std::string path(const std::string& stem) const {
    return ::testing::TempDir() + "/" + stem +
           (GetParam() == MAT_FT_MAT73 ? "_v73.mat" : "_v5.mat");
  }
};

// GIVEN a trial written as a MAT file and as a BROAD CSV, WHEN both are read, THEN the rows are
// identical, field for field, and the MAT file's own sampling rate is kept.
TEST_P(BroadMat, GivenTrialAsMatAndCsvWhenReadThenIdenticalRows) {
  const Trial t = make_trial(60);
  const std::string mat = path("trial");
  const std::string csv = ::testing::TempDir() + "/trial_for_mat.csv";
  write_mat(mat, GetParam(), t);
  write_csv(csv, t);
  const ImuLog from_mat = read_broad_mat(mat);
  const ImuLog from_csv = read_imu_log(csv, broad_format());
  expect_same_rows(from_mat, from_csv);
  EXPECT_EQ(from_mat.rate_hz, t.rate_hz);
  EXPECT_TRUE(from_mat.has_position);
  EXPECT_TRUE(from_mat.has_reference);
  EXPECT_FALSE(from_mat.rows[5].has_reference);  // nan quaternion: lost markers
  EXPECT_FALSE(from_mat.rows[5].has_position);
  EXPECT_FALSE(from_mat.rows[2].scored);
  EXPECT_TRUE(from_mat.rows[3].scored);
  EXPECT_EQ(from_mat.rows[59].line, 60);
  // read_trial picks the reader by extension.
  expect_same_rows(read_trial(mat), from_mat);
  // And the scores of the two agree to the bit.
  const LogScore a = score_log(from_mat, LogFusionParams{});
  const LogScore b = score_log(from_csv, LogFusionParams{});
  EXPECT_EQ(a.scored, b.scored);
  EXPECT_EQ(a.before.total_deg, b.before.total_deg);
  EXPECT_EQ(a.after.total_deg, b.after.total_deg);
}

// GIVEN movement stored as double rather than logical, WHEN read, THEN the same scored flags.
TEST_P(BroadMat, GivenMovementAsDoubleWhenReadThenSameFlags) {
  const Trial t = make_trial(20);
  WriteOptions o;
  o.movement_double = true;
  write_mat(path("movement_double"), GetParam(), t, o);
  const ImuLog log = read_broad_mat(path("movement_double"));
  for (size_t k = 0; k < t.n; ++k) EXPECT_EQ(log.rows[k].scored, t.movement[k] != 0) << k;
}

// GIVEN a MAT file without opt_pos (or sampling_rate), WHEN read, THEN the error names the file
// and the field.
TEST_P(BroadMat, GivenMissingFieldWhenReadThenErrorNamesFileAndField) {
  for (const char* field : {"opt_pos", "sampling_rate", "imu_mag", "movement"}) {
    WriteOptions o;
    o.skip = field;
    const std::string p = path(std::string("no_") + field);
    write_mat(p, GetParam(), make_trial(10), o);
    const std::string e = error_of([&] { read_broad_mat(p); });
    EXPECT_NE(e.find(p + ": field '" + field + "': missing"), std::string::npos) << e;
  }
}

// GIVEN imu_acc with two columns, WHEN read, THEN the error names imu_acc and its shape.
TEST_P(BroadMat, GivenWrongShapeWhenReadThenErrorNamesFieldAndShape) {
  WriteOptions o;
  o.acc_cols = 2;
  write_mat(path("acc_2col"), GetParam(), make_trial(10), o);
  const std::string e = error_of([&] { read_broad_mat(path("acc_2col")); });
  EXPECT_NE(e.find(path("acc_2col") + ": field 'imu_acc': expected 3 columns"), std::string::npos)
      << e;
  EXPECT_NE(e.find("10 x 2"), std::string::npos) << e;
}

// GIVEN imu_mag or movement one row short, WHEN read, THEN the error names it and both lengths.
TEST_P(BroadMat, GivenMismatchedLengthsWhenReadThenErrorNamesField) {
  WriteOptions o;
  o.rows["imu_mag"] = 9;
  write_mat(path("mag_short"), GetParam(), make_trial(10), o);
  std::string e = error_of([&] { read_broad_mat(path("mag_short")); });
  EXPECT_NE(e.find("field 'imu_mag': 9 rows, but imu_gyr has 10"), std::string::npos) << e;

  WriteOptions m;
  m.rows["movement"] = 9;
  write_mat(path("movement_short"), GetParam(), make_trial(10), m);
  e = error_of([&] { read_broad_mat(path("movement_short")); });
  EXPECT_NE(e.find("field 'movement': expected N x 1 with N = 10"), std::string::npos) << e;
}

INSTANTIATE_TEST_SUITE_P(Versions, BroadMat, ::testing::Values(MAT_FT_MAT5, MAT_FT_MAT73),
                         [](const auto& info) {
                           return std::string(info.param == MAT_FT_MAT73 ? "v73" : "v5");
                         });

// GIVEN a CSV renamed .mat (and an empty file), WHEN read as a MAT file, THEN the error names the
// file and says it is not a MAT file.
TEST(BroadMatFile, GivenNotAMatFileWhenReadThenErrorNamesFile) {
  const std::string p = ::testing::TempDir() + "/not_really.mat";
  std::ofstream(p) << "t_s,gyr_x,gyr_y,gyr_z\n0,0,0,0\n";
  std::string e = error_of([&] { read_broad_mat(p); });
  EXPECT_NE(e.find(p + ": not a MAT file"), std::string::npos) << e;
  const std::string empty = ::testing::TempDir() + "/empty.mat";
  std::ofstream{empty};
  e = error_of([&] { read_broad_mat(empty); });
  EXPECT_NE(e.find(empty + ": not a MAT file"), std::string::npos) << e;
}

}  // namespace
}  // namespace armtwin::experiments
