// Every field of VqfParams once, as fusion/mahony_ekf_fields.hpp lists the Mahony-EKF's: path,
// [fusion] key, unit and bounds. The static_assert fails the build when the struct grows without
// its list.
#pragma once

#include "fusion/param_fields.hpp"
#include "fusion/vqf.hpp"

namespace armtwin::fusion {

// Only the time constants and the three switches have keys; the rest keep the paper's values.
// The declination and the magnetometer switch are the Mahony-EKF's site values, shared by a
// [fusion] table with every filter. Fields in deg or deg/s are plain numbers in that unit.
template <typename T>
struct VqfFields : FieldTable<VqfParams<T>, T> {
  using P = VqfParams<T>;
  using M = FieldTable<P, T>;
  using R = FieldRole;
  using Q = FieldQuantity;
  static constexpr ParamField<P, T> kFields[] = {
      M::number("tau_acc_s", "vqf_tau_acc", R::kFilter, Q::kTime, "s", 0, true,
                [](P& p) { return &p.tau_acc_s; }),
      M::number("tau_mag_s", "vqf_tau_mag", R::kFilter, Q::kTime, "s", 0, true,
                [](P& p) { return &p.tau_mag_s; }),
      M::magnetometerSwitch("use_magnetometer", R::kFilter,
                            [](P& p) { return &p.use_magnetometer; }),
      M::flag("motion_bias_est", "vqf_motion_bias_estimation", R::kFilter,
              [](P& p) { return &p.motion_bias_est; }),
      M::flag("rest_bias_est", "vqf_rest_bias_estimation", R::kFilter,
              [](P& p) { return &p.rest_bias_est; }),
      M::flag("mag_dist_rejection", "vqf_mag_disturbance_rejection", R::kFilter,
              [](P& p) { return &p.mag_dist_rejection; }),
      M::number("bias_sigma_init_deg_s", nullptr, R::kFilter, Q::kNumber, "deg/s", 0, false,
                [](P& p) { return &p.bias_sigma_init_deg_s; }),
      M::number("bias_forgetting_time_s", nullptr, R::kFilter, Q::kTime, "s", 0, true,
                [](P& p) { return &p.bias_forgetting_time_s; }),
      M::number("bias_clip_deg_s", nullptr, R::kFilter, Q::kNumber, "deg/s", 0, false,
                [](P& p) { return &p.bias_clip_deg_s; }),
      M::number("bias_sigma_motion_deg_s", nullptr, R::kFilter, Q::kNumber, "deg/s", 0, false,
                [](P& p) { return &p.bias_sigma_motion_deg_s; }),
      M::number("bias_vertical_forgetting", nullptr, R::kFilter, Q::kNumber, "", 0, false,
                [](P& p) { return &p.bias_vertical_forgetting; }),
      M::number("bias_sigma_rest_deg_s", nullptr, R::kFilter, Q::kNumber, "deg/s", 0, false,
                [](P& p) { return &p.bias_sigma_rest_deg_s; }),
      M::number("rest_min_t_s", nullptr, R::kFilter, Q::kTime, "s", 0, false,
                [](P& p) { return &p.rest_min_t_s; }),
      M::number("rest_filter_tau_s", nullptr, R::kFilter, Q::kTime, "s", 0, true,
                [](P& p) { return &p.rest_filter_tau_s; }),
      M::number("rest_th_gyr_deg_s", nullptr, R::kFilter, Q::kNumber, "deg/s", 0, false,
                [](P& p) { return &p.rest_th_gyr_deg_s; }),
      M::number("rest_th_acc_mps2", nullptr, R::kFilter, Q::kAcceleration, "m/s^2", 0, false,
                [](P& p) { return &p.rest_th_acc_mps2; }),
      M::number("mag_current_tau_s", nullptr, R::kFilter, Q::kTime, "s", -kNoMax, false,
                [](P& p) { return &p.mag_current_tau_s; }),  // <= 0: no low-pass
      M::number("mag_ref_tau_s", nullptr, R::kFilter, Q::kTime, "s", 0, true,
                [](P& p) { return &p.mag_ref_tau_s; }),
      M::number("mag_norm_th", nullptr, R::kFilter, Q::kNumber, "", 0, true,
                [](P& p) { return &p.mag_norm_th; }),
      M::number("mag_dip_th_deg", nullptr, R::kFilter, Q::kNumber, "deg", 0, true,
                [](P& p) { return &p.mag_dip_th_deg; }),
      M::number("mag_new_time_s", nullptr, R::kFilter, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mag_new_time_s; }),
      M::number("mag_new_first_time_s", nullptr, R::kFilter, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mag_new_first_time_s; }),
      M::number("mag_new_min_gyr_deg_s", nullptr, R::kFilter, Q::kNumber, "deg/s", 0, false,
                [](P& p) { return &p.mag_new_min_gyr_deg_s; }),
      M::number("mag_min_undisturbed_time_s", nullptr, R::kFilter, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mag_min_undisturbed_time_s; }),
      M::number("mag_max_rejection_time_s", nullptr, R::kFilter, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mag_max_rejection_time_s; }),
      M::number("mag_rejection_factor", nullptr, R::kFilter, Q::kNumber, "", 0, true,
                [](P& p) { return &p.mag_rejection_factor; }),
      M::declination("declination_rad", R::kFilter, [](P& p) { return &p.declination_rad; }),
  };
};

// The table's fields are the whole struct: 4-byte floats and its four bools packed into one
// 4-byte slot between them (host and Cortex-M4 alike).
static_assert(listedBytes<VqfFields<float>>() == sizeof(VqfParams<float>));

}  // namespace armtwin::fusion
