// What real data needs and the paper's Mahony lacks (docs/fusion.md "Robust fusion"): three small
// estimators at the filter's inputs, each with its own Params and State and each switchable off.
// - RestBias: rest detection from gyro and accelerometer, and the gyro bias learned at rest.
// - MagDisturbance: the field's norm and dip against a reference learned at power-up and refined
//   while undisturbed, with hysteresis; a disturbance that stays steady long enough becomes the
//   new reference (a magnet that does not move away).
// - AccelRejection: the accelerometer is rejected while far from gravity, but a rejection that
//   dominates for long triggers a recovery in which every sample corrects again, so a long fast
//   translation cannot leave the inclination uncorrected.
// Time steps are per call, so logs with jittery rows run the same code as the 1 kHz firmware.
#pragma once

#include "fusion/portable_math.hpp"
#include "fusion/scalar.hpp"

namespace armtwin::fusion {

namespace detail {
template <typename T>
constexpr T kDegToRad = T(3.14159265358979323846 / 180.0);

// Weight of a new sample in a first-order low-pass of time constant tau_s over a step dt_s.
template <typename T>
inline T lowPassWeight(T tau_s, T dt_s) {
  return dt_s / (tau_s + dt_s);
}
}  // namespace detail

// ---------------------------------------------------------------------------------------------

template <typename T>
struct RestBiasParams {
  bool enabled = true;
  T lp_tau_s = T(0.5);  // low-pass whose deviations define rest [s]
  T gyro_tol_rad_s = T(2) * detail::kDegToRad<T>;  // rest: |omega_S - lp(omega_S)| below [rad/s]
  T accel_tol_mps2 = T(0.5);                       // and |f_S - lp(f_S)| below [m/s^2]
  // and |lp(omega_S)| below: a slow steady rotation is not rest, and no larger bias is learned
  // [rad/s]
  T rate_max_rad_s = T(2) * detail::kDegToRad<T>;
  T min_s = T(1.5);       // for at least this long [s]
  T bias_tau_s = T(3.0);  // at rest the bias follows lp(omega_S) with this time constant [s]
};

template <typename T>
struct RestBiasState {
  Vec3<T> omega_lp_S = Vec3<T>::Zero();  // [rad/s]
  Vec3<T> f_lp_S = Vec3<T>::Zero();      // [m/s^2]
  Vec3<T> bias_S = Vec3<T>::Zero();      // the gyro bias estimate, subtracted from omega_S [rad/s]
  T rest_s = T(0);                       // how long the rest conditions have held [s]
  bool primed = false;                   // the low-passes hold a first sample
};

template <typename T>
class RestBias {
 public:
  using Params = RestBiasParams<T>;
  using State = RestBiasState<T>;

  // One sample; returns true while at rest (and the bias is being learned).
  static bool update(const Params& p, State& s, const Vec3<T>& omega_S, const Vec3<T>& f_S,
                     T dt_s) {
    if (!p.enabled) return false;
    if (!s.primed) {
      s.omega_lp_S = omega_S;
      s.f_lp_S = f_S;
      s.primed = true;
      return false;
    }
    const T a = detail::lowPassWeight(p.lp_tau_s, dt_s);
    s.omega_lp_S += (omega_S - s.omega_lp_S) * a;
    s.f_lp_S += (f_S - s.f_lp_S) * a;
    const bool still = (omega_S - s.omega_lp_S).squaredNorm() < p.gyro_tol_rad_s * p.gyro_tol_rad_s &&
                       (f_S - s.f_lp_S).squaredNorm() < p.accel_tol_mps2 * p.accel_tol_mps2 &&
                       s.omega_lp_S.squaredNorm() < p.rate_max_rad_s * p.rate_max_rad_s;
    s.rest_s = still ? s.rest_s + dt_s : T(0);
    if (s.rest_s < p.min_s) return false;
    s.bias_S += (s.omega_lp_S - s.bias_S) * detail::lowPassWeight(p.bias_tau_s, dt_s);
    return true;
  }
};

// ---------------------------------------------------------------------------------------------

template <typename T>
struct MagDisturbanceParams {
  bool enabled = true;
  T norm_tol = T(0.1);                                // disturbed: | |m| - ref | / ref above [-]
  T dip_tol_rad = T(15) * detail::kDegToRad<T>;  // or |dip - ref dip| above [rad]
  T hysteresis = T(0.5);     // undisturbed again only inside hysteresis * both tolerances [-]
  T undisturbed_min_s = T(0.5);  // ... held for this long [s]
  T ref_tau_s = T(20);       // the reference follows the undisturbed field with this [s]
  T new_field_s = T(20);     // a disturbance steady this long is the new reference [s]; 0: never
};

template <typename T>
struct MagDisturbanceState {
  T ref_norm_uT = T(0);
  T ref_dip_rad = T(0);  // dip of the reference: asin of the field's up component [rad]
  bool ref_valid = false;
  bool disturbed = false;
  T clean_s = T(0);        // while disturbed: how long the field has been back inside [s]
  T cand_norm_uT = T(0);   // while disturbed: mean of the steady disturbed field
  T cand_dip_rad = T(0);
  T cand_s = T(0);         // how long it has stayed steady [s]
};

template <typename T>
class MagDisturbance {
 public:
  using Params = MagDisturbanceParams<T>;
  using State = MagDisturbanceState<T>;

  // One magnetometer sample: its norm [uT] and dip [rad] in the current attitude estimate.
  // Returns true if the sample may correct the heading. The first sample is the reference.
  static bool update(const Params& p, State& s, T norm_uT, T dip_rad, T dt_s) {
    if (!p.enabled) return true;
    if (!s.ref_valid) {
      s.ref_norm_uT = norm_uT;
      s.ref_dip_rad = dip_rad;
      s.ref_valid = true;
      s.disturbed = false;
      return true;
    }
    const T dn = pm::fabs(norm_uT - s.ref_norm_uT);
    const T dd = pm::fabs(dip_rad - s.ref_dip_rad);
    if (!s.disturbed) {
      if (dn > p.norm_tol * s.ref_norm_uT || dd > p.dip_tol_rad) {
        s.disturbed = true;
        s.clean_s = T(0);
        startCandidate(s, norm_uT, dip_rad);
        return false;
      }
      const T a = detail::lowPassWeight(p.ref_tau_s, dt_s);
      s.ref_norm_uT += (norm_uT - s.ref_norm_uT) * a;
      s.ref_dip_rad += (dip_rad - s.ref_dip_rad) * a;
      return true;
    }
    const bool inside = dn <= p.hysteresis * p.norm_tol * s.ref_norm_uT &&
                        dd <= p.hysteresis * p.dip_tol_rad;
    s.clean_s = inside ? s.clean_s + dt_s : T(0);
    if (s.clean_s >= p.undisturbed_min_s) {
      s.disturbed = false;
      return true;
    }
    if (p.new_field_s > T(0)) {
      if (pm::fabs(norm_uT - s.cand_norm_uT) > p.norm_tol * s.cand_norm_uT ||
          pm::fabs(dip_rad - s.cand_dip_rad) > p.dip_tol_rad) {
        startCandidate(s, norm_uT, dip_rad);
      } else {
        s.cand_s += dt_s;
        const T a = dt_s / s.cand_s;  // running mean over the steady span
        s.cand_norm_uT += (norm_uT - s.cand_norm_uT) * a;
        s.cand_dip_rad += (dip_rad - s.cand_dip_rad) * a;
        if (s.cand_s >= p.new_field_s) {
          s.ref_norm_uT = s.cand_norm_uT;
          s.ref_dip_rad = s.cand_dip_rad;
          s.disturbed = false;
          return true;
        }
      }
    }
    return false;
  }

 private:
  static void startCandidate(State& s, T norm_uT, T dip_rad) {
    s.cand_norm_uT = norm_uT;
    s.cand_dip_rad = dip_rad;
    s.cand_s = T(0);
  }
};

// ---------------------------------------------------------------------------------------------

template <typename T>
struct AccelRejectionParams {
  bool enabled = true;
  // Rejected while the measured direction is this far from the predicted gravity [rad].
  T angle_tol_rad = T(30) * detail::kDegToRad<T>;
  // Net rejected time that triggers the recovery [s]: a rejected sample adds its step, a used one
  // takes off recovery_ratio steps.
  T recovery_trigger_s = T(5);
  T recovery_ratio = T(4);  // [-]
};

template <typename T>
struct AccelRejectionState {
  T rejected_s = T(0);  // in [0, recovery_trigger_s] [s]
  bool recovering = false;
};

template <typename T>
class AccelRejection {
 public:
  using Params = AccelRejectionParams<T>;
  using State = AccelRejectionState<T>;

  // One sample: `far` if it fails the plausibility band or the angle test. Returns true if the
  // sample corrects the attitude: it is not far, or a recovery is under way.
  static bool update(const Params& p, State& s, bool far, T dt_s) {
    if (!p.enabled) return !far;
    const bool use = s.recovering || !far;
    s.rejected_s += use ? -p.recovery_ratio * dt_s : dt_s;
    if (s.rejected_s >= p.recovery_trigger_s) {
      s.rejected_s = p.recovery_trigger_s;
      s.recovering = true;
    } else if (s.rejected_s <= T(0)) {
      s.rejected_s = T(0);
      s.recovering = false;
    }
    return use;
  }
};

}  // namespace armtwin::fusion
