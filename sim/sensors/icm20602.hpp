// TDK InvenSense ICM-20602 6-axis IMU model: every error term a parameter (unit, datasheet-based
// default, on/off switch), State kept apart from Params, raw int16 counts as the chip outputs them.
//
// Signal chain of one path (gyro: U = rad/s; accel: U = m/s^2), per axis, at the internal rate:
//   x_in     = truth interpolated linearly to the internal tick (omega_S or f_S)
//   y        = diag(1 + s + s_T (T - 25 C)) (I + M) x_in                scale, cross-axis
//            + b_fixed + b_turn_on + b_gm + b_rw + b_T (T - 25 C)       biases
//            + G f_S                                                    gyro only: g-sensitivity
//            + (noise_density / sqrt(dt)) w                              white noise, w ~ N(0,1)
//   out      = DLPF(y)                                                  2nd-order Butterworth
// and at each output-data-rate tick: counts = clamp(round(out * LSB_per_U), -32768, 32767).
#pragma once

#include "sim/sensors/dlpf.hpp"
#include "sim/sensors/random.hpp"
#include "sim/truth/truth_sample.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>

namespace armtwin::sim::sensors {

inline constexpr double kStandardGravity = 9.80665;  // the chip's "g" [m/s^2]

// Die temperature over time: start + ramp t + warmup (1 - exp(-t / warmup_tau)), t from t_ns = 0.
struct TemperatureProfile {
  double start_C = 25.0;       // die temperature at t = 0 [degC]
  double ramp_K_per_s = 0.0;   // linear drift [K/s]
  double warmup_K = 3.0;       // self-heating rise approached exponentially [K]
  double warmup_tau_s = 60.0;  // time constant of the warm-up [s]
  double at(double t_s) const;
};
inline constexpr double kIcmReferenceTemperatureC = 25.0;  // temperature terms are zero here [degC]

// Error terms of one inertial path. U is rad/s for the gyro and m/s^2 for the accelerometer.
// Per-chip random terms ("_sigma") are drawn once at power-on (construction), each from its own
// stream.
struct InertialErrorParams {
  double noise_density = 0.0;                      // white noise density [U/sqrt(Hz)]
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();  // fixed constant bias [U]
  double turn_on_bias_sigma = 0.0;                 // per-power-on random bias, 1 sigma per axis [U]
  double bias_instability_sigma = 0.0;             // Gauss-Markov steady-state std [U]
  double bias_instability_tau_s = 100.0;           // Gauss-Markov correlation time [s]
  double random_walk = 0.0;  // bias random walk density [U/s/sqrt(Hz)] = [U/sqrt(s)]
  Eigen::Vector3d scale_error = Eigen::Vector3d::Zero();  // fixed scale-factor error [fraction]
  double scale_error_sigma = 0.0;  // per-chip random scale-factor error, 1 sigma [fraction]
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Zero();  // fixed cross-axis, off-diag [fraction]
  double misalignment_sigma = 0.0;  // per-chip random cross-axis, each off-diagonal [fraction]
  Eigen::Vector3d bias_tempco = Eigen::Vector3d::Zero();  // fixed bias drift [U/K]
  double bias_tempco_sigma = 0.0;  // per-chip random bias drift, 1 sigma [U/K]
  Eigen::Vector3d scale_tempco = Eigen::Vector3d::Zero();  // fixed scale drift [1/K]
  double scale_tempco_sigma = 0.0;  // per-chip random scale drift, 1 sigma [1/K]

  struct Enable {  // switch each term off to attribute an error to its source
    bool white_noise = true;
    bool bias = true;  // the fixed constant bias
    bool turn_on_bias = true;
    bool bias_instability = true;
    bool random_walk = true;
    bool scale_factor = true;  // fixed and random scale error
    bool misalignment = true;  // fixed and random cross-axis
    bool temperature = true;   // bias and scale temperature drift
    bool dlpf = true;
    bool quantization = true;  // physical value = decoded counts (else the unrounded value)
    bool saturation = true;    // clamp at the selected full scale (counts are always int16)
  } enable;
};

// Datasheet-based defaults (docs/sensors.md gives the source of each figure).
InertialErrorParams icm20602_gyro_defaults();
InertialErrorParams icm20602_accel_defaults();

// What the configuration registers select (values of the register fields).
struct Icm20602Config {
  int dlpf_cfg = 1;         // CONFIG[2:0]: 1 -> gyro 176 Hz at 1 kHz
  int gyro_fchoice_b = 0;   // GYRO_CONFIG[1:0]
  int gyro_fs_sel = 3;      // GYRO_CONFIG[4:3]: 0..3 = +-250/500/1000/2000 dps
  int accel_fs_sel = 2;     // ACCEL_CONFIG[4:3]: 0..3 = +-2/4/8/16 g
  int a_dlpf_cfg = 1;       // ACCEL_CONFIG2[2:0]: 1 -> 218.1 Hz
  int accel_fchoice_b = 0;  // ACCEL_CONFIG2[3]: 1 -> 1046 Hz at 4 kHz
  int smplrt_div = 0;       // SMPLRT_DIV: ODR = 1 kHz / (1 + div) when the gyro runs at 1 kHz
  bool operator==(const Icm20602Config&) const = default;
};

struct Icm20602Params {
  InertialErrorParams gyro = icm20602_gyro_defaults();
  InertialErrorParams accel = icm20602_accel_defaults();
  // Gyro output per specific force: omega_err = G f_S [rad/s per m/s^2].
  Eigen::Matrix3d gyro_g_sensitivity = Eigen::Matrix3d::Zero();  // fixed part
  double gyro_g_sensitivity_sigma = 0.0;  // per-chip random, each of the 9 elements [rad/s/(m/s^2)]
  bool enable_gyro_g_sensitivity = true;
  TemperatureProfile temperature;
  // Used by a standalone Icm20602Model. The virtual chip starts from the register reset values
  // and follows what the driver writes.
  Icm20602Config config;
  uint8_t who_am_i = 0x12;    // WHO_AM_I value (override to test a wrong chip)
  double reset_time_s = 0.1;  // device unavailable after DEVICE_RESET [s]
  Icm20602Params();
};

// LSB per unit at a full-scale selection.
double gyro_lsb_per_rad_s(int fs_sel);  // 131 / 65.5 / 32.8 / 16.4 LSB/dps, in LSB/(rad/s)
double accel_lsb_per_m_s2(int fs_sel);  // 16384 / 8192 / 4096 / 2048 LSB/g, in LSB/(m/s^2)
inline constexpr double kIcmTempLsbPerK = 326.8;  // TEMP_OUT = (T - 25 C) * 326.8

// One output-data-rate sample: the registers' counts and the physical values they decode to.
struct Icm20602Sample {
  int64_t t_ns = 0;
  std::array<int16_t, 3> accel_counts{};
  int16_t temp_counts = 0;
  std::array<int16_t, 3> gyro_counts{};
  Eigen::Vector3d f_S = Eigen::Vector3d::Zero();      // accel [m/s^2]
  Eigen::Vector3d omega_S = Eigen::Vector3d::Zero();  // gyro [rad/s]
  double temp_C = 25.0;                               // die temperature [degC]
};

// Constants drawn once per power-on from their own streams.
struct InertialChipDraws {
  Eigen::Vector3d turn_on_bias = Eigen::Vector3d::Zero();  // [U]
  Eigen::Vector3d scale_error = Eigen::Vector3d::Zero();   // random part [fraction]
  Eigen::Matrix3d misalignment = Eigen::Matrix3d::Zero();  // random part, off-diagonal [fraction]
  Eigen::Vector3d bias_tempco = Eigen::Vector3d::Zero();   // random part [U/K]
  Eigen::Vector3d scale_tempco = Eigen::Vector3d::Zero();  // random part [1/K]
};

// Evolving state of one path.
struct InertialPathState {
  Eigen::Vector3d b_gm = Eigen::Vector3d::Zero();   // Gauss-Markov bias [U]
  Eigen::Vector3d b_rw = Eigen::Vector3d::Zero();   // random-walk bias [U]
  Eigen::Vector3d white = Eigen::Vector3d::Zero();  // last white-noise sample (for attribution) [U]
  Eigen::Vector3d out = Eigen::Vector3d::Zero();    // last filter output [U]
  std::array<BiquadState, 3> filter{};
  bool primed = false;  // filter state set from the first input
  Rng rng_white, rng_gm, rng_rw;
  int64_t next_tick_ns = 0;
};

struct Icm20602State {
  Icm20602Config config;  // what configure() last set (restored by set_state)
  InertialPathState gyro, accel;
  bool started = false;
  int64_t t_last_ns = 0;
  Eigen::Vector3d omega_last_S = Eigen::Vector3d::Zero();
  Eigen::Vector3d f_last_S = Eigen::Vector3d::Zero();
  int64_t next_odr_ns = 0;
  double temp_C = 25.0;
  Icm20602Sample latest;
  int64_t sample_count = 0;
};

// Stream ids (term part of derive_seed(seed, kIcmChipId, term)); never renumber.
enum class IcmTerm : uint64_t {
  kGyroWhite = 1,
  kGyroTurnOn,
  kGyroGaussMarkov,
  kGyroRandomWalk,
  kGyroScale,
  kGyroMisalignment,
  kGyroBiasTempco,
  kGyroScaleTempco,
  kGyroGSensitivity,
  kAccelWhite = 21,
  kAccelTurnOn,
  kAccelGaussMarkov,
  kAccelRandomWalk,
  kAccelScale,
  kAccelMisalignment,
  kAccelBiasTempco,
  kAccelScaleTempco,
};
inline constexpr uint64_t kIcmChipId = 0x20602;

class Icm20602Model {
 public:
  // `seed` is the node's seed (node_seed(scenario_seed, node)); every term derives its own stream.
  Icm20602Model(const Icm20602Params& p, uint64_t seed);

  // Changes range / filter / rate (what a register write does); biases and filter states carry on.
  void configure(const Icm20602Config& c);
  const Icm20602Config& config() const { return state_.config; }

  // Simulated time moves on to t_ns (non-decreasing) with the truth at t_ns. Runs every internal
  // tick in (t_last, t_ns] with the truth interpolated linearly between the previous call's truth
  // and this one (the first call runs the tick at t_ns, if on the grid, from this truth alone).
  // Returns the number of output samples produced; latest() is the last of them.
  int advance(const NodeTruth& truth, int64_t t_ns);
  const Icm20602Sample& latest() const { return state_.latest; }

  // One internal tick of a path, for tests that drive it directly (dt from the configuration).
  Eigen::Vector3d step_gyro(const Eigen::Vector3d& omega_S, const Eigen::Vector3d& f_S);
  Eigen::Vector3d step_accel(const Eigen::Vector3d& f_S);

  // Output quantization of the current configuration.
  Icm20602Sample quantize(const Eigen::Vector3d& omega_S, const Eigen::Vector3d& f_S, double temp_C,
                          int64_t t_ns) const;

  const Icm20602Params& params() const { return p_; }
  const Icm20602State& state() const { return state_; }
  void set_state(const Icm20602State& s);
  const InertialChipDraws& gyro_draws() const { return gyro_draws_; }
  const InertialChipDraws& accel_draws() const { return accel_draws_; }
  const Eigen::Matrix3d& gyro_g_sensitivity() const { return g_sens_; }
  int64_t odr_period_ns() const { return odr_period_ns_; }
  int64_t gyro_period_ns() const { return gyro_path_.period_ns; }
  int64_t accel_period_ns() const { return accel_path_.period_ns; }

 private:
  // Coefficients of one path derived from params, configuration and temperature.
  struct PathCoeffs {
    int64_t period_ns = 1'000'000;
    double white_sigma = 0.0;  // per-sample std at the internal rate
    double gm_phi = 1.0, gm_drive = 0.0;
    double rw_drive = 0.0;
    BiquadCoeffs filter;
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity();     // scale and cross-axis at the current T
    Eigen::Vector3d b_static = Eigen::Vector3d::Zero();  // fixed + turn-on + temperature bias
  };
  void derive_path(const InertialErrorParams& e, const InertialChipDraws& d, const DlpfSetting& f,
                   PathCoeffs& c) const;
  void update_temperature(double temp_C);
  static void set_temperature_terms(const InertialErrorParams& e, const InertialChipDraws& d,
                                    double temp_C, PathCoeffs& c);
  static Eigen::Vector3d step_path(const InertialErrorParams& e, const PathCoeffs& c,
                                   InertialPathState& s, const Eigen::Vector3d& x);
  void latch(int64_t t_ns);

  Icm20602Params p_;
  InertialChipDraws gyro_draws_, accel_draws_;
  Eigen::Matrix3d g_sens_ = Eigen::Matrix3d::Zero();
  PathCoeffs gyro_path_, accel_path_;
  double gyro_lsb_ = 16.4, accel_lsb_ = 4096.0;
  int64_t odr_period_ns_ = 1'000'000;
  Icm20602State state_;
};

}  // namespace armtwin::sim::sensors
