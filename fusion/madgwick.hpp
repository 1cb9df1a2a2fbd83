// Madgwick's gradient-descent orientation filter (S. O. H. Madgwick, "An efficient orientation
// filter for inertial and inertial/magnetic sensor arrays", report, 2010; Madgwick, Harrison,
// Vaidyanathan, ICORR 2011), docs/fusion.md "Madgwick":
//   q_dot = q * (0, omega_S - b) / 2 - beta * grad / |grad|,   q <- normalise(q + q_dot * dt),
// grad = J^T f of the objective f(q) = R(q)^T d - s over the measured directions s (gravity, and
// the field if used) and their references d in W. 9-axis with a usable magnetometer, 6-axis
// (gravity only) otherwise; without a usable accelerometer the gyro alone integrates.
// Optional gyro-bias drift compensation (report section 3.5, gain zeta): the rate error
// omega_e = 2 conj(q) * grad / |grad| is integrated, b += zeta * omega_e * dt.
//
// Frames: world ENU (the report uses x = north, z up); gravity reference +z, the field reference
// keeps the measured field's horizontal magnitude and vertical part and points the horizontal
// part to magnetic north, +y turned by the declination towards east (+x).
#pragma once

#include "fusion/filter_base.hpp"
#include "fusion/portable_math.hpp"
#include "fusion/quaternion.hpp"
#include "fusion/scalar.hpp"
#include "fusion/sensor_gates.hpp"

namespace armtwin::fusion {

template <typename T>
struct MadgwickParams {
  T beta_rad_s = T(0.041);              // gradient step [rad/s]: the report's MARG value,
                                        // sqrt(3/4) times a 2.7 deg/s gyro error
  T zeta_rad_s2 = T(0);                 // bias-compensation gain [rad/s^2]; 0: off
  bool use_magnetometer = true;         // false: always 6-axis
  T accel_min_mps2 = T(0.5 * 9.80665);  // accel used only if |f_S| in [min, max] [m/s^2]
  T accel_max_mps2 = T(1.5 * 9.80665);  // [m/s^2]
  T mag_min_uT = T(20);                 // magnetometer used only if |m_S| in [min, max] [uT]
  T mag_max_uT = T(80);                 // [uT]
  T mag_max_age_s = T(0.05);            // a magnetometer sample older than this is not used [s]
  T declination_rad = T(0);             // magnetic declination, positive east [rad]
};

template <typename T>
struct MadgwickState {
  Quat<T> q_WS{};                        // attitude, sensor to world
  Vec3<T> bias_rad_s = Vec3<T>::Zero();  // gyro bias estimate (zeta > 0) [rad/s]
  bool initialised = false;              // false until the first valid accelerometer sample
  T mag_age_s = T(1e9);                  // time since the last fresh magnetometer sample [s]
};

template <typename T>
struct MadgwickCoefficients {
  T dt_s = T(0.001);
  NormBand<T> accel, mag;  // the plausibility gates
  T sin_decl = T(0);
  T cos_decl = T(1);
};

// Adds J^T f of f(q) = R(q)^T d - s to g, for the polynomial R^T of the report (diagonal terms
// written 1 - 2(..), exact for unit q). d in W, s in S, both unit.
template <typename T>
inline void addObjectiveGradient(const Quat<T>& q, const Vec3<T>& d, const Vec3<T>& s, T g[4]) {
  const T w = q.w, x = q.x, y = q.y, z = q.z;
  const T dx = d.x(), dy = d.y(), dz = d.z();
  // f = R^T d - s, R^T rows: [1-2(y2+z2), 2(xy+wz), 2(xz-wy)], [2(xy-wz), 1-2(x2+z2), 2(yz+wx)],
  // [2(xz+wy), 2(yz-wx), 1-2(x2+y2)].
  const T f0 = dx * (T(1) - T(2) * (y * y + z * z)) +
               T(2) * (dy * (x * y + w * z) + dz * (x * z - w * y)) - s.x();
  const T f1 = dy * (T(1) - T(2) * (x * x + z * z)) +
               T(2) * (dx * (x * y - w * z) + dz * (y * z + w * x)) - s.y();
  const T f2 = dz * (T(1) - T(2) * (x * x + y * y)) +
               T(2) * (dx * (x * z + w * y) + dy * (y * z - w * x)) - s.z();
  // Rows of J (d f_i / d(w, x, y, z)), each times 1/2, then J^T f = 2 * sum f_i row_i.
  const T a0w = dy * z - dz * y, a0x = dy * y + dz * z;
  const T a0y = -T(2) * dx * y + dy * x - dz * w, a0z = -T(2) * dx * z + dy * w + dz * x;
  const T a1w = dz * x - dx * z, a1x = dx * y - T(2) * dy * x + dz * w;
  const T a1y = dx * x + dz * z, a1z = -dx * w - T(2) * dy * z + dz * y;
  const T a2w = dx * y - dy * x, a2x = dx * z - dy * w - T(2) * dz * x;
  const T a2y = dx * w + dy * z - T(2) * dz * y, a2z = dx * x + dy * y;
  g[0] += T(2) * (f0 * a0w + f1 * a1w + f2 * a2w);
  g[1] += T(2) * (f0 * a0x + f1 * a1x + f2 * a2x);
  g[2] += T(2) * (f0 * a0y + f1 * a1y + f2 * a2y);
  g[3] += T(2) * (f0 * a0z + f1 * a1z + f2 * a2z);
}

// update() (FiniteGuard) runs updateUnguarded() and probes the gyro, dt, attitude and bias; a
// non-finite one restarts the filter.
template <typename T>
class Madgwick : public FilterParts<MadgwickParams<T>, MadgwickState<T>, MadgwickCoefficients<T>>,
                 public FiniteGuard<Madgwick<T>, T> {
  using Parts = FilterParts<MadgwickParams<T>, MadgwickState<T>, MadgwickCoefficients<T>>;
  using Parts::params_, Parts::coeffs_, Parts::state_;

 public:
  using typename Parts::Params, typename Parts::State, typename Parts::Coefficients;

  Madgwick() { setup(Params{}, T(0.001)); }
  Madgwick(const Params& params, T dt_s) { setup(params, dt_s); }

  // Store params and compute the derived coefficients; keeps the state.
  void setup(const Params& params, T dt_s) {
    params_ = params;
    coeffs_.dt_s = dt_s;
    setupGates(params, coeffs_);
  }

  // Attitude from one resting sample: up from f_S; with a usable field, north from the field's
  // horizontal part (turned by the declination), else heading 0. Clears the bias. Returns false
  // (state unchanged) if the accelerometer sample is not usable.
  bool initialise(const Vec3<T>& f_S, const Vec3<T>& m_S, bool m_valid = true) {
    return startAtRest(params_, coeffs_, f_S, m_S, m_valid, state_, state_.bias_rad_s);
  }

  // One step. omega_S [rad/s], f_S [m/s^2], m_S [uT], dt_s [s]; m_fresh: m_S is a new sample
  // (a repeated old one ages, and is dropped after mag_max_age_s). Until initialised, the first
  // usable accelerometer sample initialises the attitude (and that step does not integrate).
  void updateUnguarded(const Vec3<T>& omega_S, const Vec3<T>& f_S, const Vec3<T>& m_S, T dt_s,
                       bool m_fresh = true) {
    ageMagnetometer(state_.mag_age_s, m_fresh, dt_s);
    const bool accel_ok = coeffs_.accel.contains(f_S);
    const bool mag_ok = accel_ok && params_.use_magnetometer &&
                        state_.mag_age_s <= params_.mag_max_age_s && coeffs_.mag.contains(m_S);
    last_accel_used_ = accel_ok;
    last_mag_used_ = mag_ok;
    if (!state_.initialised) {
      initialise(f_S, m_S, mag_ok);
      return;
    }
    const Quat<T> q = state_.q_WS;
    const Vec3<T> w = omega_S - state_.bias_rad_s;
    // q_dot from the gyro: q * (0, w) / 2.
    Quat<T> qd = multiply(q, Quat<T>{T(0), w.x(), w.y(), w.z()});
    qd = Quat<T>{T(0.5) * qd.w, T(0.5) * qd.x, T(0.5) * qd.y, T(0.5) * qd.z};
    if (accel_ok) {
      T g[4] = {T(0), T(0), T(0), T(0)};
      const Vec3<T> f_n = f_S * (T(1) / pm::sqrt(f_S.squaredNorm()));
      addObjectiveGradient(q, Vec3<T>(T(0), T(0), T(1)), f_n, g);
      if (mag_ok) {
        // Reference field: the measurement in W, its horizontal part put on magnetic north.
        const Vec3<T> m_n = m_S * (T(1) / pm::sqrt(m_S.squaredNorm()));
        const Vec3<T> h_W = rotate(q, m_n);
        const T b_h = pm::sqrt(h_W.x() * h_W.x() + h_W.y() * h_W.y());
        const Vec3<T> b_W(b_h * coeffs_.sin_decl, b_h * coeffs_.cos_decl, h_W.z());
        addObjectiveGradient(q, b_W, m_n, g);
      }
      const T gn2 = g[0] * g[0] + g[1] * g[1] + g[2] * g[2] + g[3] * g[3];
      if (gn2 > T(0)) {
        const T inv = T(1) / pm::sqrt(gn2);
        const Quat<T> step{g[0] * inv, g[1] * inv, g[2] * inv, g[3] * inv};
        qd.w -= params_.beta_rad_s * step.w;
        qd.x -= params_.beta_rad_s * step.x;
        qd.y -= params_.beta_rad_s * step.y;
        qd.z -= params_.beta_rad_s * step.z;
        if (params_.zeta_rad_s2 > T(0)) {
          // omega_e = 2 conj(q) * step: the body rate the gradient step stands for.
          const Quat<T> we = multiply(conjugate(q), step);
          const T kz = T(2) * params_.zeta_rad_s2 * dt_s;
          state_.bias_rad_s += Vec3<T>(kz * we.x, kz * we.y, kz * we.z);
        }
      }
    }
    state_.q_WS = normalized(
        Quat<T>{q.w + qd.w * dt_s, q.x + qd.x * dt_s, q.y + qd.y * dt_s, q.z + qd.z * dt_s});
  }

  // The inputs' probe plus the state's (finite_guard.hpp): attitude and bias.
  T probeWith(T inputs) const {
    return inputs + finiteProbe(state_.q_WS) + finiteProbe(state_.bias_rad_s);
  }

  const Quat<T>& quat_WS() const { return state_.q_WS; }
  EulerAngles<T> euler() const { return toEuler(state_.q_WS); }
  // Diagnostics of the last update (not part of the State).
  bool lastAccelUsed() const { return last_accel_used_; }
  bool lastMagUsed() const { return last_mag_used_; }

 private:
  bool last_accel_used_ = false;
  bool last_mag_used_ = false;
};

}  // namespace armtwin::fusion
