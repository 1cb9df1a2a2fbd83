// Error metrics of an attitude estimate against truth. Streaming accumulators keep memory constant
// however long the run; the quaternion split follows the BROAD benchmark (Laidig et al. 2021).
#pragma once

#include "fusion/quaternion.hpp"

#include <Eigen/Geometry>

#include <cmath>

#include <cstdint>
#include <limits>
#include <vector>

namespace armtwin::experiments {

// Wraps an angle to (-pi, pi].
double wrap_pi(double a_rad);

// The elementary functions of the scoring arithmetic on doubles: the portable ones of fusion/, so
// that the tuner's SIMD lanes (experiments/tuning/lanes), which give their own on four doubles,
// reproduce every score bit for bit.
struct ScoreMath {
  static double sqrt(double v) { return fusion::pm::sqrt(v); }
  static double atan2(double y, double x) { return fusion::pm::atan2(y, x); }
  static double fabs(double v) { return std::fabs(v); }
  static double max(double a, double b) { return a < b ? b : a; }  // std::max
};

// The sums of RunningStats on any value type V with its functions M (a double, or lanes of
// doubles that share one count). add(x, n): n counts the values including x.
template <typename M, typename V>
struct RunningSums {
  V mean{}, m2{}, sum_sq{}, max_abs{};
  void add(V x, int64_t n) {
    const V d = x - mean;
    mean += d / static_cast<double>(n);
    m2 += d * (x - mean);
    sum_sq += x * x;
    max_abs = M::max(max_abs, M::fabs(x));
  }
};

// Mean, RMS, largest magnitude and standard deviation of a stream of values (Welford's update, so
// the variance stays accurate over millions of samples).
class RunningStats {
 public:
  void add(double x) { s_.add(x, ++n_); }
  int64_t count() const { return n_; }
  double mean() const { return n_ ? s_.mean : 0.0; }
  double rms() const;
  double max_abs() const { return s_.max_abs; }
  double stddev() const;  // population standard deviation (divides by n)
  // The accumulator add() would have built with these sums, for copies kept elsewhere (the
  // tuner's SIMD lanes run add()'s arithmetic per lane).
  static RunningStats from_sums(int64_t n, double mean, double m2, double sum_sq, double max_abs);

 private:
  int64_t n_ = 0;
  RunningSums<ScoreMath, double> s_;
};

// The rotation between an estimate and the truth, both sensor-to-world (q_WS), split into the
// part about the world's vertical (heading) and the rest (inclination).
struct AttitudeError {
  double total_rad = 0.0;
  double heading_rad = 0.0;
  double inclination_rad = 0.0;
};
// q_err = q_est ⊗ conj(q_true), expressed in W; sign- and scale-invariant (neither needs to be
// unit): total = 2 atan2(|v|, |w|), heading = 2 atan2(|z|, |w|),
// inclination = 2 atan2(sqrt(x^2 + y^2), sqrt(w^2 + z^2)).
AttitudeError attitude_error(const Eigen::Quaterniond& q_est_WS,
                             const Eigen::Quaterniond& q_true_WS);

// attitude_error on any value type V of q_est (functions M; the truth is shared): every angle an
// atan2 of two norms of q_err's parts, so small errors keep their precision (acos near 1 does
// not), in a fixed order of operations.
template <typename V>
struct AttitudeErrorOf {
  V total_rad, heading_rad, inclination_rad;
};
template <typename M, typename V>
inline AttitudeErrorOf<V> attitude_error_of(const fusion::Quat<V>& q_est_WS,
                                            const fusion::Quat<double>& q_true_WS) {
  const fusion::Quat<double> c = fusion::conjugate(q_true_WS);
  const fusion::Quat<V>& a = q_est_WS;
  // fusion::multiply(a, c).
  const V ew = a.w * c.w - a.x * c.x - a.y * c.y - a.z * c.z;
  const V ex = a.w * c.x + a.x * c.w + a.y * c.z - a.z * c.y;
  const V ey = a.w * c.y - a.x * c.z + a.y * c.w + a.z * c.x;
  const V ez = a.w * c.z + a.x * c.y - a.y * c.x + a.z * c.w;
  const V w = M::fabs(ew);  // q and -q are the same rotation
  const V z = M::fabs(ez);
  const V xy2 = ex * ex + ey * ey;
  return AttitudeErrorOf<V>{2.0 * M::atan2(M::sqrt(xy2 + z * z), w), 2.0 * M::atan2(z, w),
                            2.0 * M::atan2(M::sqrt(xy2), M::sqrt(w * w + z * z))};
}

// A selectable time window [t_begin, t_end) in seconds; the default covers everything.
struct Window {
  double t_begin_s = -std::numeric_limits<double>::infinity();
  double t_end_s = std::numeric_limits<double>::infinity();
  bool contains(double t_s) const { return t_s >= t_begin_s && t_s < t_end_s; }
};

// Step response of one angle after a commanded move from `from` to `to` (e.g. a rig reversal),
// from the samples of its response window (the end of the move to the start of the next).
// The settled value is the angle's own resting level: the mean of the samples in the last
// `settle_fraction` of the window's time span (the last sample at least). Overshoot is the
// transient past that level and the static offset its distance from `to`, so a constant offset
// neither adds to the overshoot nor hides it; the settling time is the transient's too.
inline constexpr double kSettleFraction = 0.25;
struct StepResponse {
  double settled_rad = 0.0;      // the angle's settled value (mean over the window's last part)
  double overshoot_rad = 0.0;    // how far past settled_rad it went, in the move's direction (>= 0)
  double offset_rad = 0.0;       // settled_rad - to: the static offset (signed)
  double settling_time_s = 0.0;  // from the first sample until it stays within the band
  bool settled = false;          // false when it never stayed within the band
};
// `t_s` and `angle_rad` are the samples from the start of the response; `band_rad` the settling
// band about settled_rad.
StepResponse step_response(const std::vector<double>& t_s, const std::vector<double>& angle_rad,
                           double from_rad, double to_rad, double band_rad,
                           double settle_fraction = kSettleFraction);

// Least-squares slope of y over t [unit of y per second]; 0 with fewer than two distinct times.
class DriftFit {
 public:
  void add(double t_s, double y);
  double slope_per_s() const;
  int64_t count() const { return n_; }

 private:
  int64_t n_ = 0;
  double st_ = 0.0, sy_ = 0.0, stt_ = 0.0, sty_ = 0.0;
  double t0_ = 0.0;  // first time, subtracted for conditioning
};

}  // namespace armtwin::experiments
