// Sensor identification from rest logs: records synthesized by the project's own chip models with
// known noise terms must be identified back within 10 %, short records must report what they do
// not resolve, and the parameter file must load back into the chip models unchanged.
#include "sim/sensors/identify.hpp"
#include "sim/io/text_io.hpp"
#include "sim/sensors/ak8975.hpp"
#include "sim/sensors/icm20602.hpp"
#include "sim/sensors/param_file.hpp"
#include "tests/sim/sensors/test_util.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>
#include <toml++/toml.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

namespace armtwin::sim::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Known terms of one path; everything else off (DLPF and quantization too, so the record is the
// continuous value the terms make).
struct Terms {
  double N, gm_sigma, gm_tau_s, K;
  Eigen::Vector3d bias;
};
void set_terms(InertialErrorParams& e, const Terms& t) {
  test::all_off(e);
  e.noise_density = t.N;
  e.bias_instability_sigma = t.gm_sigma;
  e.bias_instability_tau_s = t.gm_tau_s;
  e.random_walk = t.K;
  e.bias = t.bias;
  e.turn_on_bias_sigma = 0.0;
  e.enable.white_noise = e.enable.bias_instability = e.enable.random_walk = e.enable.bias = true;
}

// A rest record of `seconds` from the chip's 1 kHz paths, averaged over blocks of `decimate`
// ticks (a block mean is what an Allan cluster of that many ticks averages anyway).
// drift_* receive the mean of the model's own drifting bias (Gauss-Markov + random walk).
RestSegment rest_record(Icm20602Model& m, const Eigen::Quaterniond& q_WS, double seconds,
                        int decimate, Eigen::Vector3d* drift_gyro = nullptr,
                        Eigen::Vector3d* drift_accel = nullptr) {
  const Eigen::Vector3d f_S = q_WS.conjugate() * Eigen::Vector3d(0.0, 0.0, kStandardGravity);
  RestSegment r;
  r.dt_s = 1e-3 * decimate;
  r.q_WS = q_WS;
  const int blocks = static_cast<int>(seconds * 1000.0 / decimate);
  Eigen::Vector3d dg = Eigen::Vector3d::Zero(), da = Eigen::Vector3d::Zero();
  for (int b = 0; b < blocks; ++b) {
    Eigen::Vector3d w = Eigen::Vector3d::Zero(), f = Eigen::Vector3d::Zero();
    for (int k = 0; k < decimate; ++k) {
      w += m.step_gyro(Eigen::Vector3d::Zero(), f_S);
      f += m.step_accel(f_S);
      dg += m.state().gyro.b_gm + m.state().gyro.b_rw;
      da += m.state().accel.b_gm + m.state().accel.b_rw;
    }
    r.omega_S.push_back(w / decimate);
    r.f_S.push_back(f / decimate);
  }
  if (drift_gyro) *drift_gyro = dg / (static_cast<double>(blocks) * decimate);
  if (drift_accel) *drift_accel = da / (static_cast<double>(blocks) * decimate);
  return r;
}

Eigen::Quaterniond tilted() {
  return Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.3, -0.5, 0.8).normalized()));
}

// Allan variance of a unit discrete first-order Gauss-Markov sequence (phi = exp(-dt/tau_c)) at m
// samples, from its autocovariance phi^|i-j|: AVAR = (Var(S) - Cov(S1, S2)) / m^2 for the sums S1,
// S2 of two adjacent clusters.
double discrete_gm_avar(int m, double dt, double tau_c) {
  const double phi = std::exp(-dt / tau_c);
  double var = 0.0, cov = 0.0;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) var += std::pow(phi, std::abs(i - j));
  for (int i = 0; i < m; ++i)
    for (int j = m; j < 2 * m; ++j) cov += std::pow(phi, j - i);
  return (var - cov) / (static_cast<double>(m) * m);
}

std::string temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "armtwin_identify_test";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Peak Allan deviation of the discrete unit Gauss-Markov sequence (dt = 1 ms, tau_c = 0.2 s),
// scanned over cluster sizes around 1.89 tau_c.
double discrete_gm_peak_adev() {
  double peak = 0.0;
  for (int m = 330; m <= 430; m += 2) peak = std::max(peak, discrete_gm_avar(m, 1e-3, 0.2));
  return std::sqrt(peak);
}

// GIVEN the closed-form Allan variance of a unit Gauss-Markov process
// WHEN compared with the Allan variance of the discrete process summed from its autocovariance
// (dt = 1 ms, tau_c = 0.2 s, clusters from 20 ms to 1 s)
// THEN they agree within 1 %, and so do their peak deviations (within 0.2 %).
TEST(Identify, GivenGaussMarkovClosedFormWhenComparedWithAutocovarianceSumThenAgree) {
  for (int m : {20, 100, 378, 1000}) {
    const double ref = discrete_gm_avar(m, 1e-3, 0.2);
    EXPECT_NEAR(gauss_markov_avar(m * 1e-3, 0.2), ref, 0.01 * ref) << m;
  }
  const double peak = discrete_gm_peak_adev();
  EXPECT_NEAR(gauss_markov_peak_adev(), peak, 0.002 * peak);
}

// GIVEN a noise-free Allan curve computed from N, Gauss-Markov (sigma, tau_c) and K
// WHEN fitted
// THEN each term comes back within 2 % (the fit's only error is its tau_c search).
TEST(Identify, GivenExactModelCurveWhenFittedThenTermsRecovered) {
  const double N = 1e-4, sigma = 3e-4, tau_c = 2.0, K = 3e-5;
  std::vector<AllanPoint> curve;
  for (double tau = 0.01; tau < 1000.0; tau *= std::pow(10.0, 0.1)) {
    const double v = N * N / tau + sigma * sigma * gauss_markov_avar(tau, tau_c) + K * K * tau / 3;
    curve.push_back({tau, std::sqrt(v)});
  }
  const AllanFit f = fit_allan(curve, 1e6, 0.0);
  EXPECT_TRUE(f.gm_resolved);
  EXPECT_TRUE(f.rw_resolved);
  EXPECT_NEAR(f.N, N, 0.02 * N);
  EXPECT_NEAR(f.gm_sigma, sigma, 0.02 * sigma);
  EXPECT_NEAR(f.gm_tau_s, tau_c, 0.02 * tau_c);
  EXPECT_NEAR(f.K, K, 0.02 * K);
}

// GIVEN one hour of rest from the ICM-20602 model with known white noise, Gauss-Markov bias
// instability, bias random walk and constant bias on both paths (DLPF and quantization off), held
// at a tilted attitude, averaged to 100 Hz
// WHEN identified
// THEN N, the Gauss-Markov sigma and tau_c, B (the Gauss-Markov peak over 0.664) and K come back
// within 10 % on every axis, and the bias equals the fixed bias plus the mean of the model's own
// drifting bias over the record (within 1e-5 rad/s and 1e-4 m/s^2: the white noise's mean is
// N / sqrt(3600 s), 15 times smaller). That is stricter than 10 % of the fixed bias, which the
// random walk alone moves by several per cent in an hour.
TEST(Identify, GivenLongSimulatedRestWhenIdentifiedThenEveryTermWithinTenPercent) {
  const Terms gyro{4e-5, 3e-4, 0.2, 1.5e-4, {0.1, -0.15, 0.12}};
  const Terms accel{4e-4, 3e-3, 0.3, 1.2e-3, {0.3, -0.2, 0.4}};
  Icm20602Params p = test::ideal_icm();
  set_terms(p.gyro, gyro);
  set_terms(p.accel, accel);
  Icm20602Model m(p, 20602);
  Eigen::Vector3d drift_gyro, drift_accel;
  const RestSegment rest = rest_record(m, tilted(), 3600.0, 10, &drift_gyro, &drift_accel);

  const SensorIdentification id = identify_sensor({rest});

  EXPECT_NEAR(id.rate_hz, 100.0, 1e-9);
  EXPECT_NEAR(id.gyro.longest_tau_s, 1000.0, 1e-6);
  const double peak = discrete_gm_peak_adev();
  for (const auto& [name, t, path, drift, tol] :
       {std::tuple{"gyro", gyro, &id.gyro, drift_gyro, 1e-5},
        std::tuple{"accel", accel, &id.accel, drift_accel, 1e-4}}) {
    for (int a = 0; a < 3; ++a) {
      SCOPED_TRACE(std::string(name) + " axis " + std::to_string(a));
      EXPECT_NEAR(path->noise_density[a], t.N, 0.1 * t.N);
      EXPECT_TRUE(path->bias_instability_resolved[a]);
      EXPECT_NEAR(path->gm_sigma[a], t.gm_sigma, 0.1 * t.gm_sigma);
      EXPECT_NEAR(path->gm_tau_s[a], t.gm_tau_s, 0.1 * t.gm_tau_s);
      const double B = t.gm_sigma * peak / 0.664;
      EXPECT_NEAR(path->bias_instability[a], B, 0.1 * B);
      EXPECT_TRUE(path->random_walk_resolved[a]);
      EXPECT_NEAR(path->random_walk[a], t.K, 0.1 * t.K);
      EXPECT_NEAR(path->bias[a], t.bias[a] + drift[a], tol);
    }
  }
}

// GIVEN 30 s of rest (three segments of 10 s, 3 ms samples: about what BROAD holds) with white
// noise and the datasheet's Gauss-Markov (tau_c 100 s) and random walk, both well below the white
// noise at the longest tau (3.3 s)
// WHEN identified
// THEN N is within 10 %, bias instability and random walk read 0 as not resolved, and their
// bounds lie above the true values.
TEST(Identify, GivenShortRestWhenIdentifiedThenUnresolvedTermsAreZeroWithBounds) {
  Icm20602Params p = test::ideal_icm();
  const Terms gyro{7e-5, 2.4e-5, 100.0, 1e-5, Eigen::Vector3d::Zero()};
  set_terms(p.gyro, gyro);
  set_terms(p.accel, {9.8e-4, 4e-4, 100.0, 1e-4, Eigen::Vector3d::Zero()});
  Icm20602Model m(p, 7);
  std::vector<RestSegment> rest;
  for (int s = 0; s < 3; ++s) rest.push_back(rest_record(m, tilted(), 10.0, 3));
  const SensorIdentification id = identify_sensor(rest);
  EXPECT_LT(id.gyro.longest_tau_s, 4.0);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(id.gyro.noise_density[a], gyro.N, 0.1 * gyro.N);
    EXPECT_FALSE(id.gyro.bias_instability_resolved[a]);
    EXPECT_FALSE(id.gyro.random_walk_resolved[a]);
    EXPECT_EQ(id.gyro.bias_instability[a], 0.0);
    EXPECT_EQ(id.gyro.random_walk[a], 0.0);
    EXPECT_GT(id.gyro.bias_instability_bound[a], gyro.gm_sigma * discrete_gm_peak_adev() / 0.664);
    EXPECT_GT(id.gyro.random_walk_bound[a], gyro.K);
  }
}

// GIVEN rest segments at four attitudes from the AK8975 model (noise 0.4 uT, quantization and ASA
// on, iron off) in the Jingzhou field (50.3 uT, dip +47.4 deg), plus moving samples of that field
// WHEN identified with the chip's LSB (0.3 uT x adj, about 0.35 uT) taken off as quantization
// THEN the noise is within 10 % of 0.4 uT, the field norm within 1 % and the dip within 0.5 deg.
TEST(Identify, GivenSimulatedMagnetometerRestWhenIdentifiedThenNoiseAndFieldRecovered) {
  const Eigen::Vector3d m_W(-2.58, 33.95, -37.01);
  Ak8975Params mp;
  mp.noise_sigma_uT = 0.4;
  mp.enable.hard_iron = mp.enable.soft_iron = mp.enable.dipoles = false;
  Ak8975Model mag(mp, 8975);
  Icm20602Params p = test::ideal_icm();
  Icm20602Model imu(p, 1);
  std::vector<RestSegment> rest;
  int64_t t_ns = 0;
  for (int s = 0; s < 4; ++s) {
    const Eigen::Quaterniond q(
        Eigen::AngleAxisd(0.9 * s, Eigen::Vector3d(0.2 * s, 1.0, -0.4).normalized()));
    RestSegment r = rest_record(imu, q, 20.0, 10);
    NodeTruth truth;
    truth.q_WS = q;
    truth.m_S = q.conjugate() * m_W;
    for (size_t k = 0; k < r.omega_S.size(); ++k) {
      r.m_S.push_back(mag.measure(truth, t_ns).m_S_uT);
      t_ns += 10'000'000;
    }
    rest.push_back(std::move(r));
  }
  const std::vector<Eigen::Vector3d> moving(500, m_W);
  IdentifyOptions o;
  o.mag_lsb_uT = 0.35;
  const SensorIdentification id = identify_sensor(rest, moving, o);
  EXPECT_NEAR(id.mag_noise_uT, 0.4, 0.04);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(id.mag_noise_axes_uT[a], 0.4, 0.04) << a;
  EXPECT_NEAR(id.field_norm_uT, m_W.norm(), 0.01 * m_W.norm());
  EXPECT_NEAR(id.field_dip_rad, 47.4 * kDeg, 0.5 * kDeg);
  EXPECT_NEAR((id.field_W_uT - m_W).norm(), 0.0, 0.01 * m_W.norm());
  EXPECT_EQ(id.field_samples, 4 * 2000 + 500);
}

// A hand-made identification: some terms resolved, one axis not.
SensorIdentification hand_identification() {
  SensorIdentification id;
  id.rate_hz = 285.714;
  id.rest_duration_s = 77.5;
  id.gyro.noise_density = {1.1e-4, 1.2e-4, 1.3e-4};
  id.gyro.bias = {1.5e-3, -2.25e-3, 3.125e-4};
  id.gyro.gm_sigma = {2e-4, 4e-4, 0.0};
  id.gyro.gm_tau_s = {2.0, 8.0, 0.0};
  id.gyro.bias_instability_resolved = {true, true, false};
  id.gyro.random_walk = {0.0, 0.0, 0.0};
  id.accel.noise_density = {1.5e-3, 1.5e-3, 2e-3};
  id.accel.bias = {0.05, -0.12, 0.2};
  id.accel.random_walk = {1e-4, 2e-4, 2e-4};
  id.accel.random_walk_resolved = {true, true, true};
  id.mag_noise_uT = 0.42;
  id.field_W_uT = {-2.5, 33.9, -37.0};
  id.field_norm_uT = 50.2;
  id.field_dip_rad = 0.82;
  return id;
}

// GIVEN an identification with per-axis figures
// WHEN written with write_sensor_params and read back with load_sensor_file
// THEN the chip models get the per-chip scalars (RMS over the resolved axes, geometric mean tau),
// the per-axis biases, zero turn-on spread, the magnetometer noise and the field, to 1e-8, and
// load_icm20602_params accepts the [icm20602] table on its own.
TEST(Identify, GivenIdentificationWhenWrittenAndLoadedThenSameNumbers) {
  const SensorIdentification id = hand_identification();
  const std::string path = temp_path("sensor.toml");
  write_sensor_params(id, path);
  const SensorFile f = load_sensor_file(path);

  auto near = [](double a, double b) { EXPECT_NEAR(a, b, 1e-8 * std::max(std::abs(b), 1e-12)); };
  near(f.imu.gyro.noise_density,
       std::sqrt((1.1e-4 * 1.1e-4 + 1.2e-4 * 1.2e-4 + 1.3e-4 * 1.3e-4) / 3));
  near(f.imu.gyro.bias_instability_sigma, std::sqrt((2e-4 * 2e-4 + 4e-4 * 4e-4) / 2));
  near(f.imu.gyro.bias_instability_tau_s, 4.0);  // sqrt(2 * 8)
  EXPECT_EQ(f.imu.gyro.random_walk, 0.0);
  EXPECT_EQ(f.imu.gyro.turn_on_bias_sigma, 0.0);
  for (int a = 0; a < 3; ++a) {
    near(f.imu.gyro.bias[a], id.gyro.bias[a]);
    near(f.imu.accel.bias[a], id.accel.bias[a]);
    near(f.field_W_uT[a], id.field_W_uT[a]);
  }
  EXPECT_EQ(f.imu.accel.bias_instability_sigma, 0.0);
  near(f.imu.accel.random_walk, std::sqrt((1e-8 + 4e-8 + 4e-8) / 3));
  near(f.mag.noise_sigma_uT, 0.42);
  // Keys not written keep the model's defaults.
  EXPECT_EQ(f.imu.gyro.scale_error_sigma, Icm20602Params{}.gyro.scale_error_sigma);

  const toml::table t = toml::parse_file(path);
  const Icm20602Params direct = load_icm20602_params(*t["icm20602"].as_table(), path);
  EXPECT_EQ(direct.gyro.noise_density, f.imu.gyro.noise_density);
  EXPECT_EQ(direct.accel.random_walk, f.imu.accel.random_walk);
}

// GIVEN a sensor file whose field has a wrong unit, and one with an unknown table
// WHEN loaded
// THEN ParamError names the file, the line and the key.
TEST(Identify, GivenBadSensorFileWhenLoadedThenErrorNamesLineAndKey) {
  const std::string path = temp_path("bad.toml");
  io::write_file_atomically(
      path, "[ak8975]\nnoise = \"0.3 uT\"\n[field]\nfield_W = [\"1 uT\", \"2 deg\", \"3 uT\"]\n");
  const ParamError e = ::armtwin::test::config_error_of([&] { load_sensor_file(path); });
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.key(), "field.field_W");
  io::write_file_atomically(path, "[ak8975]\nnoise = \"0.3 uT\"\n\n[magnet]\nx = 1\n");
  const ParamError e2 = ::armtwin::test::config_error_of([&] { load_sensor_file(path); });
  EXPECT_EQ(e2.line(), 4);
  EXPECT_EQ(e2.key(), "magnet");
}

// GIVEN rest segments with different sample periods, or one too short
// WHEN identified
// THEN std::invalid_argument.
TEST(Identify, GivenInconsistentSegmentsWhenIdentifiedThenThrows) {
  RestSegment a, b;
  a.dt_s = 0.01;
  b.dt_s = 0.02;
  a.omega_S = a.f_S = b.omega_S = b.f_S =
      std::vector<Eigen::Vector3d>(100, Eigen::Vector3d::Zero());
  EXPECT_THROW(identify_sensor({a, b}), std::invalid_argument);
  a.omega_S.resize(5);
  a.f_S.resize(5);
  EXPECT_THROW(identify_sensor({a}), std::invalid_argument);
  EXPECT_THROW(identify_sensor({}), std::invalid_argument);
}

// GIVEN an identification from a simulated record
// WHEN its Allan curves are written as CSV
// THEN there is a row per measured tau with 12 value columns after tau, and the fitted columns
// equal allan_model_adev of the stored fits.
TEST(Identify, GivenIdentificationWhenAllanCsvWrittenThenRowsMatchCurves) {
  Icm20602Params p = test::ideal_icm();
  set_terms(p.gyro, {1e-4, 0.0, 100.0, 0.0, Eigen::Vector3d::Zero()});
  set_terms(p.accel, {1e-3, 0.0, 100.0, 0.0, Eigen::Vector3d::Zero()});
  Icm20602Model m(p, 3);
  const SensorIdentification id = identify_sensor({rest_record(m, tilted(), 20.0, 10)});
  const std::string path = temp_path("allan.csv");
  write_allan_csv(id, path);
  std::FILE* f = std::fopen(path.c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string line;
  int comments = 0, rows = 0;
  bool header = false;
  while (io::read_line(f, line)) {
    if (line.rfind("#", 0) == 0) {
      ++comments;
      continue;
    }
    if (!header) {
      header = true;
      EXPECT_EQ(line.rfind("tau_s,gyro_x_rad_s,gyro_x_fit_rad_s,", 0), 0u);
      continue;
    }
    const auto cells = io::split_csv(line);
    ASSERT_EQ(cells.size(), 13u);
    const double tau = std::stod(cells[0]);
    EXPECT_NEAR(tau, id.gyro.allan[0][rows].tau_s, 1e-8 * tau);
    const double fit = std::stod(cells[2]);
    EXPECT_NEAR(fit, allan_model_adev(id.gyro.fit[0], tau), 1e-8 * fit);
    ++rows;
  }
  std::fclose(f);
  EXPECT_EQ(comments, 6);
  EXPECT_EQ(rows, static_cast<int>(id.gyro.allan[0].size()));
}

}  // namespace
}  // namespace armtwin::sim::sensors
