// The filters' parameter tables (fusion/param_fields.hpp and the *_fields.hpp beside each filter):
// each lists every field of its Params once, the walks visit them in that order, and the keys and
// roles are those the documentation and the SIMD lanes rely on.
#include "fusion/madgwick_fields.hpp"
#include "fusion/mahony_ekf_fields.hpp"
#include "fusion/vqf_fields.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>
#include <vector>

namespace armtwin::fusion {
namespace {

// Byte i of a Params object: the index of the table entry whose field holds it, -1 if none.
template <typename Table>
std::vector<int> byte_owners(std::string& error) {
  using P = typename Table::Params;
  using T = typename Table::Scalar;
  P p{};
  const auto* base = reinterpret_cast<const unsigned char*>(&p);
  std::vector<int> owner(sizeof(P), -1);
  int index = 0;
  for (const auto& e : Table::kFields) {
    const void* field = nullptr;
    size_t size = 0;
    switch (e.kind) {
      case FieldKind::kNumber:
        field = e.number(p), size = sizeof(T);
        break;
      case FieldKind::kFlag:
        field = e.flag(p), size = sizeof(bool);
        break;
      case FieldKind::kVector:
        field = e.vector(p), size = sizeof(Vec3<T>);
        break;
    }
    const auto offset = static_cast<const unsigned char*>(field) - base;
    for (size_t b = 0; b < size; ++b) {
      const size_t at = static_cast<size_t>(offset) + b;
      if (at >= owner.size()) {
        error += std::string(e.path) + " lies outside the struct; ";
      } else if (owner[at] >= 0) {
        error += std::string(e.path) + " overlaps " + Table::kFields[owner[at]].path + "; ";
      } else {
        owner[at] = index;
      }
    }
    ++index;
  }
  return owner;
}

// Every byte of Params is a listed field's, or padding right after a bool (the only padding
// these structs of floats, Vec3 and bools have).
template <typename Table>
void expect_covers_struct() {
  std::string error;
  const std::vector<int> owner = byte_owners<Table>(error);
  EXPECT_EQ(error, "");
  int last = -1;
  for (size_t at = 0; at < owner.size(); ++at) {
    if (owner[at] >= 0) {
      last = owner[at];
      continue;
    }
    ASSERT_GE(last, 0) << "byte " << at << " before any field";
    EXPECT_EQ(Table::kFields[last].kind, FieldKind::kFlag)
        << "byte " << at << " after " << Table::kFields[last].path << " belongs to no field";
  }
}

template <typename Table>
std::vector<std::string> keys_of() {
  std::vector<std::string> keys;
  for (const auto& e : Table::kFields)
    if (e.key) keys.emplace_back(e.key);
  return keys;
}

template <typename Table>
void expect_unique_paths_and_keys() {
  std::set<std::string> paths, keys;
  for (const auto& e : Table::kFields) {
    EXPECT_TRUE(paths.insert(e.path).second) << e.path;
    if (e.key) {
      EXPECT_TRUE(keys.insert(e.key).second) << e.key;
    }
  }
}

TEST(ParamFields, GivenEachFiltersTableWhenItsFieldsAreLaidOverTheStructThenTheyCoverItOnce) {
  // GIVEN the tables of the Mahony-EKF (float and double), Madgwick and VQF
  // WHEN each entry's field is located in a Params object
  // THEN no two overlap and every byte is a field's or a bool's padding
  expect_covers_struct<MahonyEkfFields<float>>();
  expect_covers_struct<MahonyEkfFields<double>>();
  expect_covers_struct<MadgwickFields<float>>();
  expect_covers_struct<MadgwickFields<double>>();
  expect_covers_struct<VqfFields<float>>();
  expect_covers_struct<VqfFields<double>>();
  // AND paths and keys are unique within a table
  expect_unique_paths_and_keys<MahonyEkfFields<float>>();
  expect_unique_paths_and_keys<MadgwickFields<float>>();
  expect_unique_paths_and_keys<VqfFields<float>>();
}

TEST(ParamFields, GivenTheMahonyEkfTableThenItsKeysAreTheDocumentedFusionKeysInTheReadersOrder) {
  // The [fusion] keys of docs/fusion.md ("Robust fusion" and the list after it), a band's
  // maximum after its minimum.
  const std::vector<std::string> documented = {
      "kp", "ki", "integral_limit", "accel_min", "accel_max", "mag_min", "mag_max", "mag_max_age",
      "mag_gain_ratio", "mag_rate_max", "rest_bias", "rest_lp_tau", "rest_gyro_tol",
      "rest_accel_tol", "rest_rate_max", "rest_time", "rest_bias_tau", "accel_rejection",
      "accel_rejection_angle", "accel_recovery_trigger", "accel_recovery_ratio", "mag_rejection",
      "mag_norm_tol", "mag_dip_tol", "mag_hysteresis", "mag_undisturbed_time", "mag_ref_tau",
      "mag_new_field_time", "ekf_bias_corrected_gyro", "ekf_q", "ekf_r0", "r_accel_gain",
      "r_accel_deadzone", "r_tilt_rejected_scale", "r_heading_rejected_scale"};
  EXPECT_EQ(keys_of<MahonyEkfFields<float>>(), documented);
  EXPECT_EQ(keys_of<MadgwickFields<float>>(),
            (std::vector<std::string>{"madgwick_beta", "madgwick_zeta"}));
  EXPECT_EQ(keys_of<VqfFields<float>>(),
            (std::vector<std::string>{"vqf_tau_acc", "vqf_tau_mag", "vqf_motion_bias_estimation",
                                      "vqf_rest_bias_estimation",
                                      "vqf_mag_disturbance_rejection"}));
}

TEST(ParamFields, GivenTheRolesThenThePerSetFieldsAreTheOnesTheLanesLoad) {
  // GIVEN the fields the SIMD lanes hold per set (experiments/tuning/lanes/lane_replay.cpp):
  // Mahony's gains and the EKF's noise and adaptive-R coefficients
  const std::set<std::string> per_set = {"mahony.kp",       "mahony.ki",
                                         "mahony.integral_limit_rad_s",
                                         "ekf.q_rad2_s",    "ekf.r0_rad2",
                                         "ekf.r_accel_gain", "ekf.r_accel_deadzone"};
  // WHEN the table's roles say which fields every set of a pack must share
  std::set<std::string> not_shared;
  for (const auto& e : MahonyEkfFields<float>::kFields)
    if (!sharedAcrossLanes(e.role)) not_shared.insert(e.path);
  // THEN exactly those may differ between lanes
  EXPECT_EQ(not_shared, per_set);
  EXPECT_EQ(countFields<MahonyEkfFields<float>>(FieldRole::kMahonyGain), 3);
  EXPECT_EQ(countFields<MahonyEkfFields<float>>(FieldRole::kEkf), 4);
  // AND a Mahony run depends on the Mahony-side fields only: none of the EKF's
  for (const auto& e : MahonyEkfFields<float>::kFields)
    EXPECT_EQ(setsMahony(e.role), std::string(e.path).rfind("ekf.", 0) != 0) << e.path;
}

TEST(ParamFields, GivenTwoSetsWhenWalkedInPairsThenEachFieldMeetsItsCounterpart) {
  // GIVEN a set whose every float field holds its own index, and a copy with each index + 0.5
  using P = MahonyEkfParams<float>;
  P a{}, b{};
  float i = 0;
  forEachParam(a, [&](const char*, auto& v, FieldRole) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, float>) v = i;
    if constexpr (std::is_same_v<V, Vec3<float>>) v = Vec3<float>(i, i, i);
    i += 1;
  });
  i = 0;
  forEachParam(b, [&](const char*, auto& v, FieldRole) {
    using V = std::decay_t<decltype(v)>;
    if constexpr (std::is_same_v<V, float>) v = i + 0.5f;
    if constexpr (std::is_same_v<V, Vec3<float>>) v = Vec3<float>(i + 0.5f, i, i);
    i += 1;
  });
  // THEN the walk reached the fields at their table positions (three checked by name)
  EXPECT_EQ(a.mahony.kp, 0.0f);
  EXPECT_EQ(a.mahony.integral_limit_rad_s, 2.0f);
  const auto n_fields = std::size(MahonyEkfFields<float>::kFields);
  EXPECT_EQ(a.ekf.gimbal_pitch_rad, static_cast<float>(n_fields - 1));
  // WHEN walked in pairs THEN each float of b is its counterpart of a plus 0.5
  int pairs = 0;
  forEachParamPair(a, b, [&](const char* path, const auto& va, const auto& vb, FieldRole) {
    using V = std::decay_t<decltype(va)>;
    if constexpr (std::is_same_v<V, float>) {
      EXPECT_EQ(vb, va + 0.5f) << path;
    } else if constexpr (std::is_same_v<V, Vec3<float>>) {
      EXPECT_EQ(vb.x(), va.x() + 0.5f) << path;
    }
    ++pairs;
  });
  EXPECT_EQ(pairs, static_cast<int>(n_fields));
}

}  // namespace
}  // namespace armtwin::fusion
