// The score of one tick, written once: what the runner, the tuner's stream replay and its SIMD
// lanes, and the twin's recordings add per node, method and scored tick (docs/metrics.md).
#pragma once

#include "experiments/scoring/metrics.hpp"

#include "fusion/quaternion.hpp"

#include <Eigen/Geometry>

#include <array>

namespace armtwin::experiments {

// Errors of one node's estimate by one method, in rad.
struct NodeScore {
  std::array<RunningStats, 3> rpy;  // estimate - truth per Euler angle, wrapped to +-pi
  std::array<DriftFit, 3> drift;    // slope of those errors
  RunningStats total, heading, inclination;
};

// The paper's z-y-x Euler angles (roll, pitch, yaw) [rad] as q_WS: the fusion's own formula
// (fusion::fromEuler) in double, on any value type (the lanes give theirs).
template <typename V>
inline fusion::Quat<V> from_rpy_of(V roll_rad, V pitch_rad, V yaw_rad) {
  return fusion::fromEuler(fusion::EulerAngles<V>{roll_rad, pitch_rad, yaw_rad});
}
inline Eigen::Quaterniond from_rpy(const float rpy[3]) {
  const fusion::Quat<double> q = from_rpy_of(
      static_cast<double>(rpy[0]), static_cast<double>(rpy[1]), static_cast<double>(rpy[2]));
  return Eigen::Quaterniond(q.w, q.x, q.y, q.z);
}

// The quaternion part of a tick's score on any value type (functions M): total, heading and
// inclination of q_est against the truth, added with one count.
template <typename M, typename V>
struct AttitudeSums {
  int64_t n = 0;
  RunningSums<M, V> total, heading, inclination;
  void add(const fusion::Quat<V>& q_est_WS, const fusion::Quat<double>& q_true_WS) {
    const AttitudeErrorOf<V> e = attitude_error_of<M>(q_est_WS, q_true_WS);
    ++n;
    total.add(e.total_rad, n);
    heading.add(e.heading_rad, n);
    inclination.add(e.inclination_rad, n);
  }
};

// What a tick scores: the per-angle errors and their drift, the quaternion errors, or both.
struct TickParts {
  bool euler = true;
  bool quaternion = true;
};

// Adds one scored tick at time t_s: the Euler angles rpy_est [rad] against rpy_true (wrapped
// errors and drift) and q_est against q_true. rpy_est and rpy_true are read only for the Euler
// part.
inline void score_tick(NodeScore& ns, double t_s, const float* rpy_est_rad,
                       const Eigen::Quaterniond& q_est_WS, const double* rpy_true_rad,
                       const Eigen::Quaterniond& q_true_WS, TickParts parts = {}) {
  if (parts.euler) {
    for (int a = 0; a < 3; ++a) {
      const double e = wrap_pi(static_cast<double>(rpy_est_rad[a]) - rpy_true_rad[a]);
      ns.rpy[a].add(e);
      ns.drift[a].add(t_s, e);
    }
  }
  if (parts.quaternion) {
    const AttitudeError ae = attitude_error(q_est_WS, q_true_WS);
    ns.total.add(ae.total_rad);
    ns.heading.add(ae.heading_rad);
    ns.inclination.add(ae.inclination_rad);
  }
}

}  // namespace armtwin::experiments
