// Overlapping Allan deviation of a rate record (IEEE Std 952 estimator), for noise identification.
#pragma once

#include <vector>

namespace armtwin::sim::sensors {

struct AllanPoint {
  double tau_s = 0.0;  // cluster time [s]
  double adev = 0.0;   // Allan deviation [unit of the rate]
};

// Cluster sizes m roughly log-spaced from 1 to n/3, `per_decade` per decade.
std::vector<int> log_spaced_clusters(int n, int per_decade);
// Overlapping Allan deviation of rate samples y (period dt_s) at each cluster size.
std::vector<AllanPoint> allan_deviation(const std::vector<double>& y, double dt_s,
                                        const std::vector<int>& clusters);

}  // namespace armtwin::sim::sensors
