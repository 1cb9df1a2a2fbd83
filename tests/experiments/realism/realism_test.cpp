// Tests of experiments/realism/realism: the table on a shipped trial, and bad trials refused with
// the file and the field named.
#include "experiments/realism/realism.hpp"

#include "experiments/recordings/log_run.hpp"
#include "sim/sensors/identify.hpp"
#include "sim/sensors/kalibr_yaml.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

namespace armtwin::experiments::realism {
namespace {
namespace fs = std::filesystem;

std::string broad(const char* file) {
  return std::string(ARMTWIN_BINARY_DIR) + "/data/broad/" + file;
}

fs::path scratch_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("armtwin_realism_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// GIVEN a directory holding the slow-rotation trial WHEN the realism table is made with two
// seeds THEN each filter has a real and a synthetic score, the real ones equal `armtwin log`'s
// (the same filter on the same file), and the ratio is synthetic over real.
TEST(Realism, GivenSlowRotationTrialWhenTabledThenRealScoresMatchLogAndRatiosFollow) {
  const fs::path dir = scratch_dir("table");
  fs::create_symlink(broad("02_undisturbed_slow_rotation_B.csv"),
                     dir / "02_undisturbed_slow_rotation_B.csv");
  RealismOptions o;
  o.dir = dir.string();
  o.seeds = 2;
  o.jobs = 1;
  o.tuned_file = "tests/firmware/tools/tuned_fusion.toml";
  o.out_dir = (dir / "out").string();
  o.plots = false;
  const auto trials = run_realism(o);
  ASSERT_EQ(trials.size(), 1u);
  const TrialRealism& t = trials[0];
  EXPECT_EQ(t.category, Category::kUndisturbed);
  ASSERT_EQ(t.filters.size(), 4u);  // benchmark Mahony, firmware defaults, tuned, VQF
  const LogScore bench = run_log(broad("02_undisturbed_slow_rotation_B.csv"), broad_format(),
                                 broad_benchmark_mahony());
  const LogScore defaults =
      run_log(broad("02_undisturbed_slow_rotation_B.csv"), broad_format(), LogFusionParams{});
  EXPECT_DOUBLE_EQ(t.filters[0].real.total_deg, bench.before.total_deg);
  EXPECT_DOUBLE_EQ(t.filters[1].real.total_deg, defaults.after.total_deg);
  for (const auto& f : t.filters) {
    EXPECT_GT(f.synthetic.mean.total_deg, 0.0) << f.key;
    EXPECT_GE(f.synthetic.stddev.total_deg, 0.0) << f.key;
    EXPECT_DOUBLE_EQ(f.ratio_total, f.synthetic.mean.total_deg / f.real.total_deg) << f.key;
  }
  EXPECT_TRUE(fs::exists(dir / "out" / "realism.json"));
  EXPECT_TRUE(fs::exists(dir / "out" / "index.html"));
  EXPECT_TRUE(fs::exists(dir / "out" / "02_undisturbed_slow_rotation_B" / "sensor.toml"));
  // Kalibr's imu.yaml beside it: the same four figures, at the log's rate (which the ICM-20602
  // cannot output, so it is dropped before armtwin reads the figures back).
  {
    const fs::path trial = dir / "out" / "02_undisturbed_slow_rotation_B";
    std::ifstream in(trial / "imu.yaml");
    std::string yaml, line, rate;
    while (std::getline(in, line))
      (line.rfind("update_rate:", 0) == 0 ? rate : yaml) += line + "\n";
    EXPECT_EQ(rate.rfind("update_rate: 28", 0), 0u) << rate;  // BROAD logs at about 286 Hz
    const auto from_yaml = sim::sensors::parse_kalibr_imu_yaml(yaml, "imu.yaml");
    const auto from_toml = sim::sensors::load_sensor_file((trial / "sensor.toml").string()).imu;
    EXPECT_EQ(from_yaml.gyro.noise_density, from_toml.gyro.noise_density);
    EXPECT_EQ(from_yaml.gyro.random_walk, from_toml.gyro.random_walk);
    EXPECT_EQ(from_yaml.accel.noise_density, from_toml.accel.noise_density);
    EXPECT_EQ(from_yaml.accel.random_walk, from_toml.accel.random_walk);
  }
  const nlohmann::json j = to_json(trials);
  const auto& jf = j["trials"]["02_undisturbed_slow_rotation_B"]["filters"]["benchmark_mahony"];
  EXPECT_DOUBLE_EQ(jf["ratio"].get<double>(), t.filters[0].ratio_total);
  EXPECT_DOUBLE_EQ(jf["real"]["total_rms_deg"].get<double>(), t.filters[0].real.total_deg);
}

// A BROAD-format CSV from rows the caller writes, "t,q,p" per row.
void write_trial(const fs::path& path, const std::vector<std::string>& rows, bool positions) {
  std::ofstream f(path);
  f << "t_s,gyr_x,gyr_y,gyr_z,acc_x,acc_y,acc_z,mag_x,mag_y,mag_z,ref_qw,ref_qx,ref_qy,ref_qz,"
       "movement"
    << (positions ? ",ref_px,ref_py,ref_pz" : "") << "\n";
  for (const auto& r : rows) f << r << "\n";
}

std::string row(double t, const char* q, const char* p) {
  char b[256];
  std::snprintf(b, sizeof b, "%.6f,0,0,0,0,0,9.81,20,0,-40,%s,1%s%s", t, q, *p ? "," : "", p);
  return b;
}

void expect_error(const fs::path& dir, const std::vector<std::string>& words) {
  RealismOptions o;
  o.dir = dir.string();
  o.seeds = 1;
  o.plots = false;
  try {
    (void)run_realism(o);
    FAIL() << "accepted " << dir;
  } catch (const std::exception& e) {
    for (const auto& w : words)
      EXPECT_NE(std::string(e.what()).find(w), std::string::npos) << e.what() << " lacks " << w;
  }
}

// GIVEN trials that cannot give a truth WHEN tabled THEN each is refused naming the file and the
// field: no position columns, an all-nan reference, and a reference that jumps 5 m in one row.
TEST(Realism, GivenTrialWithoutPositionsWhenTabledThenErrorNamesFileAndColumns) {
  const fs::path dir = scratch_dir("nopos");
  std::vector<std::string> rows;
  for (int i = 0; i < 3000; ++i) rows.push_back(row(i * 0.0035, "1,0,0,0", ""));
  write_trial(dir / "a.csv", rows, false);
  expect_error(dir, {"a.csv", "ref_px"});
}

TEST(Realism, GivenAllNanReferenceWhenTabledThenErrorNamesFileAndReference) {
  const fs::path dir = scratch_dir("allnan");
  std::vector<std::string> rows;
  for (int i = 0; i < 3000; ++i) rows.push_back(row(i * 0.0035, "nan,nan,nan,nan", "nan,nan,nan"));
  write_trial(dir / "b.csv", rows, true);
  expect_error(dir, {"b.csv"});
}

TEST(Realism, GivenJumpingReferenceWhenTabledThenErrorNamesFileAndLine) {
  const fs::path dir = scratch_dir("jump");
  std::vector<std::string> rows;
  for (int i = 0; i < 3000; ++i)
    rows.push_back(row(i * 0.0035, "1,0,0,0", i < 1500 ? "0,0,1" : "5,0,1"));
  write_trial(dir / "c.csv", rows, true);
  expect_error(dir, {"c.csv", "1502"});  // the first row after the jump (header is line 1)
}

TEST(Realism, GivenEmptyDirectoryWhenTabledThenErrorNamesIt) {
  const fs::path dir = scratch_dir("empty");
  expect_error(dir, {dir.string()});
}

}  // namespace
}  // namespace armtwin::experiments::realism
