// The shape of a filter's parameter table (fusion/mahony_ekf_fields.hpp, madgwick_fields.hpp,
// vqf_fields.hpp): every field of the filter's Params once, with its member path, its key in a
// [fusion] table, its unit, the bounds a file's value must meet and its role in the replays.
// The readers, the tuner, the best.toml writer, the stream format and the firmware's build-time
// header walk these tables instead of lists of their own.
#pragma once

#include <cstddef>
#include <limits>
#include <type_traits>
#include <utility>

#include "fusion/scalar.hpp"

namespace armtwin::fusion {

// What a parameter changes. For the Mahony-EKF: Mahony's gains (what the tuner varies; the SIMD
// lanes replay them per set), the rest of Mahony's setup (a Mahony run depends on it; shared
// across lanes), the EKF's per-set parameters, and the EKF's shared ones. kFilter: a parameter of
// a filter that is neither cached nor run in lanes (Madgwick, VQF).
enum class FieldRole { kMahonyGain, kMahonySetup, kEkf, kEkfShared, kFilter };

// True for the fields every set replayed in one pack of SIMD lanes must share.
constexpr bool sharedAcrossLanes(FieldRole r) {
  return r == FieldRole::kMahonySetup || r == FieldRole::kEkfShared;
}
// True for the fields a Mahony run depends on (what a cache of Mahony's half is keyed on).
constexpr bool setsMahony(FieldRole r) {
  return r == FieldRole::kMahonyGain || r == FieldRole::kMahonySetup;
}

// The field's type: T, bool, or Vec3<T> (one value per Euler angle).
enum class FieldKind { kNumber, kFlag, kVector };

// How a file gives the value: a plain number in the field's SI unit, or a quantity with a unit
// of this dimension ("2 deg/s", "1.5 s"), converted to the SI unit.
enum class FieldQuantity { kNumber, kAngle, kAngularRate, kTime, kAcceleration, kMagneticField };

inline constexpr double kNoMax = std::numeric_limits<double>::infinity();

// One field of the parameters P (scalar T). Exactly one accessor, that of `kind`, is set.
template <typename P, typename T>
struct ParamField {
  const char* path;   // member path in P, e.g. "mahony.kp"
  const char* key;    // key in a [fusion] table; nullptr: no fusion file sets it (the site's,
                      // the node's, or fixed)
  FieldRole role;
  FieldKind kind;
  FieldQuantity quantity;
  const char* unit;   // the field's SI unit ("" for a ratio, a count or a flag)
  double min;         // a file's value must be at least min (min_strict: above it); every
  bool min_strict;    //   element of a vector above it
  double max;         // and at most max
  T* (*number)(P&);
  bool* (*flag)(P&);
  Vec3<T>* (*vector)(P&);
};

// Entry makers for a table of P's fields.
template <typename P, typename T>
struct ParamFieldMaker {
  using Field = ParamField<P, T>;
  static constexpr Field number(const char* path, const char* key, FieldRole role,
                                FieldQuantity q, const char* unit, double min, bool min_strict,
                                T* (*field)(P&), double max = kNoMax) {
    return {path, key, role, FieldKind::kNumber, q, unit, min, min_strict, max, field, nullptr,
            nullptr};
  }
  static constexpr Field flag(const char* path, const char* key, FieldRole role,
                              bool* (*field)(P&)) {
    return {path, key, role, FieldKind::kFlag, FieldQuantity::kNumber, "", 0, false, kNoMax,
            nullptr, field, nullptr};
  }
  // A covariance per angle: every element above 0.
  static constexpr Field vector(const char* path, const char* key, FieldRole role,
                                const char* unit, Vec3<T>* (*field)(P&)) {
    return {path, key, role, FieldKind::kVector, FieldQuantity::kNumber, unit, 0, true, kNoMax,
            nullptr, nullptr, field};
  }
};

// A table is a struct with `Params`, `Scalar` and `static constexpr ParamField<Params, Scalar>
// kFields[]`: a FieldTable with the entries of its filter.
template <typename P, typename T>
struct FieldTable : ParamFieldMaker<P, T> {
  using Params = P;
  using Scalar = T;
  using Field = ParamField<P, T>;
  // The node's magnetometer switch and the site's declination, which every filter has: no
  // [fusion] key (a scenario sets them, a fusion file keeps them); the declination in +-pi.
  static constexpr Field magnetometerSwitch(const char* path, FieldRole role,
                                            bool* (*field)(P&)) {
    return ParamFieldMaker<P, T>::flag(path, nullptr, role, field);
  }
  static constexpr Field declination(const char* path, FieldRole role, T* (*field)(P&)) {
    return ParamFieldMaker<P, T>::number(path, nullptr, role, FieldQuantity::kAngle, "rad",
                                         -3.14159265358979323846, false, field,
                                         3.14159265358979323846);
  }
};

// f(entry, field) for every entry of Table::kFields, in its order; field is T&, bool& or
// Vec3<T>& (const if P is const).
template <typename Table, typename P, typename F>
void forEachField(P& p, F&& f) {
  using Params = typename Table::Params;
  auto& q = const_cast<Params&>(static_cast<const Params&>(p));  // accessors take a mutable set
  for (const auto& e : Table::kFields) {
    auto pass = [&](auto* v) {
      if constexpr (std::is_const_v<P>) {
        f(e, std::as_const(*v));
      } else {
        f(e, *v);
      }
    };
    switch (e.kind) {
      case FieldKind::kNumber:
        pass(e.number(q));
        break;
      case FieldKind::kFlag:
        pass(e.flag(q));
        break;
      case FieldKind::kVector:
        pass(e.vector(q));
        break;
    }
  }
}

// The bytes of the fields Table::kFields lists (padding not counted): with a struct's padding,
// its size when the table lists every field once.
template <typename Table>
constexpr std::size_t listedBytes() {
  using S = typename Table::Scalar;
  std::size_t n = 0;
  for (const auto& e : Table::kFields)
    n += e.kind == FieldKind::kNumber ? sizeof(S)
         : e.kind == FieldKind::kFlag ? sizeof(bool)
                                      : sizeof(Vec3<S>);
  return n;
}

// The number of entries of Table::kFields with role r.
template <typename Table>
constexpr int countFields(FieldRole r) {
  int n = 0;
  for (const auto& e : Table::kFields) n += e.role == r ? 1 : 0;
  return n;
}

}  // namespace armtwin::fusion
