// Helpers shared by the sensor tests.
#pragma once

#include "sim/sensors/icm20602.hpp"

#include <cmath>
#include <utility>
#include <vector>

namespace armtwin::sim::sensors::test {

// Every error term of a path off (the model then reports the truth, filtered and quantized only
// if those stay on).
inline void all_off(InertialErrorParams& e) {
  e.enable = InertialErrorParams::Enable{false, false, false, false, false, false,
                                         false, false, false, false, false};
}
inline Icm20602Params ideal_icm() {
  Icm20602Params p;
  all_off(p.gyro);
  all_off(p.accel);
  p.enable_gyro_g_sensitivity = false;
  return p;
}

// Least-squares slope of log(y) against log(x).
inline double loglog_slope(const std::vector<std::pair<double, double>>& xy) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  const double n = static_cast<double>(xy.size());
  for (const auto& [x, y] : xy) {
    const double lx = std::log(x), ly = std::log(y);
    sx += lx;
    sy += ly;
    sxx += lx * lx;
    sxy += lx * ly;
  }
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

}  // namespace armtwin::sim::sensors::test
