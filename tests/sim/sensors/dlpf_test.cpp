// The DLPF -3 dB frequency, measured by feeding sines through the whole model (all errors off),
// against the datasheet table (sensors.md), within 10 %.
#include "sim/sensors/dlpf.hpp"
#include "sim/sensors/icm20602.hpp"
#include "tests/sim/sensors/test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace armtwin::sim::sensors {
namespace {

// Gain of the model at frequency f: drive omega_x (or f_x) = sin(2 pi f t) at the path's internal
// rate, skip the settling, fit a sine at f to the output samples taken on that path's ticks.
double measured_gain(const Icm20602Config& cfg, bool gyro, double f_Hz) {
  Icm20602Params p = test::ideal_icm();
  p.gyro.enable.dlpf = p.accel.enable.dlpf = true;
  p.config = cfg;
  Icm20602Model m(p, 1);
  const int64_t period = gyro ? m.gyro_period_ns() : m.accel_period_ns();
  const double fs = 1e9 / static_cast<double>(period);
  const DlpfSetting d = gyro ? gyro_dlpf(cfg.dlpf_cfg, cfg.gyro_fchoice_b)
                             : accel_dlpf(cfg.a_dlpf_cfg, cfg.accel_fchoice_b);
  const int settle = static_cast<int>(fs * 8.0 / d.bandwidth_Hz) + 10;
  const int cycles = 20;
  const int n = settle + static_cast<int>(fs * cycles / f_Hz);
  double sc = 0, ss = 0, cc = 0, ys = 0, yc = 0;
  NodeTruth t;
  for (int k = 0; k <= n; ++k) {
    const int64_t t_ns = k * period;
    const double ph = 2.0 * std::numbers::pi * f_Hz * static_cast<double>(t_ns) * 1e-9;
    t.omega_S = {std::sin(ph), 0, 0};
    t.f_S = {std::sin(ph), 0, 0};
    m.advance(t, t_ns);
    if (k < settle || m.latest().t_ns != t_ns) continue;
    const double y = gyro ? m.latest().omega_S[0] : m.latest().f_S[0];
    const double s = std::sin(ph), c = std::cos(ph);
    ss += s * s;
    cc += c * c;
    sc += s * c;
    ys += y * s;
    yc += y * c;
  }
  // Least squares y = A s + B c.
  const double det = ss * cc - sc * sc;
  const double A = (ys * cc - yc * sc) / det, B = (yc * ss - ys * sc) / det;
  return std::hypot(A, B);
}

// The frequency where the measured gain crosses 1/sqrt(2), by bisection on log f.
double measured_f3db(const Icm20602Config& cfg, bool gyro, double table_Hz, double fs) {
  double lo = 0.3 * table_Hz, hi = std::min(3.0 * table_Hz, 0.45 * fs);
  for (int i = 0; i < 14; ++i) {
    const double mid = std::sqrt(lo * hi);
    (measured_gain(cfg, gyro, mid) > std::sqrt(0.5) ? lo : hi) = mid;
  }
  return std::sqrt(lo * hi);
}

// GIVEN each DLPF_CFG 0..7 WHEN sines are fed at the gyro path's internal rate THEN the measured
// -3 dB frequency is within 10 % of the datasheet bandwidth.
TEST(IcmDlpf, GivenEachGyroDlpfCfgWhenSineSweptThenMinus3dBWithin10PercentOfTable) {
  const double table[8] = {250, 176, 92, 41, 20, 10, 5, 3281};
  for (int cfg = 0; cfg < 8; ++cfg) {
    Icm20602Config c;
    c.dlpf_cfg = cfg;
    const double fs = (cfg == 0 || cfg == 7) ? 8000.0 : 1000.0;
    EXPECT_NEAR(measured_f3db(c, true, table[cfg], fs) / table[cfg], 1.0, 0.10)
        << "DLPF_CFG " << cfg;
  }
}

// GIVEN each A_DLPF_CFG 0..7 and the 4 kHz bypass WHEN sines are fed THEN the measured -3 dB
// frequency is within 10 % of the datasheet bandwidth (the gyro runs at 8 kHz so every accel
// sample is seen).
TEST(IcmDlpf, GivenEachAccelDlpfCfgWhenSineSweptThenMinus3dBWithin10PercentOfTable) {
  const double table[8] = {218.1, 218.1, 99, 44.8, 21.2, 10.2, 5.1, 420};
  for (int cfg = 0; cfg <= 8; ++cfg) {
    Icm20602Config c;
    c.dlpf_cfg = 0;
    c.a_dlpf_cfg = cfg & 7;
    c.accel_fchoice_b = cfg == 8 ? 1 : 0;
    const double bw = cfg == 8 ? 1046.0 : table[cfg];
    const double fs = cfg == 8 ? 4000.0 : 1000.0;
    EXPECT_NEAR(measured_f3db(c, false, bw, fs) / bw, 1.0, 0.10) << "A_DLPF_CFG " << cfg;
  }
}

// GIVEN the designed biquad WHEN its gain is evaluated analytically THEN it is 1 at DC and
// 1/sqrt(2) at the table frequency (the pre-warped bilinear design).
TEST(IcmDlpf, GivenDesignedBiquadWhenGainEvaluatedThenUnityAtDcAndHalfPowerAtCutoff) {
  const BiquadCoeffs c = butterworth_lowpass(41.0, 1000.0);
  EXPECT_NEAR(biquad_gain(c, 0.0, 1000.0), 1.0, 1e-12);
  EXPECT_NEAR(biquad_gain(c, 41.0, 1000.0), std::sqrt(0.5), 1e-12);
}

}  // namespace
}  // namespace armtwin::sim::sensors
