// The ICM-20602's digital low-pass filters, as selected by CONFIG / GYRO_CONFIG / ACCEL_CONFIG2.
//
// The datasheet gives only the -3 dB bandwidth (and a delay) per setting. We model each as a
// 2nd-order Butterworth low-pass, designed by the bilinear transform with the cut-off pre-warped so
// that the digital filter's -3 dB point is exactly the table's bandwidth at the setting's internal
// rate. 2nd order is the lowest order whose roll-off looks like the chip's measured responses
// (1st order leaks too much noise above the bandwidth); unity DC gain keeps the noise density flat
// in the pass band, so white noise added at the internal rate and then filtered has the configured
// density at low frequency and a bandwidth-limited per-sample variance, as the chip does.
#pragma once

#include <cstdint>

namespace armtwin::sim::sensors {

struct DlpfSetting {
  double bandwidth_Hz = 0.0;  // -3 dB frequency; 0 means no filter (unfiltered path)
  int64_t period_ns = 0;      // internal sample period of this path [ns]
};

// Gyro (and temperature) path: DLPF_CFG = CONFIG[2:0], FCHOICE_B = GYRO_CONFIG[1:0].
// FCHOICE_B != 0 selects the chip's 32 kHz paths; we run them at 8 kHz (truth has nothing above
// 500 Hz anyway): FCHOICE_B = x1 -> unfiltered, 10 -> 3281 Hz.
DlpfSetting gyro_dlpf(int dlpf_cfg, int fchoice_b);
// Accel path: A_DLPF_CFG = ACCEL_CONFIG2[2:0], ACCEL_FCHOICE_B = ACCEL_CONFIG2[3].
DlpfSetting accel_dlpf(int a_dlpf_cfg, int accel_fchoice_b);

// Biquad coefficients, direct form II transposed: y = b0 x + z1; z1 = b1 x - a1 y + z2;
// z2 = b2 x - a2 y.
struct BiquadCoeffs {
  double b0 = 1.0, b1 = 0.0, b2 = 0.0, a1 = 0.0, a2 = 0.0;
  bool pass_through = true;
};
struct BiquadState {
  double z1 = 0.0, z2 = 0.0;
  bool operator==(const BiquadState&) const = default;
};

// 2nd-order Butterworth low-pass with -3 dB at fc_Hz when sampled at fs_Hz (fc_Hz <= 0:
// pass-through).
BiquadCoeffs butterworth_lowpass(double fc_Hz, double fs_Hz);

inline double biquad_step(const BiquadCoeffs& c, BiquadState& s, double x) {
  if (c.pass_through) return x;
  const double y = c.b0 * x + s.z1;
  s.z1 = c.b1 * x - c.a1 * y + s.z2;
  s.z2 = c.b2 * x - c.a2 * y;
  return y;
}

// The state that a constant input x has produced forever (output x, no start-up transient).
inline BiquadState biquad_steady(const BiquadCoeffs& c, double x) {
  BiquadState s;
  s.z2 = (c.b2 - c.a2) * x;
  s.z1 = (1.0 - c.b0) * x;
  return s;
}

// |H(e^{j 2 pi f / fs})| of the filter, for documentation and tests.
double biquad_gain(const BiquadCoeffs& c, double f_Hz, double fs_Hz);

}  // namespace armtwin::sim::sensors
