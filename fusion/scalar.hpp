// The one scalar switch of the fusion code and the small value types every filter shares.
// Computation only: no I/O, no heap, no exceptions, no RTTI (this header cross-compiles for the
// Cortex-M4F). Frames and units follow README "Frames and units".
#pragma once

#include <Eigen/Core>

#include <cstring>

namespace armtwin::fusion {

// The scalar the firmware runs on: float on the MCU. A host build may define
// ARMTWIN_FUSION_SCALAR_DOUBLE to make the alias double; every filter is a template on the scalar,
// so the host can also instantiate both side by side (the tests do).
#ifdef ARMTWIN_FUSION_SCALAR_DOUBLE
using Scalar = double;
#else
using Scalar = float;
#endif

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;
template <typename T>
using Mat3 = Eigen::Matrix<T, 3, 3>;

// Hamilton quaternion, stored w-x-y-z. As an attitude q_WS it rotates S-vectors into W:
// v_W = q_WS * v_S * conj(q_WS). A plain struct (not Eigen::Quaternion) so that the arithmetic
// order is ours and identical on host (SSE) and target.
template <typename T>
struct Quat {
  T w = T(1);
  T x = T(0);
  T y = T(0);
  T z = T(0);
};

// z-y-x Euler angles of q_WS (paper eqs 6-8): q_WS = Rz(yaw) * Ry(pitch) * Rx(roll).
// roll and yaw in (-pi, pi], pitch in [-pi/2, pi/2].
template <typename T>
struct EulerAngles {
  T roll_rad = T(0);
  T pitch_rad = T(0);
  T yaw_rad = T(0);
};

// True if a and b hold the same bits: unlike ==, -0 differs from +0 and a NaN equals its copy.
// For comparing parameter sets exactly (the host's tools); no filter step uses it.
template <typename T>
inline bool sameBits(T a, T b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

}  // namespace armtwin::fusion
