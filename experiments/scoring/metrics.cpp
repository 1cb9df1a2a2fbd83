#include "experiments/scoring/metrics.hpp"

#include "fusion/quaternion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace armtwin::experiments {

double wrap_pi(double a_rad) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  double a = std::fmod(a_rad + std::numbers::pi, kTwoPi);
  if (a <= 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}

RunningStats RunningStats::from_sums(int64_t n, double mean, double m2, double sum_sq,
                                     double max_abs) {
  RunningStats s;
  s.n_ = n;
  s.s_.mean = mean;
  s.s_.m2 = m2;
  s.s_.sum_sq = sum_sq;
  s.s_.max_abs = max_abs;
  return s;
}

double RunningStats::rms() const {
  return n_ ? std::sqrt(s_.sum_sq / static_cast<double>(n_)) : 0.0;
}

double RunningStats::stddev() const {
  return n_ ? std::sqrt(std::max(0.0, s_.m2 / static_cast<double>(n_))) : 0.0;
}

AttitudeError attitude_error(const Eigen::Quaterniond& q_est_WS,
                             const Eigen::Quaterniond& q_true_WS) {
  const auto e = attitude_error_of<ScoreMath>(
      fusion::Quat<double>{q_est_WS.w(), q_est_WS.x(), q_est_WS.y(), q_est_WS.z()},
      fusion::Quat<double>{q_true_WS.w(), q_true_WS.x(), q_true_WS.y(), q_true_WS.z()});
  return AttitudeError{e.total_rad, e.heading_rad, e.inclination_rad};
}

StepResponse step_response(const std::vector<double>& t_s, const std::vector<double>& angle_rad,
                           double from_rad, double to_rad, double band_rad,
                           double settle_fraction) {
  StepResponse r;
  if (t_s.empty() || t_s.size() != angle_rad.size()) return r;
  const double dir = to_rad >= from_rad ? 1.0 : -1.0;
  // The settled value: the mean over the last part of the window, the last sample included.
  const double t_tail = t_s.back() - settle_fraction * (t_s.back() - t_s.front());
  double sum = 0.0;
  int64_t n = 0;
  for (size_t i = t_s.size(); i-- > 0 && (t_s[i] >= t_tail || n == 0);) {
    sum += angle_rad[i];
    ++n;
  }
  r.settled_rad = sum / static_cast<double>(n);
  r.offset_rad = r.settled_rad - to_rad;
  double worst = 0.0;
  for (double a : angle_rad) worst = std::max(worst, dir * (a - r.settled_rad));
  r.overshoot_rad = worst;
  // Settled from the sample after the last one outside the band.
  size_t last_out = t_s.size();
  for (size_t i = t_s.size(); i-- > 0;) {
    if (std::abs(angle_rad[i] - r.settled_rad) > band_rad) {
      last_out = i;
      break;
    }
  }
  if (last_out == t_s.size()) {
    r.settled = true;
    r.settling_time_s = 0.0;
  } else if (last_out + 1 < t_s.size()) {
    r.settled = true;
    r.settling_time_s = t_s[last_out + 1] - t_s.front();
  }
  return r;
}

void DriftFit::add(double t_s, double y) {
  if (n_ == 0) t0_ = t_s;
  const double t = t_s - t0_;
  ++n_;
  st_ += t;
  sy_ += y;
  stt_ += t * t;
  sty_ += t * y;
}

double DriftFit::slope_per_s() const {
  const double n = static_cast<double>(n_);
  const double den = n * stt_ - st_ * st_;
  if (n_ < 2 || den <= 0.0) return 0.0;
  return (n * sty_ - st_ * sy_) / den;
}

}  // namespace armtwin::experiments
