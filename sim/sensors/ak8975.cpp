#include "sim/sensors/ak8975.hpp"

#include <algorithm>
#include <cmath>

namespace armtwin::sim::sensors {

Eigen::Vector3d MagneticDipole::field_W_uT(const Eigen::Vector3d& p_W, double t_s) const {
  if (keys.empty()) return Eigen::Vector3d::Zero();
  Eigen::Vector3d pd = keys.front().p_W, m = keys.front().moment_W;
  if (t_s >= keys.back().t_s) {
    pd = keys.back().p_W;
    m = keys.back().moment_W;
  } else if (t_s > keys.front().t_s) {
    const auto it = std::upper_bound(keys.begin(), keys.end(), t_s,
                                     [](double t, const Keyframe& k) { return t < k.t_s; });
    const Keyframe& b = *it;
    const Keyframe& a = *(it - 1);
    const double u = (t_s - a.t_s) / (b.t_s - a.t_s);
    pd = a.p_W + u * (b.p_W - a.p_W);
    m = a.moment_W + u * (b.moment_W - a.moment_W);
  }
  Eigen::Vector3d r = p_W - pd;
  double d = r.norm();
  Eigen::Vector3d rhat = d > 0.0 ? Eigen::Vector3d(r / d) : Eigen::Vector3d::UnitZ();
  d = std::max(d, min_distance_m);
  // mu0 / (4 pi) = 1e-7 T m / A = 0.1 uT m / A.
  return 0.1 * (3.0 * rhat * rhat.dot(m) - m) / (d * d * d);
}

Eigen::Matrix3d mpu9150_mag_mounting() {
  Eigen::Matrix3d R;
  R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  return R;
}

Ak8975Model::Ak8975Model(const Ak8975Params& p, uint64_t seed) : p_(p) {
  rng_noise_.reseed(derive_seed(seed, kAkChipId, static_cast<uint64_t>(AkTerm::kNoise)));
  if (p_.enable.sensitivity) {
    fuse_asa_ = p_.asa;
    if (p_.asa_random) {
      Rng r(derive_seed(seed, kAkChipId, static_cast<uint64_t>(AkTerm::kAsa)));
      for (auto& a : fuse_asa_) {
        a = static_cast<uint8_t>(
            std::clamp(std::nearbyint(128.0 + p_.asa_sigma * r.normal()), 0.0, 255.0));
      }
    }
  }
}

Eigen::Vector3d Ak8975Model::adjustment() const {
  Eigen::Vector3d a;
  for (int i = 0; i < 3; ++i)
    a[i] = (static_cast<double>(fuse_asa_[i]) - 128.0) * 0.5 / 128.0 + 1.0;
  return a;
}

Eigen::Vector3d Ak8975Model::field_S_uT(const NodeTruth& truth, double t_s) const {
  Eigen::Vector3d m_S = truth.m_S;
  if (p_.enable.dipoles && !p_.dipoles.empty()) {
    Eigen::Vector3d b_W = Eigen::Vector3d::Zero();
    for (const auto& d : p_.dipoles) b_W += d.field_W_uT(truth.p_WS_W, t_s);
    m_S += truth.q_WS.conjugate() * b_W;
  }
  if (p_.enable.soft_iron) m_S = p_.soft_iron_S * m_S;
  if (p_.enable.hard_iron) m_S += p_.hard_iron_S_uT;
  return m_S;
}

Ak8975Sample Ak8975Model::measure(const NodeTruth& truth, int64_t t_ns, bool self_test) {
  const Eigen::Matrix3d R_SM = p_.enable.mounting ? p_.R_SM : Eigen::Matrix3d::Identity();
  Eigen::Vector3d m_M =
      self_test
          ? p_.self_test_field_M_uT
          : Eigen::Vector3d(R_SM.transpose() * field_S_uT(truth, static_cast<double>(t_ns) * 1e-9));
  if (p_.enable.noise) {
    for (int i = 0; i < 3; ++i) m_M[i] += p_.noise_sigma_uT * rng_noise_.normal();
  }
  const Eigen::Vector3d adj = adjustment();
  Ak8975Sample s;
  s.t_ns = t_ns;
  for (int i = 0; i < 3; ++i) {
    const double lsb = kAk8975UtPerLsb * adj[i];  // the chip's own sensitivity on this axis
    double c = std::nearbyint(m_M[i] / lsb);
    if (c > kAk8975MaxCount || c < kAk8975MinCount) {
      s.overflow = p_.enable.saturation || s.overflow;
      c = std::clamp(c, static_cast<double>(kAk8975MinCount), static_cast<double>(kAk8975MaxCount));
    }
    s.counts[i] = static_cast<int16_t>(c);
    if (p_.enable.quantization) {
      s.m_M_uT[i] = s.counts[i] * lsb;
    } else if (p_.enable.saturation) {
      s.m_M_uT[i] = std::clamp(m_M[i], kAk8975MinCount * lsb, kAk8975MaxCount * lsb);
    } else {
      s.m_M_uT[i] = m_M[i];
    }
  }
  s.m_S_uT = R_SM * s.m_M_uT;
  return s;
}

}  // namespace armtwin::sim::sensors
