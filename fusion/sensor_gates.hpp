// What Mahony and Madgwick share at their inputs: a sample is used only while its norm lies in a
// plausible band (an accelerometer far from 1 g is not measuring gravity, a field far from the
// Earth's is disturbed), a magnetometer sample only while it is fresh, and the attitude of the
// first usable sample comes from gravity and the tilt-compensated field.
#pragma once

#include "fusion/portable_math.hpp"
#include "fusion/quaternion.hpp"

namespace armtwin::fusion {

// Squared bounds of a norm band [min, max], derived once by setup().
template <typename T>
struct NormBand {
  T min2 = T(0);
  T max2 = T(0);
  void setup(T min, T max) {
    min2 = min * min;
    max2 = max * max;
  }
  bool contains(const Vec3<T>& v) const {
    const T n2 = v.squaredNorm();
    return n2 >= min2 && n2 <= max2 && n2 > T(0);
  }
};

// Time since the last fresh magnetometer sample [s]; a repeated old sample ages by dt_s. Starts,
// and saturates, at 1e9 s (never fresh).
template <typename T>
inline void ageMagnetometer(T& age_s, bool fresh, T dt_s) {
  if (fresh) {
    age_s = T(0);
  } else if (age_s < T(1e9)) {
    age_s += dt_s;
  }
}

// Attitude from one resting sample (the paper's level power-up): roll and pitch from gravity,
// yaw from the tilt-compensated field when `use_field`, else 0. Magnetic north in ENU is at
// (pi/2 - declination) from +x.
template <typename T>
inline Quat<T> restingAttitude(const Vec3<T>& f_S, const Vec3<T>& m_S, bool use_field,
                               T declination_rad) {
  EulerAngles<T> e;
  e.roll_rad = pm::atan2(f_S.y(), f_S.z());
  e.pitch_rad = pm::atan2(-f_S.x(), pm::sqrt(f_S.y() * f_S.y() + f_S.z() * f_S.z()));
  e.yaw_rad = T(0);
  if (use_field) {
    // Level the field: m_L = Ry(pitch) Rx(roll) m_S, then m_W = Rz(yaw) m_L.
    T sr, cr, sp, cp;
    pm::sinCos(e.roll_rad, sr, cr);
    pm::sinCos(e.pitch_rad, sp, cp);
    const T my1 = cr * m_S.y() - sr * m_S.z();
    const T mz1 = sr * m_S.y() + cr * m_S.z();
    const T mxl = cp * m_S.x() + sp * mz1;
    const T myl = my1;
    const T alpha = pm::atan2(myl, mxl);
    e.yaw_rad = pm::wrapPi((pm::Consts<T>::pio2_hi - declination_rad) - alpha);
  }
  return fromEuler(e);
}

// A gated filter's start from one resting sample: state.q_WS from restingAttitude(), using the
// field only if m_valid, the filter uses its magnetometer and m_S passes its gate; `correction`
// (the filter's bias or integral, a member of state) cleared; the state marked initialised.
// Returns false (state unchanged) if f_S fails the accelerometer gate.
template <typename P, typename C, typename S, typename T>
inline bool startAtRest(const P& params, const C& coeffs, const Vec3<T>& f_S, const Vec3<T>& m_S,
                        bool m_valid, S& state, Vec3<T>& correction) {
  if (!coeffs.accel.contains(f_S)) {
    return false;
  }
  state.q_WS =
      restingAttitude(f_S, m_S, m_valid && params.use_magnetometer && coeffs.mag.contains(m_S),
                      params.declination_rad);
  correction = Vec3<T>::Zero();
  state.initialised = true;
  return true;
}

// The gates' coefficients of a filter from its Params (accel_min_mps2, accel_max_mps2,
// mag_min_uT, mag_max_uT, declination_rad) into its Coefficients (accel, mag, sin_decl,
// cos_decl).
template <typename P, typename C>
inline void setupGates(const P& params, C& coeffs) {
  coeffs.accel.setup(params.accel_min_mps2, params.accel_max_mps2);
  coeffs.mag.setup(params.mag_min_uT, params.mag_max_uT);
  pm::sinCos(params.declination_rad, coeffs.sin_decl, coeffs.cos_decl);
}

}  // namespace armtwin::fusion
