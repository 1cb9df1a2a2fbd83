// Tests of the [disturbances] table of a scenario file: every key read with its unit into
// sim::world::DisturbanceParams, and each bad value an error naming file, line and key.
#include "experiments/scenario/scenario.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace armtwin::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

using ::armtwin::test::config_error_of;

// Lines 1-9: a minimal scenario; the disturbances start on line 10. It lasts 10 s, so every
// start below lies within the run.
const char* kHead = R"([scenario]
name = "d"

[truth]
scene = "arm"

[motion]
kind = "rest"
duration = "10 s"
)";

Scenario parse(const std::string& disturbances) {
  return parse_scenario(std::string(kHead) + disturbances, "d.toml");
}

// GIVEN every key of every disturbance, each with a unit WHEN parsed THEN the params hold the SI
// values (A m^2, m, uT/m, m/s^2 with "g" = 9.80665, rad/s from deg/s, Hz, s) and the node lists.
TEST(ScenarioDisturbances, GivenEveryKeyWithUnitsWhenParsedThenParamsInSi) {
  const Scenario sc = parse(R"(
[[disturbances.dipole]]
position = ["0.3 m", "20 cm", "-5 mm"]
moment = ["0 A*m^2", "500 mA m^2", "1 A m^2"]
min_distance = "1 cm"
nodes = ["forearm"]

[[disturbances.dipole]]
position = ["0 m", "0 m", "1 m"]
moment = ["2 A·m²", "0 A m^2", "0 A m^2"]

[disturbances.attached_magnet]
position = ["2 cm", "0 cm", "0 cm"]
moment = ["0.01 A m^2", "0 A m^2", "0 A m^2"]
soft_iron_x = [1.1, 0.05, 0]
soft_iron_y = [0.05, 0.9, 0]
soft_iron_z = [0, 0, 1]
nodes = ["upper_arm"]

[disturbances.gradient]
origin = ["0.1 m", "0 m", "0 m"]
gradient_x = ["2 uT/m", "1 uT/m", "0 uT/m"]
gradient_y = ["1 uT/m", "-3 uT/m", "0.5 µT/m"]
gradient_z = ["0 uT/m", "500 nT/m", "0.01 uT/cm"]

[disturbances.tapping]
rate = "0.5 Hz"
timing = "regular"
peak_accel = "3 g"
peak_rate = "90 deg/s"
duration = "15 ms"
amplitude_spread = "30 %"
accel_axis = [0, 0, 1]
rate_axis = [1, 0, 0]
start = "2 s"
stop = "1 min"

[disturbances.vibration]
frequency = "45 Hz"
accel_amplitude = "0.4 m/s^2"
rate_amplitude = "2 deg/s"
harmonics = ["0.5", "20 %"]
accel_axis = [0, 1, 0]
rate_axis = [0, 0, 1]
random_phase = false
start = "1.5 s"
)");
  const auto& d = sc.disturbances;
  ASSERT_EQ(d.dipoles.size(), 2u);
  EXPECT_NEAR((d.dipoles[0].p_W - Eigen::Vector3d(0.3, 0.2, -0.005)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((d.dipoles[0].moment_W - Eigen::Vector3d(0, 0.5, 1)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(d.dipoles[0].min_distance_m, 0.01);
  EXPECT_FALSE(d.dipoles[0].nodes[0]);
  EXPECT_TRUE(d.dipoles[0].nodes[1]);
  EXPECT_EQ(d.dipoles[1].moment_W, Eigen::Vector3d(2, 0, 0));
  EXPECT_TRUE(d.dipoles[1].nodes[0] && d.dipoles[1].nodes[1]);
  EXPECT_DOUBLE_EQ(d.dipoles[1].min_distance_m, 0.005);

  ASSERT_EQ(d.attached_magnets.size(), 1u);
  const auto& a = d.attached_magnets[0];
  EXPECT_NEAR((a.r_S - Eigen::Vector3d(0.02, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(a.moment_S.x(), 0.01);
  EXPECT_DOUBLE_EQ(a.soft_iron_S(0, 0), 1.1);
  EXPECT_DOUBLE_EQ(a.soft_iron_S(0, 1), 0.05);
  EXPECT_DOUBLE_EQ(a.soft_iron_S(1, 1), 0.9);
  EXPECT_DOUBLE_EQ(a.soft_iron_S(2, 2), 1.0);
  EXPECT_TRUE(a.nodes[0] && !a.nodes[1]);

  ASSERT_EQ(d.gradients.size(), 1u);
  Eigen::Matrix3d G;
  G << 2, 1, 0, 1, -3, 0.5, 0, 0.5, 1;
  EXPECT_NEAR((d.gradients[0].G_uT_per_m - G).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(d.gradients[0].p0_W.x(), 0.1);

  ASSERT_EQ(d.tapping.size(), 1u);
  const auto& t = d.tapping[0];
  EXPECT_DOUBLE_EQ(t.rate_hz, 0.5);
  EXPECT_TRUE(t.regular);
  EXPECT_DOUBLE_EQ(t.peak_accel_mps2, 3 * 9.80665);
  EXPECT_NEAR(t.peak_rate_rad_s, 90 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(t.duration_s, 0.015);
  EXPECT_DOUBLE_EQ(t.amplitude_spread, 0.3);
  EXPECT_EQ(t.accel_axis_S, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(t.rate_axis_S, Eigen::Vector3d(1, 0, 0));
  EXPECT_DOUBLE_EQ(t.start_s, 2.0);
  EXPECT_DOUBLE_EQ(t.stop_s, 60.0);

  ASSERT_EQ(d.vibration.size(), 1u);
  const auto& v = d.vibration[0];
  EXPECT_DOUBLE_EQ(v.frequency_hz, 45.0);
  EXPECT_DOUBLE_EQ(v.accel_amplitude_mps2, 0.4);
  EXPECT_NEAR(v.rate_amplitude_rad_s, 2 * kDeg, 1e-15);
  ASSERT_EQ(v.harmonics.size(), 2u);
  EXPECT_DOUBLE_EQ(v.harmonics[0], 0.5);
  EXPECT_DOUBLE_EQ(v.harmonics[1], 0.2);
  EXPECT_EQ(v.accel_axis_S, Eigen::Vector3d(0, 1, 0));
  EXPECT_FALSE(v.random_phase);
  EXPECT_DOUBLE_EQ(v.start_s, 1.5);
  EXPECT_TRUE(std::isinf(v.stop_s));
}

// GIVEN no [disturbances] table WHEN parsed THEN nothing disturbs the run; GIVEN tapping with no
// keys THEN the model's defaults (Poisson, random directions) apply.
TEST(ScenarioDisturbances, GivenNoTableOrEmptyTablesWhenParsedThenOffOrDefaults) {
  EXPECT_FALSE(parse("").disturbances.any());
  const Scenario sc = parse("[disturbances.tapping]\n");
  ASSERT_EQ(sc.disturbances.tapping.size(), 1u);
  const sim::world::Tapping defaults;
  EXPECT_EQ(sc.disturbances.tapping[0].rate_hz, defaults.rate_hz);
  EXPECT_FALSE(sc.disturbances.tapping[0].regular);
  EXPECT_EQ(sc.disturbances.tapping[0].accel_axis_S, Eigen::Vector3d::Zero());
}

struct BadCase {
  const char* text;  // starts on line 10
  int line;
  const char* key;
  const char* why;  // a part of the message
};

// GIVEN each kind of bad value WHEN parsed THEN the error names d.toml, the value's line and its
// dotted key, and says what is wrong.
TEST(ScenarioDisturbances, GivenBadValuesWhenParsedThenErrorsNameFileLineAndKey) {
  const BadCase cases[] = {
      {"[disturbances.tapping]\nrate = \"-1 Hz\"\n", 11, "disturbances.tapping.rate",
       "must be positive"},
      {"[disturbances.tapping]\nduration = \"-5 ms\"\n", 11, "disturbances.tapping.duration",
       "must be positive"},
      {"[disturbances.tapping]\namplitude_spread = \"150 %\"\n", 11,
       "disturbances.tapping.amplitude_spread", "must be in [0, 1]"},
      {"[disturbances.tapping]\npeak_accel = \"-1 g\"\n", 11, "disturbances.tapping.peak_accel",
       "must not be negative"},
      {"[disturbances.tapping]\npeak_accel = \"3 m/s\"\n", 11, "disturbances.tapping.peak_accel",
       "m/s^2, g"},
      {"[disturbances.tapping]\ntiming = \"often\"\n", 11, "disturbances.tapping.timing",
       "\"poisson\", \"regular\""},
      {"[disturbances.tapping]\nstart = \"3 s\"\nstop = \"2 s\"\n", 12, "disturbances.tapping.stop",
       "must not come before start"},
      {"[disturbances.tapping]\naccel_axis = [0, 0, 0]\n", 11, "disturbances.tapping.accel_axis",
       "zero vector"},
      {"[disturbances.vibration]\nfrequency = \"0 Hz\"\n", 11, "disturbances.vibration.frequency",
       "must be positive"},
      {"[disturbances.vibration]\nfrequency = \"nan Hz\"\n", 11, "disturbances.vibration.frequency",
       "expected a number"},
      {"[disturbances.vibration]\nharmonics = [\"-0.5\"]\n", 11, "disturbances.vibration.harmonics",
       "must not be negative"},
      {"[disturbances.vibration]\nrate_amplitude = \"-1 deg/s\"\n", 11,
       "disturbances.vibration.rate_amplitude", "must not be negative"},
      {"[[disturbances.dipole]]\nposition = [\"0 m\", \"0 m\", \"0 m\"]\nmoment = [\"1 A\", \"0 A "
       "m^2\", \"0 A m^2\"]\n",
       12, "disturbances.dipole[0].moment", "A m^2"},
      {"[[disturbances.dipole]]\nmoment = [\"1 A m^2\", \"0 A m^2\", \"0 A m^2\"]\n", 10,
       "disturbances.dipole[0]", "missing required key 'disturbances.dipole[0].position'"},
      {"[[disturbances.dipole]]\nposition = [\"0 m\", \"0 m\", \"0 m\"]\nmoment = [\"1 A m^2\", "
       "\"0 A m^2\", \"0 A m^2\"]\nnodes = [\"hand\"]\n",
       13, "disturbances.dipole[0].nodes", "not a node"},
      {"[disturbances.attached_magnet]\nposition = [\"0 m\", \"0 m\", \"0 m\"]\nmoment = [\"1 A "
       "m^2\", \"0 A m^2\", \"0 A m^2\"]\n",
       11, "disturbances.attached_magnet.position", "r = 0 is inside"},
      {"[disturbances.attached_magnet]\nposition = [\"2 cm\", \"0 m\", \"0 m\"]\nmoment = [\"1 A "
       "m^2\", \"0 A m^2\", \"0 A m^2\"]\nsoft_iron_x = [-1, 0, 0]\n",
       13, "disturbances.attached_magnet.soft_iron_x", "positive determinant"},
      {"[disturbances.gradient]\ngradient_x = [\"0 uT/m\", \"1 uT/m\", \"0 uT/m\"]\n", 11,
       "disturbances.gradient.gradient_x", "must be symmetric"},
      {"[disturbances.gradient]\ngradient_x = [\"1 uT/m\", \"0 uT/m\", \"0 uT/m\"]\n", 11,
       "disturbances.gradient.gradient_x", "must be traceless"},
      {"[disturbances.gradient]\ngradient_x = [\"1 uT\", \"0 uT/m\", \"0 uT/m\"]\n", 11,
       "disturbances.gradient.gradient_x", "uT/m"},
      {"[disturbances.wind]\nspeed = 3\n", 10, "disturbances.wind", "unknown key"},
      {"[disturbances.tapping]\nrat = \"1 Hz\"\n", 11, "disturbances.tapping.rat", "unknown key"},
  };
  for (const BadCase& c : cases) {
    const auto e = config_error_of([&] { parse(c.text); });
    EXPECT_EQ(e.file(), "d.toml") << c.text;
    EXPECT_EQ(e.line(), c.line) << c.text << "\n" << e.what();
    EXPECT_EQ(e.key(), c.key) << c.text << "\n" << e.what();
    EXPECT_NE(std::string(e.what()).find(c.why), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind("d.toml:" + std::to_string(c.line) + ":", 0), 0u)
        << e.what();
  }
}

}  // namespace
}  // namespace armtwin::experiments
