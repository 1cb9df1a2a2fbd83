#include "experiments/runner/runner.hpp"
#include "sim/sensors/identify.hpp"
#include "sim/sensors/param_file.hpp"
#include "tests/experiments/runner/runner_test_util.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>

namespace armtwin::experiments {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// The error terms of the ICM-20602 that its gyro and its accelerometer both have, each off.
const std::string kSharedChipTermsOff =
    "white_noise = false\nbias = false\nturn_on_bias = false\nbias_instability = false\n"
    "random_walk = false\nscale_factor = false\nmisalignment = false\ntemperature = false\n";

// Chips with every error term off except what no chip can avoid: the DLPF, quantization and
// saturation. Whatever error remains is the firmware's and the quantization's.
const std::string kIdealChips = "\n[sensors.icm20602.gyro.enable]\n" + kSharedChipTermsOff +
                                "g_sensitivity = false\n[sensors.icm20602.accel.enable]\n" +
                                kSharedChipTermsOff + R"([sensors.ak8975.enable]
noise = false
hard_iron = false
soft_iron = false
dipoles = false
)";

Scenario static_scenario(const std::string& extra, double seconds) {
  return testing::resting_arm("static_test", 3, seconds, extra);
}

TEST(Runner, GivenIdealChipsAtRestWhenRunThenErrorsAtTheQuantizationFloor) {
  const Scenario sc = static_scenario(kIdealChips, 4.0);
  const RunResult r = run_scenario(sc, load_run_config(sc), RunOutputs{});
  // Boot 0.11 s + 1 s calibration; both nodes run the rest of the 4 s.
  EXPECT_GT(r.scored_samples, 2500);
  EXPECT_LT(r.scored_samples, 2900);
  for (int n = 0; n < 2; ++n) {
    for (int m = 0; m < 2; ++m) {
      const NodeScore& s = r.node[n][m];
      // One accelerometer LSB at +-8 g is 1/4096 g: 0.014 deg of tilt.
      EXPECT_LT(s.inclination.max_abs() * kRadToDeg, 0.05) << n << m;
      // One AK8975 LSB (0.3 uT) of the 34 uT horizontal field turns the heading by 0.5 deg.
      EXPECT_LT(s.heading.max_abs() * kRadToDeg, 0.5) << n << m;
    }
  }
  EXPECT_EQ(r.host_frames_lost, 0u);
  EXPECT_GT(r.host_frames, 1000u);
}

TEST(Runner, GivenDefaultChipsWhenRunTwiceThenSameMetricsAndOtherSeedDiffers) {
  const Scenario a = static_scenario("", 2.0);
  const RunConfig rc = load_run_config(a);
  nlohmann::json j1 = run_scenario(a, rc, RunOutputs{}).to_json();
  nlohmann::json j2 = run_scenario(a, rc, RunOutputs{}).to_json();
  j1.erase("wall_s");
  j2.erase("wall_s");
  EXPECT_EQ(j1.dump(), j2.dump());
  RunConfig other = rc;
  other.system.seed = rc.system.seed + 1;
  nlohmann::json j3 = run_scenario(a, other, RunOutputs{}).to_json();
  j3.erase("wall_s");
  EXPECT_NE(j1.dump(), j3.dump());
}

TEST(Runner, GivenATruthThatTurnsNonFiniteWhenRunThenTheRunFailsNamingTheTime) {
  // GIVEN the 4 s rest's own truth, with every sample from t = 3 s on made NaN (as diverged
  // physics would give)
  const Scenario sc = static_scenario("", 4.0);
  RecordedTruth truth = record_truth(sc.truth);
  for (auto& smp : truth.samples)
    if (smp.t_ns >= 3'000'000'000)
      for (auto& n : smp.node) n.q_WS.coeffs().setConstant(std::nan(""));
  // WHEN it runs on that truth
  const RunResult r = run_scenario(sc, load_run_config(sc), RunOutputs{}, &truth);
  // THEN the run is a failure whose reason names the first non-finite time
  ASSERT_TRUE(r.faults.failed());
  EXPECT_NE(r.faults.failures.front().find("non-finite at t = 3.000 s"), std::string::npos)
      << r.faults.failures.front();
  // and the same run on the intact truth is not
  const RecordedTruth intact = record_truth(sc.truth);
  EXPECT_FALSE(run_scenario(sc, load_run_config(sc), RunOutputs{}, &intact).faults.failed());
}

TEST(Runner, GivenRigSwingWhenRunThenEveryMoveFoundWithItsCommandedAngles) {
  const std::string text =
      std::string("[scenario]\nname = \"rig_test\"\n[truth]\nscene = \"rig\"\n") +
      testing::kRigSwingsAboutY;
  const Scenario sc = parse_scenario(text, "rig_test.toml");
  const RunResult r = run_scenario(sc, load_run_config(sc), RunOutputs{});
  EXPECT_EQ(r.rig_axis, 1);
  ASSERT_EQ(r.rig_moves.size(), 4u);  // up, down, up, down
  const double micro = 1.8 / 16 / kRadToDeg;
  for (size_t i = 0; i < r.rig_moves.size(); ++i) {
    const auto& mv = r.rig_moves[i];
    const double top = 267 * micro;  // 30 deg rounded to whole microsteps
    EXPECT_NEAR(mv.from_rad, i % 2 ? top : 0.0, 1e-12) << i;
    EXPECT_NEAR(mv.to_rad, i % 2 ? 0.0 : top, 1e-12) << i;
    EXPECT_GT(mv.t_end_s, mv.t_start_s + 0.8);  // a move lasts 0.8675 s
    EXPECT_LT(mv.truth_overshoot_rad, 2 * micro);
    for (int n = 0; n < 2; ++n)
      for (int m = 0; m < 2; ++m) EXPECT_LT(mv.est[n][m].overshoot_rad * kRadToDeg, 3.0);
  }
}

TEST(RunConfig, GivenFusionAndScoringTablesWhenLoadedThenApplied) {
  const Scenario sc = static_scenario(
      "[fusion]\nkp = 0.5\nki = 0.02\ndeclination = \"2 deg\"\nekf_r0 = [1e-3, 2e-3, 3e-3]\n"
      "[scoring]\nwindow = [\"1 s\", \"3 s\"]\n",
      4.0);
  const RunConfig rc = load_run_config(sc);
  for (const auto& node : rc.system.node) {
    EXPECT_FLOAT_EQ(node.firmware.fusion.mahony.kp, 0.5f);
    EXPECT_FLOAT_EQ(node.firmware.fusion.mahony.ki, 0.02f);
    EXPECT_FLOAT_EQ(node.firmware.fusion.mahony.declination_rad, static_cast<float>(2 / kRadToDeg));
    EXPECT_FLOAT_EQ(node.firmware.fusion.ekf.r0_rad2.y(), 2e-3f);
  }
  EXPECT_DOUBLE_EQ(rc.window.t_begin_s, 1.0);
  EXPECT_DOUBLE_EQ(rc.window.t_end_s, 3.0);
}

TEST(RunConfig, GivenNoFusionTableThenDeclinationFollowsTheField) {
  const RunConfig rc = load_run_config(static_scenario("", 2.0));
  // Jingzhou: 2.58 uT west of 33.95 uT north = -4.35 deg.
  EXPECT_NEAR(rc.system.node[0].firmware.fusion.mahony.declination_rad * kRadToDeg, -4.346, 1e-3);
}

TEST(RunConfig, GivenUnknownSensorKeyWhenLoadedThenErrorNamesItsLine) {
  const Scenario sc = static_scenario("[sensors.ak8975]\nnoize = \"0.3 uT\"\n", 1.0);
  try {
    load_run_config(sc);
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_EQ(e.line(), 10) << e.what();
    EXPECT_NE(std::string(e.what()).find("noize"), std::string::npos) << e.what();
  }
}

// GIVEN a sensor file identified from a log (as `armtwin realism` writes it) WHEN a scenario's
// [sensors] names it, with one key overridden in [sensors.ak8975], THEN both nodes' chips carry
// its figures and the override, and a missing file is an error naming the key.
TEST(RunConfig, GivenIdentifiedSensorFileWhenNamedThenBothNodesUseIt) {
  sim::sensors::SensorIdentification id;
  id.gyro.noise_density = Eigen::Vector3d::Constant(1.5e-4);
  id.gyro.bias = Eigen::Vector3d(0.003, -0.002, 0.001);
  id.accel.noise_density = Eigen::Vector3d::Constant(3e-3);
  id.mag_noise_uT = 0.7;
  id.field_W_uT = Eigen::Vector3d(0.0, 15.0, -40.0);
  id.field_norm_uT = id.field_W_uT.norm();
  id.rate_hz = 285.714;
  const std::string file = ::testing::TempDir() + "identified_sensor.toml";
  sim::sensors::write_sensor_params(id, file);
  const Scenario sc =
      static_scenario("[sensors]\nfile = \"" + file +
                          "\"\n[sensors.ak8975]\nhard_iron = [\"1 uT\", \"0 uT\", \"0 uT\"]\n",
                      2.0);
  const RunConfig rc = load_run_config(sc);
  for (const auto& node : rc.system.node) {
    EXPECT_NEAR(node.imu.gyro.noise_density, 1.5e-4, 1e-12);
    EXPECT_NEAR(node.imu.gyro.bias.x(), 0.003, 1e-12);
    EXPECT_NEAR(node.mag.noise_sigma_uT, 0.7, 1e-9);
    EXPECT_NEAR(node.mag.hard_iron_S_uT.x(), 1.0, 1e-12);
  }
  try {
    load_run_config(static_scenario("[sensors]\nfile = \"no_such_sensor.toml\"\n", 1.0));
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("sensors.file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no_such_sensor.toml"), std::string::npos) << e.what();
  }
}

// GIVEN Kalibr's imu.yaml WHEN a scenario's [sensors] file names it, with one figure overridden in
// [sensors.icm20602.gyro], THEN both nodes' ICM-20602 carry its figures (Kalibr's units are the
// model's) and the override, the AK8975 keeps the datasheet's, and an unknown key in the YAML is a
// ParamError naming the YAML file, its line and the key.
TEST(RunConfig, GivenKalibrImuYamlWhenNamedAsSensorsFileThenBothNodesUseIt) {
  const std::string file = ::testing::TempDir() + "kalibr_imu.yaml";
  std::ofstream(file) << "accelerometer_noise_density: 1.86e-03\n"
                         "accelerometer_random_walk: 4.33e-04\n"
                         "gyroscope_noise_density: 1.87e-04\n"
                         "gyroscope_random_walk: 2.66e-05\n"
                         "rostopic: /imu0\nupdate_rate: 500.0\n";
  const Scenario sc =
      static_scenario("[sensors]\nfile = \"" + file +
                          "\"\n[sensors.icm20602.gyro]\nrandom_walk = \"1e-6 rad/s^2/sqrtHz\"\n",
                      2.0);
  const RunConfig rc = load_run_config(sc);
  for (const auto& node : rc.system.node) {
    EXPECT_EQ(node.imu.gyro.noise_density, 1.87e-4);
    EXPECT_EQ(node.imu.gyro.random_walk, 1e-6);
    EXPECT_EQ(node.imu.accel.noise_density, 1.86e-3);
    EXPECT_EQ(node.imu.accel.random_walk, 4.33e-4);
    EXPECT_EQ(node.mag.noise_sigma_uT, sim::sensors::Ak8975Params{}.noise_sigma_uT);
  }
  std::ofstream(file) << "accelerometer_noise_density: 1.86e-03\naccelerometer_bias: 0.1\n";
  try {
    load_run_config(sc);
    FAIL() << "no error";
  } catch (const sim::sensors::ParamError& e) {
    EXPECT_EQ(e.file(), file);
    EXPECT_EQ(e.line(), 2) << e.what();
    EXPECT_EQ(e.key(), "accelerometer_bias") << e.what();
  }
}

}  // namespace
}  // namespace armtwin::experiments

namespace armtwin::experiments {
namespace {

// GIVEN the default chips (accelerometer turn-on offsets of 25 mg, 1 sigma) on the level arm,
// WHEN the nodes calibrate level at power-up, THEN the tilt error is the scale, misalignment and
// noise floor, not the offset's atan(25 mg / 1 g) = 1.4 deg; without it the offset shows.
TEST(Runner, GivenAccelOffsetsWhenLevelCalibratedThenTiltErrorWithinHalfDegree) {
  const Scenario off = static_scenario("", 3.0);
  const Scenario on = static_scenario("[fusion]\nlevel_calibration = true\n", 3.0);
  const RunResult r_off = run_scenario(off, load_run_config(off), RunOutputs{});
  const RunResult r_on = run_scenario(on, load_run_config(on), RunOutputs{});
  double worst_off = 0;
  for (int n = 0; n < 2; ++n) {
    for (int m = 0; m < 2; ++m) {
      EXPECT_LT(r_on.node[n][m].inclination.max_abs() * kRadToDeg, 0.5) << n << m;
      worst_off = std::max(worst_off, r_off.node[n][m].inclination.max_abs() * kRadToDeg);
    }
  }
  EXPECT_GT(worst_off, 1.0);  // seed 3's offsets tilt at least one node by over a degree
}

}  // namespace
}  // namespace armtwin::experiments
