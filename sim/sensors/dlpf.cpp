#include "sim/sensors/dlpf.hpp"

#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>
#include <string>

namespace armtwin::sim::sensors {

DlpfSetting gyro_dlpf(int dlpf_cfg, int fchoice_b) {
  constexpr int64_t k1k = 1'000'000, k8k = 125'000;
  if ((fchoice_b & 1) != 0) return {0.0, k8k};
  if (fchoice_b == 2) return {3281.0, k8k};
  switch (dlpf_cfg & 7) {
    case 0:
      return {250.0, k8k};
    case 1:
      return {176.0, k1k};
    case 2:
      return {92.0, k1k};
    case 3:
      return {41.0, k1k};
    case 4:
      return {20.0, k1k};
    case 5:
      return {10.0, k1k};
    case 6:
      return {5.0, k1k};
    default:
      return {3281.0, k8k};
  }
}

DlpfSetting accel_dlpf(int a_dlpf_cfg, int accel_fchoice_b) {
  constexpr int64_t k1k = 1'000'000, k4k = 250'000;
  if (accel_fchoice_b != 0) return {1046.0, k4k};
  switch (a_dlpf_cfg & 7) {
    case 0:
    case 1:
      return {218.1, k1k};
    case 2:
      return {99.0, k1k};
    case 3:
      return {44.8, k1k};
    case 4:
      return {21.2, k1k};
    case 5:
      return {10.2, k1k};
    case 6:
      return {5.1, k1k};
    default:
      return {420.0, k1k};
  }
}

BiquadCoeffs butterworth_lowpass(double fc_Hz, double fs_Hz) {
  BiquadCoeffs c;
  if (fc_Hz <= 0.0) return c;
  if (fc_Hz >= 0.5 * fs_Hz) {
    throw std::invalid_argument("butterworth_lowpass: cut-off " + std::to_string(fc_Hz) +
                                " Hz is not below Nyquist of " + std::to_string(fs_Hz) + " Hz");
  }
  // Pre-warped analogue prototype s^2 + sqrt2 s + 1, mapped by s = (1 - z^-1) / (K (1 + z^-1)).
  const double K = std::tan(std::numbers::pi * fc_Hz / fs_Hz);
  const double K2 = K * K;
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * K + K2);
  c.b0 = K2 * norm;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (K2 - 1.0) * norm;
  c.a2 = (1.0 - std::numbers::sqrt2 * K + K2) * norm;
  c.pass_through = false;
  return c;
}

double biquad_gain(const BiquadCoeffs& c, double f_Hz, double fs_Hz) {
  if (c.pass_through) return 1.0;
  const std::complex<double> z1 = std::polar(1.0, -2.0 * std::numbers::pi * f_Hz / fs_Hz);
  const std::complex<double> z2 = z1 * z1;
  return std::abs((c.b0 + c.b1 * z1 + c.b2 * z2) / (1.0 + c.a1 * z1 + c.a2 * z2));
}

}  // namespace armtwin::sim::sensors
