// Noise identification from simulated static records: the Allan deviation of the model's output
// must show the configured white noise (slope -1/2), bias random walk (slope +1/2) and
// Gauss-Markov bias instability, and the Gauss-Markov process must not depend on the sample rate.
#include "sim/sensors/noise.hpp"
#include "sim/sensors/allan.hpp"
#include "sim/sensors/dlpf.hpp"
#include "sim/sensors/icm20602.hpp"
#include "tests/sim/sensors/test_util.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <vector>

namespace armtwin::sim::sensors {
namespace {

// Static record of the three axes at 1 kHz (DLPF_CFG 1, ODR 1 kHz), physical value without
// quantization.
std::array<std::vector<double>, 3> static_record3(Icm20602Model& m, int n, bool gyro) {
  NodeTruth truth;
  truth.f_S = {0.0, 0.0, kStandardGravity};
  std::array<std::vector<double>, 3> y;
  for (auto& v : y) v.reserve(static_cast<size_t>(n));
  for (int k = 0; k < n; ++k) {
    m.advance(truth, static_cast<int64_t>(k) * 1'000'000);
    const Eigen::Vector3d v =
        gyro ? m.latest().omega_S : Eigen::Vector3d(m.latest().f_S - truth.f_S);
    for (int i = 0; i < 3; ++i) y[i].push_back(v[i]);
  }
  return y;
}
std::vector<double> static_record(Icm20602Model& m, int n, bool gyro, int axis) {
  return static_record3(m, n, gyro)[axis];
}

// Allan deviation with the variances of the three (independent) axes averaged.
std::vector<AllanPoint> mean_allan_deviation(const std::array<std::vector<double>, 3>& y3) {
  const auto clusters = log_spaced_clusters(static_cast<int>(y3[0].size()), 10);
  std::vector<AllanPoint> ad = allan_deviation(y3[0], 1e-3, clusters);
  for (auto& a : ad) a.adev = a.adev * a.adev / 3.0;
  for (int axis = 1; axis < 3; ++axis) {
    const auto more = allan_deviation(y3[axis], 1e-3, clusters);
    for (size_t i = 0; i < ad.size(); ++i) ad[i].adev += more[i].adev * more[i].adev / 3.0;
  }
  for (auto& a : ad) a.adev = std::sqrt(a.adev);
  return ad;
}

double gm_adev(double sigma, double T, double tau) {
  const double x = tau / T;
  return sigma / x * std::sqrt(2.0 * x - 3.0 + 4.0 * std::exp(-x) - std::exp(-2.0 * x));
}

// Only the listed terms on; quantization off so the record is the continuous value.
Icm20602Params only(std::function<void(InertialErrorParams&)> on) {
  Icm20602Params p = test::ideal_icm();
  p.gyro.enable.dlpf = p.accel.enable.dlpf = true;
  on(p.gyro);
  on(p.accel);
  return p;
}

// GIVEN white noise only (datasheet densities) WHEN the Allan deviation of 200 s at 1 kHz is
// taken THEN over tau = 0.05..2 s its log-log slope is -1/2 +- 0.05 and ADEV*sqrt(tau)
// (the density) is within 10 % of the configured value, for the gyro and the accelerometer.
TEST(IcmNoise, GivenWhiteNoiseOnlyWhenAllanDeviationThenSlopeMinusHalfAndDensityWithin10Percent) {
  Icm20602Params p = only([](InertialErrorParams& e) { e.enable.white_noise = true; });
  for (bool gyro : {true, false}) {
    Icm20602Model m(p, 11);
    const double N = gyro ? p.gyro.noise_density : p.accel.noise_density;
    const auto y = static_record(m, 200'000, gyro, 0);
    const auto ad = allan_deviation(y, 1e-3, log_spaced_clusters(static_cast<int>(y.size()), 10));
    std::vector<std::pair<double, double>> pts;
    double n_est = 0.0;
    for (const auto& a : ad) {
      if (a.tau_s < 0.05 || a.tau_s > 2.0) continue;
      pts.emplace_back(a.tau_s, a.adev);
      n_est += a.adev * std::sqrt(a.tau_s);
    }
    n_est /= static_cast<double>(pts.size());
    EXPECT_NEAR(test::loglog_slope(pts), -0.5, 0.05) << (gyro ? "gyro" : "accel");
    EXPECT_NEAR(n_est / N, 1.0, 0.10) << (gyro ? "gyro" : "accel");
  }
}

// GIVEN bias random walk only WHEN the Allan deviation of 1000 s is taken THEN over tau = 1..30 s
// the slope is +1/2 +- 0.1 and K = ADEV*sqrt(3/tau), averaged over the three axes, is within 15 %.
TEST(IcmNoise,
     GivenRandomWalkOnlyWhenAllanDeviationThenSlopePlusHalfAndCoefficientWithin15Percent) {
  Icm20602Params p = only([](InertialErrorParams& e) { e.enable.random_walk = true; });
  for (bool gyro : {true, false}) {
    const double K = gyro ? p.gyro.random_walk : p.accel.random_walk;
    double k_sum = 0.0, slope_sum = 0.0;
    Icm20602Model m(p, 21);
    const auto y3 = static_record3(m, 1'000'000, gyro);
    for (int axis = 0; axis < 3; ++axis) {
      const auto& y = y3[axis];
      const auto ad = allan_deviation(y, 1e-3, log_spaced_clusters(static_cast<int>(y.size()), 10));
      std::vector<std::pair<double, double>> pts;
      double k_axis = 0.0;
      for (const auto& a : ad) {
        if (a.tau_s < 1.0 || a.tau_s > 30.0) continue;
        pts.emplace_back(a.tau_s, a.adev);
        k_axis += a.adev * std::sqrt(3.0 / a.tau_s);
      }
      k_sum += k_axis / static_cast<double>(pts.size());
      slope_sum += test::loglog_slope(pts);
    }
    EXPECT_NEAR(slope_sum / 3.0, 0.5, 0.1) << (gyro ? "gyro" : "accel");
    EXPECT_NEAR(k_sum / 3.0 / K, 1.0, 0.15) << (gyro ? "gyro" : "accel");
  }
}

// GIVEN a Gauss-Markov bias only (sigma, T = 0.5 s) WHEN the Allan deviation of 300 s (three axes
// averaged) is taken THEN it follows the analytic first-order Markov curve (independently derived:
// AVAR = sigma^2/x^2 (2x - 3 + 4e^-x - e^-2x), x = tau/T) within 15 % for tau = 0.05..3 s, and its
// peak (where bias instability is read off) is within 10 % of the analytic peak.
TEST(IcmNoise, GivenGaussMarkovOnlyWhenAllanDeviationThenMatchesAnalyticCurve) {
  Icm20602Params p = only([](InertialErrorParams& e) {
    e.enable.bias_instability = true;
    e.bias_instability_tau_s = 0.5;
  });
  p.gyro.bias_instability_sigma = 0.01;
  Icm20602Model m(p, 31);
  const auto ad = mean_allan_deviation(static_record3(m, 300'000, true));
  double peak_sim = 0.0, peak_ref = 0.0;
  for (const auto& a : ad) {
    if (a.tau_s < 0.05 || a.tau_s > 3.0) continue;
    const double ref = gm_adev(0.01, 0.5, a.tau_s);
    EXPECT_NEAR(a.adev / ref, 1.0, 0.15) << "tau " << a.tau_s;
    peak_sim = std::max(peak_sim, a.adev);
    peak_ref = std::max(peak_ref, ref);
  }
  EXPECT_NEAR(peak_sim / peak_ref, 1.0, 0.10);
}

// GIVEN the datasheet-default white noise, bias instability and random walk of the gyro together
// WHEN the Allan deviation of 600 s (three axes averaged) is taken THEN the floor (minimum over
// tau <= 60 s) is within 15 % of the minimum
// of the analytic sum N^2/tau + K^2 tau/3 + GM(tau), and the density read at tau = 0.1 s is within
// 10 % of N. Reports the bias-instability figure B = floor / 0.664.
TEST(IcmNoise, GivenDefaultGyroNoiseWhenAllanDeviationThenFloorMatchesAnalyticSum) {
  Icm20602Params p = only([](InertialErrorParams& e) {
    e.enable.white_noise = e.enable.bias_instability = e.enable.random_walk = true;
  });
  const auto& g = p.gyro;
  Icm20602Model m(p, 41);
  const auto ad = mean_allan_deviation(static_record3(m, 600'000, true));
  double floor_sim = 1e9, floor_ref = 1e9, n_at_01 = 0.0;
  for (const auto& a : ad) {
    const double t = a.tau_s;
    const double gm = gm_adev(g.bias_instability_sigma, g.bias_instability_tau_s, t);
    const double ref = std::sqrt(g.noise_density * g.noise_density / t +
                                 g.random_walk * g.random_walk * t / 3.0 + gm * gm);
    if (t >= 0.05 && t <= 60.0) {  // up to a tenth of the record
      floor_sim = std::min(floor_sim, a.adev);
      floor_ref = std::min(floor_ref, ref);
    }
    if (std::abs(std::log(t / 0.1)) < 0.12) n_at_01 = a.adev * std::sqrt(t);
  }
  EXPECT_NEAR(floor_sim / floor_ref, 1.0, 0.15);
  EXPECT_NEAR(n_at_01 / g.noise_density, 1.0, 0.10);
  RecordProperty("bias_instability_deg_per_h",
                 std::to_string(floor_sim / 0.664 * 180.0 / M_PI * 3600.0));
}

// GIVEN white noise only at DLPF_CFG 1 (176 Hz at 1 kHz) WHEN 200k static samples are taken THEN
// their per-sample std is N / sqrt(dt) * sqrt(sum h^2), h the filter's impulse response computed
// here by running the biquad on a unit impulse, within 3 % (the noise and filter are consistent:
// about 0.063 dps rms for the gyro at the datasheet density, not the unfiltered 0.126 dps).
TEST(IcmNoise, GivenWhiteNoiseThroughDlpfWhenSampledThenPerSampleStdMatchesNoiseBandwidth) {
  Icm20602Params p = only([](InertialErrorParams& e) { e.enable.white_noise = true; });
  const BiquadCoeffs c = butterworth_lowpass(176.0, 1000.0);
  BiquadState st;
  double h2 = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double h = biquad_step(c, st, k == 0 ? 1.0 : 0.0);
    h2 += h * h;
  }
  Icm20602Model m(p, 13);
  const auto y = static_record(m, 200'000, true, 0);
  double s2 = 0.0;
  for (double v : y) s2 += v * v;
  const double expect = p.gyro.noise_density / std::sqrt(1e-3) * std::sqrt(h2);
  EXPECT_NEAR(std::sqrt(s2 / static_cast<double>(y.size())) / expect, 1.0, 0.03);
}

// GIVEN a Gauss-Markov process (sigma = 1, tau = 0.05 s) WHEN run for 100 s at 10 kHz, 1 kHz and
// 100 Hz THEN its variance is 1 within 10 % and its autocorrelation at lag tau is e^-1 +- 0.05 at
// every rate (the discretisation is exact, so nothing depends on dt).
TEST(GaussMarkov, GivenDifferentSampleRatesWhenRunThenSteadyStateVarianceIsTheSame) {
  for (double dt : {1e-4, 1e-3, 1e-2}) {
    const GaussMarkovCoeffs c = gauss_markov_coeffs(1.0, 0.05, dt);
    Rng r(5);
    const int n = static_cast<int>(100.0 / dt);
    const int lag = static_cast<int>(std::lround(0.05 / dt));
    std::vector<double> b(static_cast<size_t>(n));
    double x = r.normal();  // stationary start
    for (int k = 0; k < n; ++k) b[static_cast<size_t>(k)] = x = c.step(x, r.normal());
    double s2 = 0.0, sl = 0.0;
    for (int k = 0; k < n; ++k) s2 += b[static_cast<size_t>(k)] * b[static_cast<size_t>(k)];
    for (int k = 0; k + lag < n; ++k)
      sl += b[static_cast<size_t>(k)] * b[static_cast<size_t>(k + lag)];
    const double var = s2 / n;
    EXPECT_NEAR(var, 1.0, 0.10) << "dt " << dt;
    EXPECT_NEAR(sl / (n - lag) / var, std::exp(-1.0), 0.05) << "dt " << dt;
  }
}

// GIVEN the chip model with only bias instability on WHEN its gyro path runs at 1 kHz
// (DLPF_CFG 1) and at 8 kHz (DLPF_CFG 0) THEN the bias variance over 100 s is sigma^2 within 10 %
// in both (the model uses the exact discretisation at its internal rate).
TEST(GaussMarkov, GivenChipAtOneAndEightKilohertzWhenRunThenBiasVarianceIsSigmaSquared) {
  for (int dlpf : {1, 0}) {
    Icm20602Params p = test::ideal_icm();
    p.gyro.enable.bias_instability = true;
    p.gyro.bias_instability_sigma = 0.02;
    p.gyro.bias_instability_tau_s = 0.05;
    p.config.dlpf_cfg = dlpf;
    Icm20602Model m(p, 9);
    NodeTruth truth;
    double s2 = 0.0;
    int n = 0;
    for (int k = 0; k < 100'000; ++k) {
      m.advance(truth, static_cast<int64_t>(k) * 1'000'000);
      s2 += m.state().gyro.b_gm[0] * m.state().gyro.b_gm[0];
      ++n;
    }
    EXPECT_NEAR(s2 / n / (0.02 * 0.02), 1.0, 0.10) << "DLPF_CFG " << dlpf;
  }
}

}  // namespace
}  // namespace armtwin::sim::sensors
