#include "sim/sensors/allan.hpp"

#include <cmath>

namespace armtwin::sim::sensors {

std::vector<int> log_spaced_clusters(int n, int per_decade) {
  std::vector<int> m;
  const int m_max = n / 3;
  for (int i = 0;; ++i) {
    const int v = static_cast<int>(std::floor(std::pow(10.0, static_cast<double>(i) / per_decade)));
    if (v > m_max) break;
    if (m.empty() || v > m.back()) m.push_back(v);
  }
  return m;
}

std::vector<AllanPoint> allan_deviation(const std::vector<double>& y, double dt_s,
                                        const std::vector<int>& clusters) {
  // theta = integral of the rate; AVAR(m) = sum (th[k+2m] - 2 th[k+m] + th[k])^2 / (2 tau^2
  // (N-2m)).
  const size_t n = y.size();
  std::vector<double> th(n + 1, 0.0);
  // Kahan-free but in long double so long records keep their small differences.
  long double acc = 0.0L;
  for (size_t i = 0; i < n; ++i) {
    acc += static_cast<long double>(y[i]) * dt_s;
    th[i + 1] = static_cast<double>(acc);
  }
  std::vector<AllanPoint> out;
  for (int m : clusters) {
    const size_t mm = static_cast<size_t>(m);
    if (2 * mm > n) break;
    const double tau = m * dt_s;
    double sum = 0.0;
    const size_t count = n + 1 - 2 * mm;
    for (size_t k = 0; k < count; ++k) {
      const double d = th[k + 2 * mm] - 2.0 * th[k + mm] + th[k];
      sum += d * d;
    }
    out.push_back({tau, std::sqrt(sum / (2.0 * tau * tau * static_cast<double>(count)))});
  }
  return out;
}

}  // namespace armtwin::sim::sensors
