// Every field of MadgwickParams once, as fusion/mahony_ekf_fields.hpp lists the Mahony-EKF's:
// path, [fusion] key, unit and bounds. The static_assert fails the build when the struct grows
// without its list.
#pragma once

#include "fusion/madgwick.hpp"
#include "fusion/param_fields.hpp"

namespace armtwin::fusion {

// The gates, the declination and the magnetometer switch have no key: a [fusion] table shares
// the Mahony-EKF's site values with every filter, and the gates keep their defaults.
template <typename T>
struct MadgwickFields : FieldTable<MadgwickParams<T>, T> {
  using P = MadgwickParams<T>;
  using M = FieldTable<P, T>;
  using R = FieldRole;
  using Q = FieldQuantity;
  static constexpr ParamField<P, T> kFields[] = {
      M::number("beta_rad_s", "madgwick_beta", R::kFilter, Q::kAngularRate, "rad/s", 0, false,
                [](P& p) { return &p.beta_rad_s; }),
      M::number("zeta_rad_s2", "madgwick_zeta", R::kFilter, Q::kNumber, "rad/s^2", 0, false,
                [](P& p) { return &p.zeta_rad_s2; }),
      M::magnetometerSwitch("use_magnetometer", R::kFilter,
                            [](P& p) { return &p.use_magnetometer; }),
      M::number("accel_min_mps2", nullptr, R::kFilter, Q::kAcceleration, "m/s^2", 0, false,
                [](P& p) { return &p.accel_min_mps2; }),
      M::number("accel_max_mps2", nullptr, R::kFilter, Q::kAcceleration, "m/s^2", 0, true,
                [](P& p) { return &p.accel_max_mps2; }),
      M::number("mag_min_uT", nullptr, R::kFilter, Q::kMagneticField, "uT", 0, false,
                [](P& p) { return &p.mag_min_uT; }),
      M::number("mag_max_uT", nullptr, R::kFilter, Q::kMagneticField, "uT", 0, true,
                [](P& p) { return &p.mag_max_uT; }),
      M::number("mag_max_age_s", nullptr, R::kFilter, Q::kTime, "s", 0, false,
                [](P& p) { return &p.mag_max_age_s; }),
      M::declination("declination_rad", R::kFilter, [](P& p) { return &p.declination_rad; }),
  };
};

// The table's fields and the 3 padding bytes after its one bool (followed by a float) are the
// whole struct (4-byte floats, host and Cortex-M4 alike).
static_assert(listedBytes<MadgwickFields<float>>() + 3 == sizeof(MadgwickParams<float>));

}  // namespace armtwin::fusion
