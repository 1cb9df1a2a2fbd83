#include "sim/sensors/param_file.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <string>

namespace armtwin::sim::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

toml::table parse(const std::string& text) {
  return toml::parse(text);
}

// Expects a ParamError whose message names the key and whose line is `line`.
void expect_error(const std::string& text, int line, const std::string& key, bool ak = false) {
  try {
    const toml::table t = parse(text);
    if (ak) {
      load_ak8975_params(t, "chip.toml");
    } else {
      load_icm20602_params(t, "chip.toml");
    }
    ADD_FAILURE() << "no error for:\n" << text;
  } catch (const ParamError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.key(), key) << e.what();
    EXPECT_EQ(e.file(), "chip.toml");
  }
}

// GIVEN our own names with units WHEN loaded THEN each value is converted to SI (hand values).
TEST(IcmParamFile, GivenOwnNamesWithUnitsWhenLoadedThenConvertedToSi) {
  const auto p = load_icm20602_params(parse(R"toml(
who_am_i = 0x13
[config]
dlpf_cfg = 3
gyro_range = "500 dps"
accel_range = "4 g"
smplrt_div = 1
[gyro]
noise_density = "0.005 dps/sqrt(Hz)"
bias = ["0.1 dps", "-0.2 dps", "0 dps"]
bias_instability = "10 deg/h"
bias_instability_tau = "2 min"
random_walk = "0.001 deg/s/sqrts"
misalignment_sigma = "2 %"
g_sensitivity_sigma = "0.1 dps/g"
[gyro.enable]
white_noise = false
g_sensitivity = false
[accel]
noise_density = "120 ug/sqrtHz"
turn_on_bias_sigma = "40 mg"
bias_tempco = "0.5 mg/K"
scale_tempco_sigma = "100 ppm/K"
[temperature]
start = "30 degC"
ramp = "0.6 K/min"
warmup = "4 K"
warmup_tau = "90 s"
)toml"),
                                      "chip.toml");
  EXPECT_EQ(p.who_am_i, 0x13);
  EXPECT_EQ(p.config.dlpf_cfg, 3);
  EXPECT_EQ(p.config.gyro_fs_sel, 1);
  EXPECT_EQ(p.config.accel_fs_sel, 1);
  EXPECT_EQ(p.config.smplrt_div, 1);
  EXPECT_DOUBLE_EQ(p.gyro.noise_density, 0.005 * kDeg);
  EXPECT_DOUBLE_EQ(p.gyro.bias[1], -0.2 * kDeg);
  EXPECT_DOUBLE_EQ(p.gyro.bias_instability_sigma, 10.0 * kDeg / 3600.0);
  EXPECT_DOUBLE_EQ(p.gyro.bias_instability_tau_s, 120.0);
  EXPECT_DOUBLE_EQ(p.gyro.random_walk, 0.001 * kDeg);
  EXPECT_DOUBLE_EQ(p.gyro.misalignment_sigma, 0.02);
  EXPECT_DOUBLE_EQ(p.gyro_g_sensitivity_sigma, 0.1 * kDeg / 9.80665);
  EXPECT_FALSE(p.gyro.enable.white_noise);
  EXPECT_TRUE(p.gyro.enable.random_walk);
  EXPECT_FALSE(p.enable_gyro_g_sensitivity);
  EXPECT_DOUBLE_EQ(p.accel.noise_density, 120e-6 * 9.80665);
  EXPECT_DOUBLE_EQ(p.accel.turn_on_bias_sigma, 40e-3 * 9.80665);
  EXPECT_DOUBLE_EQ(p.accel.bias_tempco[2], 0.5e-3 * 9.80665);
  EXPECT_DOUBLE_EQ(p.accel.scale_tempco_sigma, 1e-4);
  EXPECT_DOUBLE_EQ(p.temperature.start_C, 30.0);
  EXPECT_DOUBLE_EQ(p.temperature.ramp_K_per_s, 0.01);
  EXPECT_DOUBLE_EQ(p.temperature.warmup_tau_s, 90.0);
}

// GIVEN Kalibr's imu.yaml names (bare numbers in Kalibr's units) WHEN loaded THEN they land in the
// noise densities and random walks unchanged, and update_rate 500 Hz sets SMPLRT_DIV = 1.
TEST(IcmParamFile, GivenKalibrNamesWhenLoadedThenMappedUnchanged) {
  const auto p = load_icm20602_params(parse(R"toml(
gyroscope_noise_density = 1.2e-4
gyroscope_random_walk = 3.0e-6
accelerometer_noise_density = 1.5e-3
accelerometer_random_walk = 4.0e-4
update_rate = 500.0
rostopic = "/imu0"
)toml"),
                                      "chip.toml");
  EXPECT_DOUBLE_EQ(p.gyro.noise_density, 1.2e-4);
  EXPECT_DOUBLE_EQ(p.gyro.random_walk, 3.0e-6);
  EXPECT_DOUBLE_EQ(p.accel.noise_density, 1.5e-3);
  EXPECT_DOUBLE_EQ(p.accel.random_walk, 4.0e-4);
  EXPECT_EQ(p.config.smplrt_div, 1);
}

// GIVEN MATLAB imuSensor names WHEN loaded THEN SI values are taken as they are, AxesMisalignment
// and TemperatureScaleFactor are percentages, MeasurementRange 34.9 rad/s selects +-2000 dps
// (34.91 rad/s), Resolution 0.0023946 (m/s^2)/LSB selects +-8 g (9.80665 / 4096).
TEST(IcmParamFile, GivenMatlabNamesWhenLoadedThenMappedWithMatlabUnits) {
  const auto p = load_icm20602_params(parse(R"toml(
[gyro]
NoiseDensity = 8e-5
BiasInstability = 3e-5
RandomWalk = 2e-6
ConstantBias = [0.01, 0.02, 0.03]
AxesMisalignment = 2
MeasurementRange = 34.9
TemperatureBias = 1e-4
TemperatureScaleFactor = 0.02
AccelerationBias = 1e-4
[accel]
Resolution = 0.0023942
AxesMisalignment = [[100, 1, 2], [3, 100, 4], [5, 6, 100]]
)toml"),
                                      "chip.toml");
  EXPECT_DOUBLE_EQ(p.gyro.noise_density, 8e-5);
  EXPECT_DOUBLE_EQ(p.gyro.bias_instability_sigma, 3e-5);
  EXPECT_DOUBLE_EQ(p.gyro.random_walk, 2e-6);
  EXPECT_DOUBLE_EQ(p.gyro.bias[2], 0.03);
  EXPECT_DOUBLE_EQ(p.gyro.misalignment(0, 1), 0.02);
  EXPECT_DOUBLE_EQ(p.gyro.misalignment(1, 1), 0.0);
  EXPECT_DOUBLE_EQ(p.gyro.bias_tempco[0], 1e-4);
  EXPECT_DOUBLE_EQ(p.gyro.scale_tempco[1], 2e-4);
  EXPECT_DOUBLE_EQ(p.gyro_g_sensitivity(2, 2), 1e-4);
  EXPECT_EQ(p.config.gyro_fs_sel, 3);
  EXPECT_EQ(p.config.accel_fs_sel, 2);
  EXPECT_DOUBLE_EQ(p.accel.misalignment(2, 1), 0.06);
}

TEST(IcmParamFile, GivenUnknownKeyWhenLoadedThenErrorNamesLineAndKey) {
  expect_error("[gyro]\nnoise_density = \"0.004 dps/sqrtHz\"\nnoise_densty = 1\n", 3,
               "gyro.noise_densty");
}

TEST(IcmParamFile, GivenWrongUnitWhenLoadedThenErrorNamesLineAndKey) {
  expect_error("\n[accel]\nnoise_density = \"0.004 dps/sqrtHz\"\n", 3, "accel.noise_density");
}

TEST(IcmParamFile, GivenBareNumberForOwnNameWhenLoadedThenErrorAsksForUnit) {
  expect_error("[gyro]\nturn_on_bias_sigma = 0.5\n", 2, "gyro.turn_on_bias_sigma");
}

TEST(IcmParamFile, GivenSameQuantityUnderTwoNamesWhenLoadedThenError) {
  expect_error("gyroscope_noise_density = 1e-4\n[gyro]\nNoiseDensity = 1e-4\n", 3,
               "gyro.NoiseDensity");
}

TEST(IcmParamFile, GivenOutOfRangeRegisterValueWhenLoadedThenError) {
  expect_error("[config]\n\ndlpf_cfg = 9\n", 3, "config.dlpf_cfg");
}

// GIVEN an AK8975 table with a moving dipole WHEN loaded THEN every value is in SI.
TEST(AkParamFile, GivenOwnNamesAndDipoleKeyframesWhenLoadedThenConverted) {
  const auto p = load_ak8975_params(parse(R"toml(
wia = 0x47
noise = "400 nT"
asa = [120, 130, 140]
hard_iron = ["5 uT", "-3 uT", "0.02 G"]
mounting = "identity"
conversion_time = "9 ms"
[enable]
dipoles = true
[[dipole]]
min_distance = "2 cm"
[[dipole.key]]
t = "0 s"
position = ["1 m", "0 m", "0 m"]
moment = ["0 A*m^2", "0 A*m^2", "0.5 A*m^2"]
[[dipole.key]]
t = "3 s"
position = ["20 cm", "0 m", "0 m"]
moment = ["0 A*m^2", "0 A*m^2", "0.5 A*m^2"]
)toml"),
                                    "chip.toml");
  EXPECT_EQ(p.wia, 0x47);
  EXPECT_DOUBLE_EQ(p.noise_sigma_uT, 0.4);
  EXPECT_EQ(p.asa[2], 140);
  EXPECT_DOUBLE_EQ(p.hard_iron_S_uT[2], 2.0);
  EXPECT_TRUE(p.R_SM.isIdentity());
  EXPECT_DOUBLE_EQ(p.conversion_time_s, 9e-3);
  ASSERT_EQ(p.dipoles.size(), 1u);
  EXPECT_DOUBLE_EQ(p.dipoles[0].min_distance_m, 0.02);
  ASSERT_EQ(p.dipoles[0].keys.size(), 2u);
  EXPECT_DOUBLE_EQ(p.dipoles[0].keys[1].p_W[0], 0.2);
  EXPECT_DOUBLE_EQ(p.dipoles[0].keys[1].t_s, 3.0);
}

TEST(AkParamFile, GivenNonOrthonormalMountingWhenLoadedThenError) {
  expect_error("noise = \"0.3 uT\"\nmounting = [[1, 0, 0], [0, 2, 0], [0, 0, 1]]\n", 2, "mounting",
               true);
}

TEST(AkParamFile, GivenUnknownKeyInDipoleKeyframeWhenLoadedThenErrorNamesIt) {
  expect_error("[[dipole]]\n[[dipole.key]]\nt = \"0 s\"\nposition = \"0 m\"\nspeed = 1\n", 5,
               "dipole[0].key[0].speed", true);
}

// GIVEN a parameter file on disk WHEN loaded by path THEN it reads; a syntax error names its line.
TEST(IcmParamFile, GivenFileOnDiskWhenLoadedByPathThenReadsAndSyntaxErrorsNameLine) {
  const std::string path = ::testing::TempDir() + "armtwin_icm_params.toml";
  {
    std::ofstream f(path);
    f << "[gyro]\nnoise_density = \"0.006 dps/sqrtHz\"\n";
  }
  EXPECT_DOUBLE_EQ(load_icm20602_params(path).gyro.noise_density, 0.006 * kDeg);
  {
    std::ofstream f(path);
    f << "[gyro]\n\nnoise_density = = 3\n";
  }
  try {
    load_icm20602_params(path);
    ADD_FAILURE() << "no syntax error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.line(), 3) << e.what();
    EXPECT_EQ(e.file(), path);
  }
  std::remove(path.c_str());
}

}  // namespace
}  // namespace armtwin::sim::sensors
