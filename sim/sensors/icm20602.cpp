#include "sim/sensors/icm20602.hpp"

#include "sim/sensors/noise.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace armtwin::sim::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMilliG = 1e-3 * kStandardGravity;
constexpr double kMicroG = 1e-6 * kStandardGravity;

Eigen::Vector3d normal3(Rng& r) {
  const double a = r.normal();
  const double b = r.normal();
  const double c = r.normal();
  return {a, b, c};
}

Eigen::Matrix3d off_diagonal_normal(Rng& r, double sigma) {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (i != j) m(i, j) = sigma * r.normal();
  return m;
}

Eigen::Matrix3d off_diagonal(const Eigen::Matrix3d& m) {
  Eigen::Matrix3d o = m;
  o.diagonal().setZero();
  return o;
}

uint64_t sub_seed(uint64_t seed, IcmTerm t) {
  return derive_seed(seed, kIcmChipId, static_cast<uint64_t>(t));
}

// Per-chip constants of one path; each from its own stream so switching one off changes no other.
InertialChipDraws draw_chip(const InertialErrorParams& e, uint64_t seed, IcmTerm turn_on,
                            IcmTerm scale, IcmTerm mis, IcmTerm btc, IcmTerm stc) {
  InertialChipDraws d;
  Rng r;
  r.reseed(sub_seed(seed, turn_on));
  d.turn_on_bias = e.turn_on_bias_sigma * normal3(r);
  r.reseed(sub_seed(seed, scale));
  d.scale_error = e.scale_error_sigma * normal3(r);
  r.reseed(sub_seed(seed, mis));
  d.misalignment = off_diagonal_normal(r, e.misalignment_sigma);
  r.reseed(sub_seed(seed, btc));
  d.bias_tempco = e.bias_tempco_sigma * normal3(r);
  r.reseed(sub_seed(seed, stc));
  d.scale_tempco = e.scale_tempco_sigma * normal3(r);
  return d;
}

int64_t first_tick_at_or_after(int64_t t_ns, int64_t period) {
  int64_t k = t_ns / period;
  if (k * period < t_ns) ++k;
  return k * period;
}

int64_t first_tick_after(int64_t t_ns, int64_t period) {
  return (t_ns / period + 1) * period;
}

int16_t to_counts(double v, double lsb) {
  const double c = std::nearbyint(v * lsb);  // round half to even (the default FP rounding mode)
  return static_cast<int16_t>(std::clamp(c, -32768.0, 32767.0));
}

}  // namespace

double TemperatureProfile::at(double t_s) const {
  double T = start_C + ramp_K_per_s * t_s;
  if (warmup_K != 0.0 && warmup_tau_s > 0.0) T += warmup_K * (1.0 - std::exp(-t_s / warmup_tau_s));
  return T;
}

InertialErrorParams icm20602_gyro_defaults() {
  InertialErrorParams e;
  e.noise_density = 0.004 * kDeg;                  // 0.004 dps/sqrtHz (datasheet front page)
  e.turn_on_bias_sigma = 0.5 * kDeg;               // +-1 dps zero-rate offset taken as 2 sigma
  e.bias_instability_sigma = 5.0 / 3600.0 * kDeg;  // 5 deg/h (typical consumer MEMS)
  e.bias_instability_tau_s = 100.0;
  e.random_walk = 1.0e-5;             // rad/s^2/sqrtHz (typical consumer MEMS)
  e.scale_error_sigma = 0.005;        // +-1 % sensitivity tolerance taken as 2 sigma
  e.misalignment_sigma = 0.01;        // +-2 % cross-axis taken as 2 sigma
  e.bias_tempco_sigma = 0.01 * kDeg;  // 0.01 dps/K zero-rate drift
  e.scale_tempco_sigma = 2e-4;        // 0.02 %/K
  return e;
}

InertialErrorParams icm20602_accel_defaults() {
  InertialErrorParams e;
  e.noise_density = 100.0 * kMicroG;          // 100 ug/sqrtHz (datasheet front page)
  e.turn_on_bias_sigma = 25.0 * kMilliG;      // typical InvenSense +-25..60 mg zero-g offset
  e.bias_instability_sigma = 0.04 * kMilliG;  // 40 ug (typical consumer MEMS)
  e.bias_instability_tau_s = 100.0;
  e.random_walk = 1.0e-4;               // m/s^3/sqrtHz (typical consumer MEMS)
  e.scale_error_sigma = 0.01;           // 1 %
  e.misalignment_sigma = 0.01;          // +-2 % cross-axis taken as 2 sigma
  e.bias_tempco_sigma = 0.5 * kMilliG;  // 0.5 mg/K
  e.scale_tempco_sigma = 2e-4;          // 0.02 %/K
  return e;
}

Icm20602Params::Icm20602Params() {
  gyro_g_sensitivity_sigma = 0.05 * kDeg / kStandardGravity;  // 0.05 dps/g per element
}

double gyro_lsb_per_rad_s(int fs_sel) {
  static constexpr double kLsbPerDps[4] = {131.0, 65.5, 32.8, 16.4};
  return kLsbPerDps[fs_sel & 3] / kDeg;
}

double accel_lsb_per_m_s2(int fs_sel) {
  static constexpr double kLsbPerG[4] = {16384.0, 8192.0, 4096.0, 2048.0};
  return kLsbPerG[fs_sel & 3] / kStandardGravity;
}

Icm20602Model::Icm20602Model(const Icm20602Params& p, uint64_t seed) : p_(p) {
  gyro_draws_ =
      draw_chip(p.gyro, seed, IcmTerm::kGyroTurnOn, IcmTerm::kGyroScale, IcmTerm::kGyroMisalignment,
                IcmTerm::kGyroBiasTempco, IcmTerm::kGyroScaleTempco);
  accel_draws_ =
      draw_chip(p.accel, seed, IcmTerm::kAccelTurnOn, IcmTerm::kAccelScale,
                IcmTerm::kAccelMisalignment, IcmTerm::kAccelBiasTempco, IcmTerm::kAccelScaleTempco);
  {
    Rng r(sub_seed(seed, IcmTerm::kGyroGSensitivity));
    g_sens_ = p.gyro_g_sensitivity;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) g_sens_(i, j) += p.gyro_g_sensitivity_sigma * r.normal();
  }
  auto init_path = [&](const InertialErrorParams& e, InertialPathState& s, IcmTerm w, IcmTerm gm,
                       IcmTerm rw) {
    s.rng_white.reseed(sub_seed(seed, w));
    s.rng_gm.reseed(sub_seed(seed, gm));
    s.rng_rw.reseed(sub_seed(seed, rw));
    // Start the Gauss-Markov bias in its stationary distribution (a chip that has been on).
    s.b_gm = e.bias_instability_sigma * normal3(s.rng_gm);
  };
  init_path(p.gyro, state_.gyro, IcmTerm::kGyroWhite, IcmTerm::kGyroGaussMarkov,
            IcmTerm::kGyroRandomWalk);
  init_path(p.accel, state_.accel, IcmTerm::kAccelWhite, IcmTerm::kAccelGaussMarkov,
            IcmTerm::kAccelRandomWalk);
  state_.temp_C = p.temperature.at(0.0);
  configure(p.config);
}

void Icm20602Model::derive_path(const InertialErrorParams& e, const InertialChipDraws& d,
                                const DlpfSetting& f, PathCoeffs& c) const {
  c.period_ns = f.period_ns;
  const double dt = static_cast<double>(f.period_ns) * 1e-9;
  c.white_sigma = white_noise_sigma(e.noise_density, dt);
  const GaussMarkovCoeffs gm =
      gauss_markov_coeffs(e.bias_instability_sigma, e.bias_instability_tau_s, dt);
  c.gm_phi = gm.phi;
  c.gm_drive = gm.drive;
  c.rw_drive = random_walk_drive(e.random_walk, dt);
  c.filter = e.enable.dlpf
                 ? butterworth_lowpass(f.bandwidth_Hz, 1e9 / static_cast<double>(f.period_ns))
                 : BiquadCoeffs{};
  set_temperature_terms(e, d, state_.temp_C, c);
}

void Icm20602Model::set_temperature_terms(const InertialErrorParams& e, const InertialChipDraws& d,
                                          double temp_C, PathCoeffs& c) {
  const double dT = e.enable.temperature ? temp_C - kIcmReferenceTemperatureC : 0.0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  if (e.enable.scale_factor) s += e.scale_error + d.scale_error;
  if (e.enable.temperature) s += (e.scale_tempco + d.scale_tempco) * dT;
  Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
  if (e.enable.misalignment) M += off_diagonal(e.misalignment) + d.misalignment;
  c.A = (Eigen::Vector3d::Ones() + s).asDiagonal() * M;
  c.b_static.setZero();
  if (e.enable.bias) c.b_static += e.bias;
  if (e.enable.turn_on_bias) c.b_static += d.turn_on_bias;
  if (e.enable.temperature) c.b_static += (e.bias_tempco + d.bias_tempco) * dT;
}

void Icm20602Model::configure(const Icm20602Config& c) {
  state_.config = c;
  state_.config.smplrt_div &= 0xFF;
  derive_path(p_.gyro, gyro_draws_, gyro_dlpf(c.dlpf_cfg, c.gyro_fchoice_b), gyro_path_);
  derive_path(p_.accel, accel_draws_, accel_dlpf(c.a_dlpf_cfg, c.accel_fchoice_b), accel_path_);
  gyro_lsb_ = gyro_lsb_per_rad_s(c.gyro_fs_sel);
  accel_lsb_ = accel_lsb_per_m_s2(c.accel_fs_sel);
  // SMPLRT_DIV only acts when the gyro path runs at 1 kHz (DLPF_CFG 1..6, FCHOICE_B = 0).
  odr_period_ns_ = gyro_path_.period_ns == 1'000'000 ? 1'000'000LL * (1 + state_.config.smplrt_div)
                                                     : gyro_path_.period_ns;
  if (state_.started) {
    state_.gyro.next_tick_ns = first_tick_after(state_.t_last_ns, gyro_path_.period_ns);
    state_.accel.next_tick_ns = first_tick_after(state_.t_last_ns, accel_path_.period_ns);
    state_.next_odr_ns = first_tick_after(state_.t_last_ns, odr_period_ns_);
  }
}

void Icm20602Model::update_temperature(double temp_C) {
  state_.temp_C = temp_C;
  set_temperature_terms(p_.gyro, gyro_draws_, temp_C, gyro_path_);
  set_temperature_terms(p_.accel, accel_draws_, temp_C, accel_path_);
}

Eigen::Vector3d Icm20602Model::step_path(const InertialErrorParams& e, const PathCoeffs& c,
                                         InertialPathState& s, const Eigen::Vector3d& x) {
  if (e.enable.bias_instability) {
    for (int i = 0; i < 3; ++i) s.b_gm[i] = c.gm_phi * s.b_gm[i] + c.gm_drive * s.rng_gm.normal();
  }
  if (e.enable.random_walk) {
    for (int i = 0; i < 3; ++i) s.b_rw[i] += c.rw_drive * s.rng_rw.normal();
  }
  if (e.enable.white_noise) {
    for (int i = 0; i < 3; ++i) s.white[i] = c.white_sigma * s.rng_white.normal();
  }
  Eigen::Vector3d y = c.A * x + c.b_static + s.white;
  if (e.enable.bias_instability) y += s.b_gm;
  if (e.enable.random_walk) y += s.b_rw;
  if (!s.primed) {
    for (int i = 0; i < 3; ++i) s.filter[i] = biquad_steady(c.filter, y[i]);
    s.primed = true;
  }
  for (int i = 0; i < 3; ++i) s.out[i] = biquad_step(c.filter, s.filter[i], y[i]);
  return s.out;
}

Eigen::Vector3d Icm20602Model::step_gyro(const Eigen::Vector3d& omega_S,
                                         const Eigen::Vector3d& f_S) {
  if (p_.enable_gyro_g_sensitivity) {
    return step_path(p_.gyro, gyro_path_, state_.gyro, omega_S + g_sens_ * f_S);
  }
  return step_path(p_.gyro, gyro_path_, state_.gyro, omega_S);
}

Eigen::Vector3d Icm20602Model::step_accel(const Eigen::Vector3d& f_S) {
  return step_path(p_.accel, accel_path_, state_.accel, f_S);
}

Icm20602Sample Icm20602Model::quantize(const Eigen::Vector3d& omega_S, const Eigen::Vector3d& f_S,
                                       double temp_C, int64_t t_ns) const {
  Icm20602Sample out;
  out.t_ns = t_ns;
  auto path = [](const InertialErrorParams& e, const Eigen::Vector3d& v, double lsb,
                 std::array<int16_t, 3>& counts, Eigen::Vector3d& phys) {
    for (int i = 0; i < 3; ++i) {
      counts[i] = to_counts(v[i], lsb);
      if (e.enable.quantization) {
        phys[i] = counts[i] / lsb;  // what the driver decodes
      } else if (e.enable.saturation) {
        phys[i] = std::clamp(v[i], -32768.0 / lsb, 32767.0 / lsb);
      } else {
        phys[i] = v[i];
      }
    }
  };
  path(p_.gyro, omega_S, gyro_lsb_, out.gyro_counts, out.omega_S);
  path(p_.accel, f_S, accel_lsb_, out.accel_counts, out.f_S);
  out.temp_C = temp_C;
  out.temp_counts = to_counts(temp_C - kIcmReferenceTemperatureC, kIcmTempLsbPerK);
  return out;
}

void Icm20602Model::latch(int64_t t_ns) {
  state_.latest = quantize(state_.gyro.out, state_.accel.out, state_.temp_C, t_ns);
  ++state_.sample_count;
}

int Icm20602Model::advance(const NodeTruth& truth, int64_t t_ns) {
  if (!state_.started) {
    state_.started = true;
    state_.t_last_ns = t_ns;
    state_.omega_last_S = truth.omega_S;
    state_.f_last_S = truth.f_S;
    state_.gyro.next_tick_ns = first_tick_at_or_after(t_ns, gyro_path_.period_ns);
    state_.accel.next_tick_ns = first_tick_at_or_after(t_ns, accel_path_.period_ns);
    state_.next_odr_ns = first_tick_at_or_after(t_ns, odr_period_ns_);
  } else if (t_ns < state_.t_last_ns) {
    throw std::invalid_argument("Icm20602Model::advance: time went backwards to " +
                                std::to_string(t_ns) + " ns");
  }
  // Temperature changes slowly: evaluated once per call, at its end time.
  const double temp_C = p_.temperature.at(static_cast<double>(t_ns) * 1e-9);
  if (temp_C != state_.temp_C) update_temperature(temp_C);

  const int64_t t0 = state_.t_last_ns;
  const double span = static_cast<double>(t_ns - t0);
  auto lerp = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                  int64_t t) -> Eigen::Vector3d {
    if (span <= 0.0) return b;
    const double u = static_cast<double>(t - t0) / span;
    return a + u * (b - a);
  };
  int produced = 0;
  for (;;) {
    const int64_t tn =
        std::min({state_.gyro.next_tick_ns, state_.accel.next_tick_ns, state_.next_odr_ns});
    if (tn > t_ns) break;
    if (state_.gyro.next_tick_ns == tn) {
      step_gyro(lerp(state_.omega_last_S, truth.omega_S, tn), lerp(state_.f_last_S, truth.f_S, tn));
      state_.gyro.next_tick_ns += gyro_path_.period_ns;
    }
    if (state_.accel.next_tick_ns == tn) {
      step_accel(lerp(state_.f_last_S, truth.f_S, tn));
      state_.accel.next_tick_ns += accel_path_.period_ns;
    }
    if (state_.next_odr_ns == tn) {
      latch(tn);
      ++produced;
      state_.next_odr_ns += odr_period_ns_;
    }
  }
  state_.t_last_ns = t_ns;
  state_.omega_last_S = truth.omega_S;
  state_.f_last_S = truth.f_S;
  return produced;
}

void Icm20602Model::set_state(const Icm20602State& s) {
  configure(s.config);  // coefficients of the saved configuration; then the saved state itself
  state_ = s;
  update_temperature(s.temp_C);
}

}  // namespace armtwin::sim::sensors
