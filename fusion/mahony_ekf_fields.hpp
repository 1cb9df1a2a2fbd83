// Every field of MahonyEkfParams and MahonyEkfState once, with its path and its role. What
// serialises, compares or prints them (the stream format, the Mahony cache's and the SIMD lanes'
// checks, the firmware's build-time header) walks these lists, so a new field reaches all of
// them; the static_asserts below fail the build when a struct grows without its list.
#pragma once

#include <type_traits>

#include "fusion/mahony_ekf.hpp"

namespace armtwin::fusion {

// What a parameter changes: Mahony's gains (what the tuner varies, lanes replay them per set),
// the rest of Mahony's setup (a Mahony run depends on it; shared across lanes), the EKF's
// per-set parameters, and the EKF's shared ones.
enum class FieldRole { kMahonyGain, kMahonySetup, kEkf, kEkfShared };

// f(path, field, role) for every field; field is T, bool or Vec3<T> (const if P is const).
template <typename P, typename F>
void forEachParam(P& p, F&& f) {
  using R = FieldRole;
  auto& m = p.mahony;
  f("mahony.kp", m.kp, R::kMahonyGain);
  f("mahony.ki", m.ki, R::kMahonyGain);
  f("mahony.integral_limit_rad_s", m.integral_limit_rad_s, R::kMahonyGain);
  f("mahony.use_magnetometer", m.use_magnetometer, R::kMahonySetup);
  f("mahony.accel_min_mps2", m.accel_min_mps2, R::kMahonySetup);
  f("mahony.accel_max_mps2", m.accel_max_mps2, R::kMahonySetup);
  f("mahony.mag_min_uT", m.mag_min_uT, R::kMahonySetup);
  f("mahony.mag_max_uT", m.mag_max_uT, R::kMahonySetup);
  f("mahony.mag_max_age_s", m.mag_max_age_s, R::kMahonySetup);
  f("mahony.declination_rad", m.declination_rad, R::kMahonySetup);
  f("mahony.mag_gain_ratio", m.mag_gain_ratio, R::kMahonySetup);
  f("mahony.mag_rate_max_rad_s", m.mag_rate_max_rad_s, R::kMahonySetup);
  f("mahony.rest.enabled", m.rest.enabled, R::kMahonySetup);
  f("mahony.rest.lp_tau_s", m.rest.lp_tau_s, R::kMahonySetup);
  f("mahony.rest.gyro_tol_rad_s", m.rest.gyro_tol_rad_s, R::kMahonySetup);
  f("mahony.rest.accel_tol_mps2", m.rest.accel_tol_mps2, R::kMahonySetup);
  f("mahony.rest.rate_max_rad_s", m.rest.rate_max_rad_s, R::kMahonySetup);
  f("mahony.rest.min_s", m.rest.min_s, R::kMahonySetup);
  f("mahony.rest.bias_tau_s", m.rest.bias_tau_s, R::kMahonySetup);
  f("mahony.accel_rejection.enabled", m.accel_rejection.enabled, R::kMahonySetup);
  f("mahony.accel_rejection.angle_tol_rad", m.accel_rejection.angle_tol_rad, R::kMahonySetup);
  f("mahony.accel_rejection.recovery_trigger_s", m.accel_rejection.recovery_trigger_s,
    R::kMahonySetup);
  f("mahony.accel_rejection.recovery_ratio", m.accel_rejection.recovery_ratio, R::kMahonySetup);
  f("mahony.mag_disturbance.enabled", m.mag_disturbance.enabled, R::kMahonySetup);
  f("mahony.mag_disturbance.norm_tol", m.mag_disturbance.norm_tol, R::kMahonySetup);
  f("mahony.mag_disturbance.dip_tol_rad", m.mag_disturbance.dip_tol_rad, R::kMahonySetup);
  f("mahony.mag_disturbance.hysteresis", m.mag_disturbance.hysteresis, R::kMahonySetup);
  f("mahony.mag_disturbance.undisturbed_min_s", m.mag_disturbance.undisturbed_min_s,
    R::kMahonySetup);
  f("mahony.mag_disturbance.ref_tau_s", m.mag_disturbance.ref_tau_s, R::kMahonySetup);
  f("mahony.mag_disturbance.new_field_s", m.mag_disturbance.new_field_s, R::kMahonySetup);
  f("ekf_uses_bias_corrected_gyro", p.ekf_uses_bias_corrected_gyro, R::kMahonySetup);
  auto& k = p.ekf;
  f("ekf.q_rad2_s", k.q_rad2_s, R::kEkf);
  f("ekf.r0_rad2", k.r0_rad2, R::kEkf);
  f("ekf.r_accel_gain", k.r_accel_gain, R::kEkf);
  f("ekf.r_accel_deadzone", k.r_accel_deadzone, R::kEkf);
  f("ekf.r_tilt_rejected_scale", k.r_tilt_rejected_scale, R::kEkfShared);
  f("ekf.r_heading_rejected_scale", k.r_heading_rejected_scale, R::kEkfShared);
  f("ekf.gravity_mps2", k.gravity_mps2, R::kEkfShared);
  f("ekf.p0_rad2", k.p0_rad2, R::kEkfShared);
  f("ekf.gimbal_pitch_rad", k.gimbal_pitch_rad, R::kEkfShared);
}

// f(path, field of a, the same field of b, role) for every field of two parameter sets: a field
// of b sits at the offset the same field has in a.
template <typename T, typename F>
void forEachParamPair(const MahonyEkfParams<T>& a, const MahonyEkfParams<T>& b, F&& f) {
  const auto* base_a = reinterpret_cast<const unsigned char*>(&a);
  const auto* base_b = reinterpret_cast<const unsigned char*>(&b);
  forEachParam(a, [&](const char* path, const auto& va, FieldRole role) {
    using V = std::decay_t<decltype(va)>;
    const auto offset = reinterpret_cast<const unsigned char*>(&va) - base_a;
    f(path, va, *reinterpret_cast<const V*>(base_b + offset), role);
  });
}

// f(path, field) for every field of the state.
template <typename S, typename F>
void forEachStateField(S& s, F&& f) {
  auto& m = s.mahony;
  f("mahony.q_WS.w", m.q_WS.w);
  f("mahony.q_WS.x", m.q_WS.x);
  f("mahony.q_WS.y", m.q_WS.y);
  f("mahony.q_WS.z", m.q_WS.z);
  f("mahony.integral_e", m.integral_e);
  f("mahony.initialised", m.initialised);
  f("mahony.mag_age_s", m.mag_age_s);
  f("mahony.rest.omega_lp_S", m.rest.omega_lp_S);
  f("mahony.rest.f_lp_S", m.rest.f_lp_S);
  f("mahony.rest.bias_S", m.rest.bias_S);
  f("mahony.rest.rest_s", m.rest.rest_s);
  f("mahony.rest.primed", m.rest.primed);
  f("mahony.accel_rejection.rejected_s", m.accel_rejection.rejected_s);
  f("mahony.accel_rejection.recovering", m.accel_rejection.recovering);
  f("mahony.mag_disturbance.ref_norm_uT", m.mag_disturbance.ref_norm_uT);
  f("mahony.mag_disturbance.ref_dip_rad", m.mag_disturbance.ref_dip_rad);
  f("mahony.mag_disturbance.ref_valid", m.mag_disturbance.ref_valid);
  f("mahony.mag_disturbance.disturbed", m.mag_disturbance.disturbed);
  f("mahony.mag_disturbance.clean_s", m.mag_disturbance.clean_s);
  f("mahony.mag_disturbance.cand_norm_uT", m.mag_disturbance.cand_norm_uT);
  f("mahony.mag_disturbance.cand_dip_rad", m.mag_disturbance.cand_dip_rad);
  f("mahony.mag_disturbance.cand_s", m.mag_disturbance.cand_s);
  f("ekf.x_rad", s.ekf.x_rad);
  f("ekf.P_rad2", s.ekf.P_rad2);
  f("ekf.initialised", s.ekf.initialised);
}

// The lists above cover the structs as laid out for float, host and Cortex-M4 alike (4-byte
// floats, a bool padded to 4 bytes or packed with the next bool): a field added to a struct
// changes its size and stops the build here until it is listed.
static_assert(sizeof(RestBiasParams<float>) == 28);        // bool + 6 floats
static_assert(sizeof(AccelRejectionParams<float>) == 16);  // bool + 3 floats
static_assert(sizeof(MagDisturbanceParams<float>) == 28);  // bool + 6 floats
static_assert(sizeof(MahonyParams<float>) == 48 + 28 + 16 + 28);  // 11 floats + bool, the three
static_assert(sizeof(EulerEkfParams<float>) == 60);  // 3 Vec3, 6 floats
static_assert(sizeof(MahonyEkfParams<float>) == 120 + 60 + 4);
static_assert(sizeof(RestBiasState<float>) == 44);         // 3 Vec3, float, bool
static_assert(sizeof(AccelRejectionState<float>) == 8);    // float, bool
static_assert(sizeof(MagDisturbanceState<float>) == 28);   // 6 floats, 2 bools
static_assert(sizeof(MahonyState<float>) == 16 + 12 + 4 + 4 + 44 + 8 + 28);
static_assert(sizeof(EulerEkfState<float>) == 52);         // Vec3, Mat3, bool

}  // namespace armtwin::fusion
