// Discrete-time noise coefficients (w ~ N(0, 1) each step of length dt):
//   white noise from a density sigma_c:   n[k] = sigma_c / sqrt(dt) w[k]
//   bias random walk from sigma_bc:       b[k] = b[k-1] + sigma_bc sqrt(dt) w[k]
//   first-order Gauss-Markov (tau, sigma_ss): b[k] = phi b[k-1] + sigma_ss sqrt(1 - phi^2) w[k],
//                                         phi = exp(-dt / tau)
// The Gauss-Markov form is the exact discretisation of the continuous process, so its stationary
// variance is sigma_ss^2 and its autocorrelation exp(-|lag| / tau) at every sample rate.
#pragma once

#include <cmath>

namespace armtwin::sim::sensors {

inline double white_noise_sigma(double density, double dt_s) {
  return density / std::sqrt(dt_s);
}
inline double random_walk_drive(double density, double dt_s) {
  return density * std::sqrt(dt_s);
}

struct GaussMarkovCoeffs {
  double phi = 1.0;    // per-step decay
  double drive = 0.0;  // std of the per-step innovation
  double step(double b, double w) const { return phi * b + drive * w; }
};

inline GaussMarkovCoeffs gauss_markov_coeffs(double sigma_ss, double tau_s, double dt_s) {
  GaussMarkovCoeffs c;
  c.phi = tau_s > 0.0 ? std::exp(-dt_s / tau_s) : 0.0;
  c.drive = sigma_ss * std::sqrt(1.0 - c.phi * c.phi);
  return c;
}

}  // namespace armtwin::sim::sensors
