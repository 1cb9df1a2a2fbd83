// Every field of MahonyEkfParams and MahonyEkfState once. The parameters' table gives each
// field's path, [fusion] key, unit, bounds and role; what reads, tunes, writes, serialises,
// compares or prints them (fusion files and scenarios, the tuner, best.toml, the stream format,
// the Mahony cache's and the SIMD lanes' checks, the firmware's build-time header) walks it, so a
// new field reaches all of them; the static_asserts below fail the build when a struct grows
// without its list.
#pragma once

#include <cstddef>
#include <type_traits>

#include "fusion/mahony_ekf.hpp"
#include "fusion/param_fields.hpp"

namespace armtwin::fusion {

// The Mahony-EKF's parameters. Keys with a quantity take a unit in a file ("2 deg/s"); the
// site's declination and the node's magnetometer switch have no key here: a scenario sets them
// (its [fusion] keys `declination`, `use_magnetometer`) and a fusion file keeps them.
template <typename T>
struct MahonyEkfFields : FieldTable<MahonyEkfParams<T>, T> {
  using P = MahonyEkfParams<T>;
  using M = FieldTable<P, T>;
  using R = FieldRole;
  using Q = FieldQuantity;
  // Ordered as the structs; a band's maximum after its minimum, as the readers' checks expect.
  static constexpr ParamField<P, T> kFields[] = {
      // kp·dt above 1 at the 1 kHz loop overshoots the error each tick.
      M::number("mahony.kp", "kp", R::kMahonyGain, Q::kNumber, "rad/s", 0, false,
                [](P& p) { return &p.mahony.kp; }, 1000.0),
      M::number("mahony.ki", "ki", R::kMahonyGain, Q::kNumber, "rad/s^2", 0, false,
                [](P& p) { return &p.mahony.ki; }),
      M::number("mahony.integral_limit_rad_s", "integral_limit", R::kMahonyGain, Q::kAngularRate,
                "rad/s", 0, false, [](P& p) { return &p.mahony.integral_limit_rad_s; }),
      M::magnetometerSwitch("mahony.use_magnetometer", R::kMahonySetup,
                            [](P& p) { return &p.mahony.use_magnetometer; }),
      M::number("mahony.accel_min_mps2", "accel_min", R::kMahonySetup, Q::kAcceleration, "m/s^2",
                0, false, [](P& p) { return &p.mahony.accel_min_mps2; }),
      M::number("mahony.accel_max_mps2", "accel_max", R::kMahonySetup, Q::kAcceleration, "m/s^2",
                0, true, [](P& p) { return &p.mahony.accel_max_mps2; }),
      M::number("mahony.mag_min_uT", "mag_min", R::kMahonySetup, Q::kMagneticField, "uT", 0,
                false, [](P& p) { return &p.mahony.mag_min_uT; }),
      M::number("mahony.mag_max_uT", "mag_max", R::kMahonySetup, Q::kMagneticField, "uT", 0, true,
                [](P& p) { return &p.mahony.mag_max_uT; }),
      M::number("mahony.mag_max_age_s", "mag_max_age", R::kMahonySetup, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mahony.mag_max_age_s; }),
      M::declination("mahony.declination_rad", R::kMahonySetup,
                     [](P& p) { return &p.mahony.declination_rad; }),
      M::number("mahony.mag_gain_ratio", "mag_gain_ratio", R::kMahonySetup, Q::kNumber, "", 0,
                false, [](P& p) { return &p.mahony.mag_gain_ratio; }),
      M::number("mahony.mag_rate_max_rad_s", "mag_rate_max", R::kMahonySetup, Q::kAngularRate,
                "rad/s", 0, false, [](P& p) { return &p.mahony.mag_rate_max_rad_s; }),
      M::flag("mahony.rest.enabled", "rest_bias", R::kMahonySetup,
              [](P& p) { return &p.mahony.rest.enabled; }),
      M::number("mahony.rest.lp_tau_s", "rest_lp_tau", R::kMahonySetup, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mahony.rest.lp_tau_s; }),
      M::number("mahony.rest.gyro_tol_rad_s", "rest_gyro_tol", R::kMahonySetup, Q::kAngularRate,
                "rad/s", 0, false, [](P& p) { return &p.mahony.rest.gyro_tol_rad_s; }),
      M::number("mahony.rest.accel_tol_mps2", "rest_accel_tol", R::kMahonySetup,
                Q::kAcceleration, "m/s^2", 0, false,
                [](P& p) { return &p.mahony.rest.accel_tol_mps2; }),
      M::number("mahony.rest.rate_max_rad_s", "rest_rate_max", R::kMahonySetup, Q::kAngularRate,
                "rad/s", 0, false, [](P& p) { return &p.mahony.rest.rate_max_rad_s; }),
      M::number("mahony.rest.min_s", "rest_time", R::kMahonySetup, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mahony.rest.min_s; }),
      M::number("mahony.rest.bias_tau_s", "rest_bias_tau", R::kMahonySetup, Q::kTime, "s", 0,
                false, [](P& p) { return &p.mahony.rest.bias_tau_s; }),
      M::flag("mahony.accel_rejection.enabled", "accel_rejection", R::kMahonySetup,
              [](P& p) { return &p.mahony.accel_rejection.enabled; }),
      M::number("mahony.accel_rejection.angle_tol_rad", "accel_rejection_angle", R::kMahonySetup,
                Q::kAngle, "rad", 0, true,
                [](P& p) { return &p.mahony.accel_rejection.angle_tol_rad; }),
      M::number("mahony.accel_rejection.recovery_trigger_s", "accel_recovery_trigger",
                R::kMahonySetup, Q::kTime, "s", 0, true,
                [](P& p) { return &p.mahony.accel_rejection.recovery_trigger_s; }),
      M::number("mahony.accel_rejection.recovery_ratio", "accel_recovery_ratio", R::kMahonySetup,
                Q::kNumber, "", 0, true,
                [](P& p) { return &p.mahony.accel_rejection.recovery_ratio; }),
      M::flag("mahony.mag_disturbance.enabled", "mag_rejection", R::kMahonySetup,
              [](P& p) { return &p.mahony.mag_disturbance.enabled; }),
      M::number("mahony.mag_disturbance.norm_tol", "mag_norm_tol", R::kMahonySetup, Q::kNumber,
                "", 0, true, [](P& p) { return &p.mahony.mag_disturbance.norm_tol; }),
      M::number("mahony.mag_disturbance.dip_tol_rad", "mag_dip_tol", R::kMahonySetup, Q::kAngle,
                "rad", 0, true, [](P& p) { return &p.mahony.mag_disturbance.dip_tol_rad; }),
      M::number("mahony.mag_disturbance.hysteresis", "mag_hysteresis", R::kMahonySetup,
                Q::kNumber, "", 0, true,
                [](P& p) { return &p.mahony.mag_disturbance.hysteresis; }, 1),
      M::number("mahony.mag_disturbance.undisturbed_min_s", "mag_undisturbed_time",
                R::kMahonySetup, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mahony.mag_disturbance.undisturbed_min_s; }),
      M::number("mahony.mag_disturbance.ref_tau_s", "mag_ref_tau", R::kMahonySetup, Q::kTime, "s",
                0, false, [](P& p) { return &p.mahony.mag_disturbance.ref_tau_s; }),
      M::number("mahony.mag_disturbance.new_field_s", "mag_new_field_time", R::kMahonySetup,
                Q::kTime, "s", 0, false,
                [](P& p) { return &p.mahony.mag_disturbance.new_field_s; }),
      // The EKF's gyro input depends on Mahony's state, so it is a Mahony-side switch.
      M::flag("ekf_uses_bias_corrected_gyro", "ekf_bias_corrected_gyro", R::kMahonySetup,
              [](P& p) { return &p.ekf_uses_bias_corrected_gyro; }),
      M::vector("ekf.q_rad2_s", "ekf_q", R::kEkf, "rad^2/s", [](P& p) { return &p.ekf.q_rad2_s; }),
      M::vector("ekf.r0_rad2", "ekf_r0", R::kEkf, "rad^2", [](P& p) { return &p.ekf.r0_rad2; }),
      M::number("ekf.r_accel_gain", "r_accel_gain", R::kEkf, Q::kNumber, "", 0, false,
                [](P& p) { return &p.ekf.r_accel_gain; }),
      M::number("ekf.r_accel_deadzone", "r_accel_deadzone", R::kEkf, Q::kNumber, "", 0, false,
                [](P& p) { return &p.ekf.r_accel_deadzone; }),
      M::number("ekf.r_tilt_rejected_scale", "r_tilt_rejected_scale", R::kEkfShared, Q::kNumber,
                "", 0, true, [](P& p) { return &p.ekf.r_tilt_rejected_scale; }),
      M::number("ekf.r_heading_rejected_scale", "r_heading_rejected_scale", R::kEkfShared,
                Q::kNumber, "", 0, true, [](P& p) { return &p.ekf.r_heading_rejected_scale; }),
      M::number("ekf.gravity_mps2", nullptr, R::kEkfShared, Q::kAcceleration, "m/s^2", 0, true,
                [](P& p) { return &p.ekf.gravity_mps2; }),
      M::vector("ekf.p0_rad2", nullptr, R::kEkfShared, "rad^2",
                [](P& p) { return &p.ekf.p0_rad2; }),
      M::number("ekf.gimbal_pitch_rad", nullptr, R::kEkfShared, Q::kAngle, "rad", 0, true,
                [](P& p) { return &p.ekf.gimbal_pitch_rad; }),
  };
};

// f(path, field, role) for every field; field is T, bool or Vec3<T> (const if P is const).
template <typename P, typename F>
void forEachParam(P& p, F&& f) {
  using T = std::remove_cv_t<std::remove_reference_t<decltype(p.mahony.kp)>>;
  forEachField<MahonyEkfFields<T>>(p, [&](const auto& e, auto& v) { f(e.path, v, e.role); });
}

// f(path, field of a, the same field of b, role) for every field of two parameter sets.
template <typename T, typename F>
void forEachParamPair(const MahonyEkfParams<T>& a, const MahonyEkfParams<T>& b, F&& f) {
  auto& ma = const_cast<MahonyEkfParams<T>&>(a);  // accessors take a mutable set
  auto& mb = const_cast<MahonyEkfParams<T>&>(b);
  for (const auto& e : MahonyEkfFields<T>::kFields) {
    switch (e.kind) {
      case FieldKind::kNumber:
        f(e.path, std::as_const(*e.number(ma)), std::as_const(*e.number(mb)), e.role);
        break;
      case FieldKind::kFlag:
        f(e.path, std::as_const(*e.flag(ma)), std::as_const(*e.flag(mb)), e.role);
        break;
      case FieldKind::kVector:
        f(e.path, std::as_const(*e.vector(ma)), std::as_const(*e.vector(mb)), e.role);
        break;
    }
  }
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
// The parameters' table, entry by entry: its fields' bytes and the 3 padding bytes after each of
// its 5 bools (each followed by a float) are the whole struct, so a field missing from the table
// or listed twice stops the build.
static_assert(listedBytes<MahonyEkfFields<float>>() + 3 * 5 == sizeof(MahonyEkfParams<float>));
static_assert(countFields<MahonyEkfFields<float>>(FieldRole::kFilter) == 0);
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
