// Identifies a real sensor from a log: from segments where it was held still (and, for the field,
// from moving parts known to be free of magnetic disturbances) it estimates the gyro and
// accelerometer white-noise density, bias instability, bias random walk and constant bias, the
// magnetometer noise and the local field, and writes them as a parameter file the chip models
// load, so a simulation runs the user's own IMU rather than the datasheet's.
//
// Noise terms come from a fit to the overlapping Allan variance of the rest data (segments
// pooled), per axis:
//   AVAR(tau) = N^2 / tau + sigma_gm^2 g(tau; tau_gm) + K^2 tau / 3
// with g the Allan variance of a unit first-order Gauss-Markov process (the chip model's
// bias-instability term), so the written parameters reproduce the measured curve. tau_gm is
// searched on a log grid (then refined) with the bump's peak (at 1.89 tau_gm) inside the fitted
// taus; the three coefficients are non-negative least squares of log(model / measured), each point
// weighted by its degrees of freedom (about n / m for n samples in clusters of m). A term that
// dominates the model (holds at least half its variance) at no tau measured with 20 or more
// degrees of freedom is not resolved by the data: it is dropped, the rest refitted, and it reads 0
// (its upper bound from those points is reported instead). The Gauss-Markov peak must also lie
// between 3 times the shortest fitted tau and the last such point.
// Conventional figures: N = the white line's value at tau = 1 s; K = the random-walk line's value
// at tau = 3 s; B = (peak Allan deviation of the fitted Gauss-Markov term) / 0.664, the flicker
// floor that peak stands for. The file carries sigma_gm and tau_gm themselves.
#pragma once

#include "sim/sensors/ak8975.hpp"
#include "sim/sensors/allan.hpp"
#include "sim/sensors/icm20602.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <string>
#include <vector>

namespace armtwin::sim::sensors {

// The sensor held still.
struct RestSegment {
  double dt_s = 0.0;                               // sample period [s]
  std::vector<Eigen::Vector3d> omega_S, f_S, m_S;  // [rad/s], [m/s^2], [uT]; m_S may be empty
  Eigen::Quaterniond q_WS = Eigen::Quaterniond::Identity();  // mean reference attitude, S -> ENU
};

// What the log's quantization was (0: not corrected). Quantization is white at the sample rate:
// its variance lsb^2/12 per sample is taken off the white noise and the magnetometer noise, since
// the chip models add their own.
struct IdentifyOptions {
  double gyro_lsb_rad_s = 0.0;
  double accel_lsb_m_s2 = 0.0;
  double mag_lsb_uT = 0.0;
  double min_fit_tau_s = 0.0;  // taus below this (and below 2 dt) are shown but not fitted [s]
  int clusters_per_decade = 10;
};

// The fitted Allan model of one axis: AVAR = N^2/tau + gm_sigma^2 g(tau; gm_tau_s) + K^2 tau/3.
// N is the line through the data (quantization included); terms not resolved are 0.
struct AllanFit {
  double N = 0.0;         // [U/sqrt(Hz)]
  double gm_sigma = 0.0;  // [U]
  double gm_tau_s = 0.0;  // [s]
  double K = 0.0;         // [U/sqrt(s)]
  bool gm_resolved = false, rw_resolved = false;
};

// One path's noise identification. U = rad/s (gyro) or m/s^2 (accel).
struct InertialIdentification {
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();              // constant bias [U]
  Eigen::Vector3d noise_density = Eigen::Vector3d::Zero();     // white noise N [U/sqrt(Hz)]
  Eigen::Vector3d bias_instability = Eigen::Vector3d::Zero();  // B [U]; 0 if not resolved
  Eigen::Vector3d random_walk = Eigen::Vector3d::Zero();       // K [U/sqrt(s)]; 0 if not resolved
  Eigen::Vector3d gm_sigma = Eigen::Vector3d::Zero();  // fitted Gauss-Markov std [U]; 0 if not
  Eigen::Vector3d gm_tau_s = Eigen::Vector3d::Zero();  // its correlation time [s]; 0 if not
  std::array<bool, 3> bias_instability_resolved{}, random_walk_resolved{};
  // Upper bounds the well-measured points (20+ degrees of freedom) set where a term is not
  // resolved: B <= min adev / 0.664 and K <= min over tau of adev sqrt(3 / tau).
  Eigen::Vector3d bias_instability_bound = Eigen::Vector3d::Zero();  // [U]
  Eigen::Vector3d random_walk_bound = Eigen::Vector3d::Zero();       // [U/sqrt(s)]
  std::array<std::vector<AllanPoint>, 3> allan;  // the measured curve per axis (segments pooled)
  std::array<AllanFit, 3> fit;                   // the fitted model per axis
  double fit_min_tau_s = 0.0;                    // shortest fitted tau [s]
  double longest_tau_s = 0.0;                    // longest tau measured [s]
};

struct SensorIdentification {
  InertialIdentification gyro, accel;
  double mag_noise_uT = 0.0;  // 1 sigma per axis (rms over axes) [uT]; 0 without m_S
  Eigen::Vector3d mag_noise_axes_uT = Eigen::Vector3d::Zero();  // per axis [uT]
  double field_norm_uT = 0.0;                                   // mean |m_W| [uT]
  double field_dip_rad = 0.0;  // mean inclination, positive when the field points down [rad]
  Eigen::Vector3d field_W_uT = Eigen::Vector3d::Zero();  // mean m_W in ENU [uT]
  double rate_hz = 0.0;
  double rest_duration_s = 0.0;  // total rest time [s]
  int field_samples = 0;         // m_W samples behind the field figures
};

// Allan variance of a unit-variance first-order Gauss-Markov process with correlation time tau_c,
// at cluster time tau (closed form; a series where tau << tau_c).
double gauss_markov_avar(double tau_s, double tau_c_s);
// Peak Allan deviation of a unit Gauss-Markov process (0.6174, at tau = 1.89 tau_c).
double gauss_markov_peak_adev();

// Fits the noise terms to one measured Allan curve (points with tau >= min_tau_s); n_samples is
// the sample count behind the curve (for the points' degrees of freedom). A curve with fewer than
// two positive points (a constant record) gives all zeros.
AllanFit fit_allan(const std::vector<AllanPoint>& curve, double n_samples, double min_tau_s);
// The fitted model's Allan deviation at tau.
double allan_model_adev(const AllanFit& f, double tau_s);

// Segments must share one sample period and hold at least 10 samples each. undisturbed_m_W are
// field samples rotated into ENU from moving parts free of disturbances (may be empty). Throws
// std::invalid_argument on bad input.
SensorIdentification identify_sensor(const std::vector<RestSegment>& rest,
                                     const std::vector<Eigen::Vector3d>& undisturbed_m_W = {},
                                     const IdentifyOptions& options = {});

// A TOML file in the chip models' vocabulary, units on every value: tables [icm20602] (with
// [icm20602.gyro] / [icm20602.accel]), [ak8975] and [field]; comments give the Allan figures and
// what the data did not resolve. Written atomically.
void write_sensor_params(const SensorIdentification& id, const std::string& path);

struct SensorFile {
  Icm20602Params imu;
  Ak8975Params mag;
  Eigen::Vector3d field_W_uT = Eigen::Vector3d::Zero();  // [uT], ENU
};
// Reads a file write_sensor_params wrote (or any with those tables): the sub-tables go through
// load_icm20602_params / load_ak8975_params; errors are ParamError with file, line and key.
// A .yaml / .yml path is a Kalibr imu.yaml (sim/sensors/kalibr_yaml.hpp): it sets `imu`, and
// `mag` and `field_W_uT` keep their defaults.
SensorFile load_sensor_file(const std::string& path);

// CSV, one row per measured tau: tau_s, then per path (gyro, accel) and axis (x, y, z) the
// measured adev and the fitted model's adev, then one header-comment block per path and axis with
// N, B, K, sigma_gm, tau_gm (lines "# gyro_x N=... B=... K=... gm_sigma=... gm_tau=... unit=...").
void write_allan_csv(const SensorIdentification& id, const std::string& path);

}  // namespace armtwin::sim::sensors
