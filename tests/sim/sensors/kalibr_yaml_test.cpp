#include "sim/sensors/kalibr_yaml.hpp"

#include "sim/sensors/identify.hpp"
#include "sim/sensors/param_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <ostream>
#include <string>
#include <vector>

namespace armtwin::sim::sensors {
namespace {

// Kalibr's own example (ethz-asl/kalibr, working_directory/imu.yaml), comments and spacing kept.
const char* const kKalibrImuYaml = R"(#Accelerometers
accelerometer_noise_density: 1.86e-03   #Noise density (continuous-time)
accelerometer_random_walk:   4.33e-04   #Bias random walk

#Gyroscopes
gyroscope_noise_density:     1.87e-04   #Noise density (continuous-time)
gyroscope_random_walk:       2.66e-05   #Bias random walk

rostopic:                    /imu0      #the IMU ROS topic
update_rate:                 500.0      #Hz (for discretization of the values above)
)";

// What Kalibr writes after a camera-IMU calibration (imu-*.yaml): the same figures under imu0.
const char* const kKalibrOutputYaml = R"(imu0:
  T_i_b:
  - [1.0, 0.0, 0.0, 0.0]
  - [0.0, 1.0, 0.0, 0.0]
  - [0.0, 0.0, 1.0, 0.0]
  - [0.0, 0.0, 0.0, 1.0]
  accelerometer_noise_density: 0.00186
  accelerometer_random_walk: 0.000433
  gyroscope_noise_density: 0.000187
  gyroscope_random_walk: 2.66e-05
  model: calibrated
  rostopic: /imu0
  time_offset: 0.0
  update_rate: 500.0
)";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

void expect_same_path(const InertialErrorParams& a, const InertialErrorParams& b) {
  EXPECT_EQ(a.noise_density, b.noise_density);
  EXPECT_EQ(a.random_walk, b.random_walk);
  EXPECT_EQ(a.bias, b.bias);
  EXPECT_EQ(a.turn_on_bias_sigma, b.turn_on_bias_sigma);
  EXPECT_EQ(a.bias_instability_sigma, b.bias_instability_sigma);
  EXPECT_EQ(a.bias_instability_tau_s, b.bias_instability_tau_s);
  EXPECT_EQ(a.scale_error, b.scale_error);
  EXPECT_EQ(a.scale_error_sigma, b.scale_error_sigma);
  EXPECT_EQ(a.misalignment, b.misalignment);
  EXPECT_EQ(a.misalignment_sigma, b.misalignment_sigma);
  EXPECT_EQ(a.bias_tempco, b.bias_tempco);
  EXPECT_EQ(a.bias_tempco_sigma, b.bias_tempco_sigma);
  EXPECT_EQ(a.scale_tempco, b.scale_tempco);
  EXPECT_EQ(a.scale_tempco_sigma, b.scale_tempco_sigma);
  EXPECT_EQ(a.enable.white_noise, b.enable.white_noise);
  EXPECT_EQ(a.enable.random_walk, b.enable.random_walk);
  EXPECT_EQ(a.enable.bias_instability, b.enable.bias_instability);
}

void expect_same(const Icm20602Params& a, const Icm20602Params& b) {
  expect_same_path(a.gyro, b.gyro);
  expect_same_path(a.accel, b.accel);
  EXPECT_EQ(a.gyro_g_sensitivity, b.gyro_g_sensitivity);
  EXPECT_EQ(a.gyro_g_sensitivity_sigma, b.gyro_g_sensitivity_sigma);
  EXPECT_EQ(a.temperature.start_C, b.temperature.start_C);
  EXPECT_EQ(a.temperature.warmup_K, b.temperature.warmup_K);
  EXPECT_TRUE(a.config == b.config);
  EXPECT_EQ(a.who_am_i, b.who_am_i);
  EXPECT_EQ(a.reset_time_s, b.reset_time_s);
}

// GIVEN Kalibr's example imu.yaml WHEN read THEN the four densities land unchanged (Kalibr and the
// model both discretise a continuous density with sqrt(dt)), update_rate 500 Hz gives
// SMPLRT_DIV = 1000 / 500 - 1 = 1, and every term Kalibr's model lacks keeps the datasheet default.
TEST(KalibrYaml, GivenKalibrsExampleWhenReadThenFiguresUnchangedAndRateSetsSmplrtDiv) {
  const Icm20602Params p = parse_kalibr_imu_yaml(kKalibrImuYaml, "imu.yaml");
  EXPECT_EQ(p.accel.noise_density, 1.86e-3);
  EXPECT_EQ(p.accel.random_walk, 4.33e-4);
  EXPECT_EQ(p.gyro.noise_density, 1.87e-4);
  EXPECT_EQ(p.gyro.random_walk, 2.66e-5);
  EXPECT_EQ(p.config.smplrt_div, 1);
  const Icm20602Params d;
  EXPECT_EQ(p.gyro.bias_instability_sigma, d.gyro.bias_instability_sigma);
  EXPECT_EQ(p.accel.turn_on_bias_sigma, d.accel.turn_on_bias_sigma);
  EXPECT_EQ(p.config.dlpf_cfg, d.config.dlpf_cfg);
}

// GIVEN the same figures as a Kalibr imu.yaml, as Kalibr's names in TOML, and as our own names
// with units WHEN each is read THEN the three Params are identical, field by field.
TEST(KalibrYaml, GivenSameFiguresAsTomlWhenReadThenParamsIdentical) {
  const Icm20602Params from_yaml = parse_kalibr_imu_yaml(kKalibrImuYaml, "imu.yaml");
  const Icm20602Params from_toml = load_icm20602_params(toml::parse(R"(
accelerometer_noise_density = 1.86e-03
accelerometer_random_walk = 4.33e-04
gyroscope_noise_density = 1.87e-04
gyroscope_random_walk = 2.66e-05
rostopic = "/imu0"
update_rate = 500.0
)"),
                                                        "imu.toml");
  const Icm20602Params from_own = load_icm20602_params(toml::parse(R"(
[config]
smplrt_div = 1
[gyro]
noise_density = "1.87e-04 rad/s/sqrtHz"
random_walk = "2.66e-05 rad/s^2/sqrtHz"
[accel]
noise_density = "1.86e-03 m/s^2/sqrtHz"
random_walk = "4.33e-04 m/s^3/sqrtHz"
)"),
                                                       "own.toml");
  expect_same(from_yaml, from_toml);
  expect_same(from_yaml, from_own);
}

// GIVEN Kalibr's calibration output (the figures under imu0, with T_i_b, model and time_offset),
// also after a "%YAML:1.0" line, WHEN read THEN it gives the Params of the flat file; and a base
// passed in keeps what the file does not set.
TEST(KalibrYaml, GivenKalibrOutputLayoutWhenReadThenSameAsFlatFileAndBaseKept) {
  expect_same(parse_kalibr_imu_yaml(kKalibrOutputYaml, "imu-camera_imu.yaml"),
              parse_kalibr_imu_yaml(kKalibrImuYaml, "imu.yaml"));
  // OpenVINS' copy of the layout starts with OpenCV's "%YAML:1.0" line.
  expect_same(parse_kalibr_imu_yaml(std::string("%YAML:1.0\n") + kKalibrOutputYaml,
                                    "kalibr_imu_chain.yaml"),
              parse_kalibr_imu_yaml(kKalibrImuYaml, "imu.yaml"));
  Icm20602Params base;
  base.gyro.bias_instability_sigma = 7e-5;
  base.accel.enable.white_noise = false;
  const Icm20602Params p = parse_kalibr_imu_yaml(kKalibrOutputYaml, "imu.yaml", base);
  EXPECT_EQ(p.gyro.bias_instability_sigma, 7e-5);
  EXPECT_FALSE(p.accel.enable.white_noise);
  EXPECT_EQ(p.gyro.noise_density, 1.87e-4);
}

// GIVEN a .yaml / .YML file on disk WHEN named to load_icm20602_params or load_sensor_file (the
// scenario's [sensors] file) THEN it is read as Kalibr's, the magnetometer keeps its defaults; a
// .toml file with YAML in it is still read as TOML (and fails as such).
TEST(KalibrYaml, GivenYamlPathWhenLoadedByTheSensorFileReadersThenReadAsKalibr) {
  EXPECT_TRUE(is_kalibr_yaml_path("a/imu.yaml"));
  EXPECT_TRUE(is_kalibr_yaml_path("IMU.YML"));
  EXPECT_FALSE(is_kalibr_yaml_path("imu.toml"));
  EXPECT_FALSE(is_kalibr_yaml_path("yaml"));
  const std::string yaml = write_temp("armtwin_kalibr_imu.yaml", kKalibrImuYaml);
  const std::string yml = write_temp("armtwin_kalibr_imu.YML", kKalibrOutputYaml);
  const Icm20602Params expected = parse_kalibr_imu_yaml(kKalibrImuYaml, "imu.yaml");
  expect_same(load_icm20602_params(yaml), expected);
  expect_same(load_icm20602_params(yml), expected);
  const SensorFile f = load_sensor_file(yml);
  expect_same(f.imu, expected);
  EXPECT_EQ(f.mag.noise_sigma_uT, Ak8975Params{}.noise_sigma_uT);
  EXPECT_EQ(f.field_W_uT, Eigen::Vector3d::Zero());
  const std::string toml_path = write_temp("armtwin_kalibr_imu_as.toml", kKalibrImuYaml);
  EXPECT_THROW(load_icm20602_params(toml_path), ParamError);
  std::remove(yaml.c_str());
  std::remove(yml.c_str());
  std::remove(toml_path.c_str());
}

// GIVEN Params WHEN written as imu.yaml and read back THEN the four figures are the same doubles
// (shortest round-trip form), update_rate gives the same SMPLRT_DIV, and the comment lines lead.
TEST(KalibrYaml, GivenParamsWhenWrittenAndReadBackThenSameFigures) {
  Icm20602Params p;
  p.gyro.noise_density = 1.0 / 3.0 * 1e-4;
  p.gyro.random_walk = 0.0;  // not resolved by a short log
  p.accel.noise_density = 9.80665e-4;
  p.accel.random_walk = std::sqrt(2.0) * 1e-4;
  const std::string path = ::testing::TempDir() + "armtwin_written_imu.yaml";
  write_kalibr_imu_yaml(p, 200.0, path, "identified from trial 1\n20 min at rest");
  const Icm20602Params q = load_kalibr_imu_yaml(path);
  EXPECT_EQ(q.gyro.noise_density, p.gyro.noise_density);
  EXPECT_EQ(q.gyro.random_walk, 0.0);
  EXPECT_EQ(q.accel.noise_density, p.accel.noise_density);
  EXPECT_EQ(q.accel.random_walk, p.accel.random_walk);
  EXPECT_EQ(q.config.smplrt_div, 4);  // 1000 / 200 - 1
  std::ifstream in(path);
  std::string first, second, third;
  std::getline(in, first);
  std::getline(in, second);
  std::getline(in, third);
  EXPECT_EQ(first.rfind("# Kalibr IMU noise model", 0), 0u) << first;
  EXPECT_EQ(second, "# identified from trial 1");
  EXPECT_EQ(third, "# 20 min at rest");
  std::remove(path.c_str());
}

struct BadYaml {
  const char* name;
  std::string text;
  int line, column;
  std::string key;
  std::string words;
};

// The four figures, each on its own line (lines 1-4), then `tail` from line 5.
std::string flat(const std::string& tail, const std::string& gyro_nd = "1.87e-04") {
  return "accelerometer_noise_density: 1.86e-03\naccelerometer_random_walk: 4.33e-04\n"
         "gyroscope_noise_density: " +
         gyro_nd + "\ngyroscope_random_walk: 2.66e-05\n" + tail;
}

void PrintTo(const BadYaml& c, std::ostream* os) {
  *os << c.name;
}

class KalibrYamlBad : public ::testing::TestWithParam<BadYaml> {};

// GIVEN a bad imu.yaml WHEN read THEN a ParamError names the file, the line and column of the
// value (or key), and the dotted key, with the reason.
TEST_P(KalibrYamlBad, GivenBadFileWhenReadThenErrorNamesFileLineAndKey) {
  const BadYaml& c = GetParam();
  try {
    parse_kalibr_imu_yaml(c.text, "imu.yaml");
    ADD_FAILURE() << "no error for:\n" << c.text;
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), "imu.yaml");
    EXPECT_EQ(e.line(), c.line) << e.what();
    EXPECT_EQ(e.column(), c.column) << e.what();
    EXPECT_EQ(e.key(), c.key) << e.what();
    EXPECT_NE(std::string(e.what()).find(c.words), std::string::npos) << e.what();
    const std::string at =
        "imu.yaml:" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": ";
    EXPECT_EQ(std::string(e.what()).rfind(at, 0), 0u) << e.what();
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, KalibrYamlBad,
    ::testing::Values(
        BadYaml{"UnknownKey", flat("gyroscope_noise_desnity: 1e-4\n"), 5, 1,
                "gyroscope_noise_desnity", "unknown key"},
        BadYaml{"QuotedNumber", flat("", "\"1.87e-04\""), 3, 26, "gyroscope_noise_density",
                "expected a plain number, got the quoted string"},
        BadYaml{"Word", flat("", "low"), 3, 26, "gyroscope_noise_density",
                "expected a plain number, got \"low\""},
        BadYaml{"List", flat("", "[1e-4, 2e-4, 3e-4]"), 3, 26, "gyroscope_noise_density",
                "expected a plain number, got a list"},
        BadYaml{"Null", flat("", "~"), 3, 26, "gyroscope_noise_density", "got nothing (null)"},
        BadYaml{"Negative", flat("", "-1.87e-04"), 3, 26, "gyroscope_noise_density",
                "must be >= 0, got -1.87e-04"},
        BadYaml{"Infinite", flat("", ".inf"), 3, 26, "gyroscope_noise_density", "must be finite"},
        BadYaml{"NotANumber", flat("", ".nan"), 3, 26, "gyroscope_noise_density", "must be finite"},
        BadYaml{"Missing",
                "accelerometer_noise_density: 1.86e-03\naccelerometer_random_walk: 4.33e-04\n"
                "gyroscope_noise_density: 1.87e-04\n",
                1, 1, "gyroscope_random_walk", "missing"},
        BadYaml{"GivenTwice", flat("gyroscope_random_walk: 1e-5\n"), 5, 1, "gyroscope_random_walk",
                "given twice (first at line 4)"},
        BadYaml{"RateTheChipCannotOutput", flat("update_rate: 400\n"), 5, 14, "update_rate",
                "the ICM-20602 cannot output 400 Hz"},
        BadYaml{"RateZero", flat("update_rate: 0\n"), 5, 14, "update_rate", "must be > 0"},
        BadYaml{"RostopicList", flat("rostopic: [a, b]\n"), 5, 11, "rostopic",
                "expected a topic name"},
        BadYaml{"TimeOffsetWord", flat("time_offset: soon\n"), 5, 14, "time_offset",
                "expected a plain finite number"},
        BadYaml{"TibNot4x4", flat("T_i_b: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"), 5, 8, "T_i_b",
                "4x4 matrix"},
        BadYaml{"ModelWithIntrinsics", flat("model: scale-misalignment\n"), 5, 8, "model",
                "only \"calibrated\" is read"},
        BadYaml{"Malformed", flat("update_rate: [500\n"), 6, 1, "", "YAML: "},
        BadYaml{"Empty", "# nothing but a comment\n", 1, 1, "", "empty"},
        BadYaml{"NotAMapping", "- 1\n- 2\n", 1, 1, "", "expected a mapping"},
        BadYaml{"TwoDocuments", flat("---\nupdate_rate: 500\n"), 6, 1, "",
                "more than one YAML document"},
        BadYaml{"NestedUnknownKey",
                "imu0:\n  accelerometer_noise_density: 1.86e-03\n  gyro_bias: 0\n", 3, 3,
                "imu0.gyro_bias", "unknown key"},
        BadYaml{"NestedMissing", "imu0:\n  accelerometer_noise_density: 1.86e-03\n", 2, 3,
                "imu0.gyroscope_noise_density", "missing"},
        BadYaml{"TwoImus",
                "imu0:\n  accelerometer_noise_density: 1.86e-03\nimu1:\n"
                "  accelerometer_noise_density: 1.86e-03\n",
                3, 1, "imu1", "a second IMU (after imu0)"},
        BadYaml{"KeyBesideImuBlock", "rostopic: /imu0\nimu0:\n  update_rate: 500\n", 1, 1,
                "rostopic", "unknown key beside imu0"},
        BadYaml{"ImuBlockNotAMapping", "imu0: 3\n", 1, 7, "imu0", "expected a mapping"}),
    [](const ::testing::TestParamInfo<BadYaml>& i) { return std::string(i.param.name); });

// GIVEN a path that does not exist WHEN read THEN a ParamError names it.
TEST(KalibrYaml, GivenMissingFileWhenReadThenErrorNamesIt) {
  try {
    load_kalibr_imu_yaml("/nonexistent/imu.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ParamError& e) {
    EXPECT_EQ(e.file(), "/nonexistent/imu.yaml");
    EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace armtwin::sim::sensors
