#include "experiments/twin/heading_alignment.hpp"

#include <cmath>

namespace armtwin::experiments::twin {

Eigen::Quaterniond heading_alignment(const ZeroPoseSites& zero_WS, const Eigen::Quaterniond& q_WS_upper,
                                     const Eigen::Quaterniond& q_WS_fore) {
  const Eigen::Quaterniond q_meas[2] = {q_WS_upper.normalized(), q_WS_fore.normalized()};
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int n = 0; n < 2; ++n) {
    // The rotation from measured to zero pose, as seen in W; its heading part is the yaw of the
    // image of a horizontal reference axis (the one of the sensor's x, y least vertical).
    const Eigen::Matrix3d R = zero_WS[n] * q_meas[n].toRotationMatrix().transpose();
    const Eigen::Vector3d x = std::fabs(R(2, 0)) < std::fabs(R(2, 1)) ? Eigen::Vector3d::UnitX()
                                                                      : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d rx = R * x;
    const double yaw = std::atan2(rx.y(), rx.x()) - std::atan2(x.y(), x.x());
    sum += Eigen::Vector2d(std::cos(yaw), std::sin(yaw));
  }
  const double psi = std::atan2(sum.y(), sum.x());
  return Eigen::Quaterniond(Eigen::AngleAxisd(psi, Eigen::Vector3d::UnitZ()));
}

double heading_alignment_deg(const Eigen::Quaterniond& q_align) {
  return 2.0 * std::atan2(q_align.z(), q_align.w()) * 180.0 / M_PI;
}

}  // namespace armtwin::experiments::twin
