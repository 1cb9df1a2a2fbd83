// The scenario's [fusion] algorithm and the other filters' keys: read into both nodes' firmware
// parameters, bad values rejected naming file, line and key, a run scored with the chosen filter,
// and the tuner's sensor stream refusing a filter it cannot replay.
#include "experiments/runner/run_config.hpp"
#include "experiments/runner/runner.hpp"
#include "experiments/tuning/sensor_stream.hpp"
#include "tests/experiments/runner/runner_test_util.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

namespace armtwin::experiments {
namespace {

using firmware::node::FusionAlgorithm;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// A resting arm; `fusion` is the body of its [fusion] table, whose first key is on line 10.
Scenario scenario_with_fusion(const std::string& fusion, double seconds = 2.0) {
  return testing::resting_arm("algo_test", 5, seconds, "[fusion]\n" + fusion);
}

// Loads the config and returns the error it throws (fails the test if none).
ScenarioError config_error(const std::string& fusion) {
  return ::armtwin::test::config_error_of(
      [&] { (void)load_run_config(scenario_with_fusion(fusion)); }, fusion);
}

// GIVEN a [fusion] table choosing VQF with its time constants and switches, Madgwick's gains, the
//       magnetometer off and a declination
// WHEN the run configuration is loaded
// THEN both nodes run VQF with those values (converted from their units), and the declination and
//      the magnetometer switch hold for every filter
TEST(RunConfigAlgorithm, GivenVqfKeysWhenLoadedThenBothNodesRunVqfWithThem) {
  const RunConfig rc = load_run_config(scenario_with_fusion(
      "algorithm = \"vqf\"\nvqf_tau_acc = \"2500 ms\"\nvqf_tau_mag = \"0.1 min\"\n"
      "vqf_motion_bias_estimation = false\nvqf_rest_bias_estimation = false\n"
      "vqf_mag_disturbance_rejection = false\nmadgwick_beta = \"5.7295779513 deg/s\"\n"
      "madgwick_zeta = 0.002\nuse_magnetometer = false\ndeclination = \"3 deg\"\n"));
  for (const auto& node : rc.system.node) {
    const auto& fw = node.firmware;
    EXPECT_EQ(fw.algorithm, FusionAlgorithm::kVqf);
    EXPECT_FLOAT_EQ(fw.vqf.tau_acc_s, 2.5f);
    EXPECT_FLOAT_EQ(fw.vqf.tau_mag_s, 6.0f);
    EXPECT_FALSE(fw.vqf.motion_bias_est);
    EXPECT_FALSE(fw.vqf.rest_bias_est);
    EXPECT_FALSE(fw.vqf.mag_dist_rejection);
    EXPECT_NEAR(fw.madgwick.beta_rad_s, 0.1f, 1e-6f);
    EXPECT_FLOAT_EQ(fw.madgwick.zeta_rad_s2, 0.002f);
    const float decl = static_cast<float>(3.0 / kRadToDeg);
    EXPECT_FLOAT_EQ(fw.fusion.mahony.declination_rad, decl);
    EXPECT_FLOAT_EQ(fw.madgwick.declination_rad, decl);
    EXPECT_FLOAT_EQ(fw.vqf.declination_rad, decl);
    EXPECT_FALSE(fw.fusion.mahony.use_magnetometer);
    EXPECT_FALSE(fw.madgwick.use_magnetometer);
    EXPECT_FALSE(fw.vqf.use_magnetometer);
  }
}

// GIVEN no algorithm key and no declination
// WHEN loaded
// THEN the nodes run the Mahony-EKF, and every filter has the field's declination
TEST(RunConfigAlgorithm, GivenNoAlgorithmKeyWhenLoadedThenTheMahonyEkfWithTheFieldsDeclination) {
  const RunConfig rc = load_run_config(scenario_with_fusion("kp = 0.5\n"));
  const auto& fw = rc.system.node[1].firmware;
  EXPECT_EQ(fw.algorithm, FusionAlgorithm::kMahonyEkf);
  // Jingzhou's field: 2.58 uT west of 33.95 uT north.
  const double decl_deg = std::atan2(-2.58, 33.95) * kRadToDeg;
  EXPECT_NEAR(fw.madgwick.declination_rad * kRadToDeg, decl_deg, 1e-3);
  EXPECT_NEAR(fw.vqf.declination_rad * kRadToDeg, decl_deg, 1e-3);
}

// GIVEN an unknown algorithm name, bad numbers (negative, zero, NaN, infinite) and a misspelt key
// WHEN loaded
// THEN each is an error naming the file, the line of the key and the key
TEST(RunConfigAlgorithm, GivenBadAlgorithmValuesWhenLoadedThenErrorsNameFileLineAndKey) {
  struct Case {
    std::string fusion, key;
    int line;
  };
  const Case cases[] = {
      {"algorithm = \"kalman\"\n", "fusion.algorithm", 10},
      {"kp = 1.0\nalgorithm = \"VQF\"\n", "fusion.algorithm", 11},
      {"vqf_tau_acc = \"-1 s\"\n", "fusion.vqf_tau_acc", 10},
      {"vqf_tau_mag = \"0 s\"\n", "fusion.vqf_tau_mag", 10},
      {"vqf_tau_acc = \"2 deg\"\n", "fusion.vqf_tau_acc", 10},
      {"madgwick_beta = \"-0.1 rad/s\"\n", "fusion.madgwick_beta", 10},
      {"madgwick_zeta = nan\n", "fusion.madgwick_zeta", 10},
      {"madgwick_zeta = inf\n", "fusion.madgwick_zeta", 10},
      {"vqf_rest_bias_estimation = 1\n", "fusion.vqf_rest_bias_estimation", 10},
      {"vqf_tau_accel = \"3 s\"\n", "fusion.vqf_tau_accel", 10},
  };
  for (const Case& c : cases) {
    const ScenarioError e = config_error(c.fusion);
    const std::string what = e.what();
    EXPECT_NE(what.find("algo_test.toml"), std::string::npos) << what;
    EXPECT_EQ(e.line(), c.line) << what;
    EXPECT_NE(what.find(c.key), std::string::npos) << what;
  }
}

// GIVEN a resting arm whose nodes run VQF, and the same arm on the Mahony-EKF
// WHEN both are run and scored
// THEN the VQF run scores the same samples, its before and after are the same estimate, its
//      inclination error is the Mahony-EKF's within 0.5 deg (at rest both see the same
//      accelerometer), it records its algorithm, and its scores are not the Mahony-EKF's
TEST(RunnerAlgorithm, GivenAVqfScenarioWhenRunThenItIsScoredWithVqfsEstimate) {
  const Scenario vqf_sc = scenario_with_fusion("algorithm = \"vqf\"\n", 4.0);
  const Scenario ekf_sc = scenario_with_fusion("algorithm = \"mahony_ekf\"\n", 4.0);
  const RunResult vqf = run_scenario(vqf_sc, load_run_config(vqf_sc), RunOutputs{});
  const RunResult ekf = run_scenario(ekf_sc, load_run_config(ekf_sc), RunOutputs{});
  EXPECT_EQ(vqf.algorithm, "vqf");
  EXPECT_EQ(ekf.algorithm, "mahony_ekf");
  EXPECT_EQ(vqf.to_json()["algorithm"], "vqf");
  EXPECT_GT(vqf.scored_samples, 2500);
  EXPECT_EQ(vqf.scored_samples, ekf.scored_samples);
  for (int n = 0; n < 2; ++n) {
    const NodeScore& b = vqf.node[n][kBefore];
    const NodeScore& a = vqf.node[n][kAfter];
    // "after" comes from the Euler angles, "before" from the quaternion: one rotation.
    EXPECT_NEAR(a.total.rms(), b.total.rms(), 1e-5) << n;
    EXPECT_NEAR(a.inclination.rms(), b.inclination.rms(), 1e-5) << n;
    EXPECT_EQ(a.total.count(), b.total.count());
    // At rest both filters' tilt comes from the same accelerometer (offsets included).
    EXPECT_NEAR(a.inclination.rms(), ekf.node[n][kAfter].inclination.rms(), 0.5 / kRadToDeg) << n;
    EXPECT_NE(a.total.rms(), ekf.node[n][kAfter].total.rms()) << n;
  }
}

// GIVEN a scenario whose nodes run Madgwick
// WHEN the tuner's sensor stream is recorded from it
// THEN it is refused with an error naming the scenario, the file, the line and the key
TEST(SensorStreamAlgorithm, GivenAnotherAlgorithmWhenRecordedThenRefusedNamingScenarioAndKey) {
  const Scenario sc = scenario_with_fusion("kp = 1.0\nalgorithm = \"madgwick\"\n");
  try {
    (void)record_stream(sc, load_run_config(sc));
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.line(), 11) << what;
    EXPECT_EQ(e.key(), "fusion.algorithm") << what;
    EXPECT_NE(what.find("algo_test.toml"), std::string::npos) << what;
    EXPECT_NE(what.find("'algo_test'"), std::string::npos) << what;
    EXPECT_NE(what.find("madgwick"), std::string::npos) << what;
  }
  const Scenario ok = scenario_with_fusion("algorithm = \"mahony_ekf\"\n");
  EXPECT_GT(record_stream(ok, load_run_config(ok)).ticks(), 0u);
}

}  // namespace
}  // namespace armtwin::experiments
