// The filters' guard against non-finite numbers: no NaN or infinity leaves a filter, whatever
// its inputs. x * 0 is +-0 for every finite x and NaN for an infinity or a NaN, so the sum of
// such products is zero exactly when every value is finite: no overflow whatever the
// magnitudes, a multiply and an add per value, and no effect on a finite step's arithmetic
// (the probe's result is only compared).
#pragma once

#include <cstdint>

#include "fusion/scalar.hpp"

namespace armtwin::fusion {

template <typename T>
inline T finiteProbe(const Vec3<T>& v) {
  return v.x() * T(0) + v.y() * T(0) + v.z() * T(0);
}

template <typename T>
inline T finiteProbe(const Quat<T>& q) {
  return q.w * T(0) + q.x * T(0) + q.y * T(0) + q.z * T(0);
}

// True if the probe sum is zero (every probed value finite).
template <typename T>
inline bool probeFinite(T probe) {
  return probe == T(0);
}

// What a filter's guard did since its construction (kept outside the filter's State).
struct FiniteGuardCounters {
  uint32_t state_resets = 0;  // steps with a non-finite result or gyro/dt: the filter restarted
};

}  // namespace armtwin::fusion
