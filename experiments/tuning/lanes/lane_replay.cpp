// The replay of sensor_stream.cpp (Replay::kFull and kMahonyOnly) with eight parameter sets in
// SIMD lanes. The EKF's step (fusion/euler_ekf.hpp: stepValues, rScaleOf), the quaternion
// functions (fusion/quaternion.hpp) and the scoring (experiments/scoring/tick_score.hpp) are the
// scalar code's own function templates, instantiated for the lanes (lane_math.hpp gives their
// value operations); Mahony's update past initialisation is fusion/mahony.hpp's, in the same
// order of operations, with its gates and measurement directions, which are the same in every
// lane, computed once by the scalar code.
#include "experiments/tuning/lanes/lane_replay.hpp"

#include "experiments/scoring/tick_score.hpp"
#include "fusion/mahony_ekf.hpp"
#include "fusion/mahony_ekf_fields.hpp"

#include <immintrin.h>

#include <cstring>

// Only what follows is built for AVX2 (no FMA: the same roundings as the scalar code). The headers
// above, and the scalar templates instantiated from them, keep the default target, so the copies
// of those the linker keeps never need AVX2 (batch_eval.cpp checks the CPU before calling in).
#pragma GCC push_options
#pragma GCC target("avx2")
#include "experiments/tuning/lanes/lane_math.hpp"

namespace armtwin::experiments::tuning::lanes {
static_assert(kLanes == kMaxLanes, "a pack is one register of float lanes");
namespace {

using V = fusion::Vec3<float>;
using F3 = fusion::Values3<F8>;
using Q8 = fusion::Quat<F8>;
using Ekf8 = fusion::EkfValues<F8>;

fusion::Values3<float> values3(const V& v) {
  return fusion::Values3<float>{v.x(), v.y(), v.z()};
}

F3 splat3(const V& v) {
  return F3{splat<F8>(v.x()), splat<F8>(v.y()), splat<F8>(v.z())};
}

// One node's fusion in lanes: Mahony's state, the EKF's state, and the per-lane parameters.
class Fusion8 {
 public:
  Fusion8(const StreamNode& nd, const fusion::MahonyEkfParams<float>* const* params, int count)
      : dt_(nd.dt_s), shared_(params[0]->mahony, nd.dt_s), shared_ekf_(params[0]->ekf, nd.dt_s) {
    bias_corrected_ = params[0]->ekf_uses_bias_corrected_gyro;
    // The per-set fields of the table (fusion/mahony_ekf_fields.hpp), each loaded below: a field
    // the table adds to these roles must be loaded here too.
    using Fields = fusion::MahonyEkfFields<float>;
    static_assert(fusion::countFields<Fields>(fusion::FieldRole::kMahonyGain) == 3 &&
                      fusion::countFields<Fields>(fusion::FieldRole::kEkf) == 4,
                  "the lanes load kp, ki, integral_limit, q, r0, r_accel_gain and "
                  "r_accel_deadzone per set");
    for (int i = 0; i < kLanes; ++i) {
      const fusion::MahonyEkfParams<float>& p = *params[i < count ? i : 0];
      // The derived coefficients from the filters' own setup().
      const fusion::Mahony<float> m(p.mahony, nd.dt_s);
      const fusion::EulerEkf<float> e(p.ekf, nd.dt_s);
      kp_[i] = p.mahony.kp;
      ki_[i] = p.mahony.ki;
      integral_bound_[i] = m.coefficients().integral_bound;
      const V& q_step = e.coefficients().q_step_rad2;
      q_step_.x[i] = q_step.x();
      q_step_.y[i] = q_step.y();
      q_step_.z[i] = q_step.z();
      r0_.x[i] = p.ekf.r0_rad2.x();
      r0_.y[i] = p.ekf.r0_rad2.y();
      r0_.z[i] = p.ekf.r0_rad2.z();
      r_gain_[i] = p.ekf.r_accel_gain;
      r_deadzone_[i] = p.ekf.r_accel_deadzone;
    }
    const auto& s = nd.start_state;
    q_ = Q8{splat<F8>(s.mahony.q_WS.w), splat<F8>(s.mahony.q_WS.x), splat<F8>(s.mahony.q_WS.y),
            splat<F8>(s.mahony.q_WS.z)};
    integral_ = splat3(s.mahony.integral_e);
    mag_age_s_ = s.mahony.mag_age_s;
    const auto& x = s.ekf.x_rad;
    const auto& pp = s.ekf.P_rad2;
    ekf_ = Ekf8{splat<F8>(x.x()),    splat<F8>(x.y()),    splat<F8>(x.z()),
                splat<F8>(pp(0, 0)), splat<F8>(pp(0, 1)), splat<F8>(pp(0, 2)),
                splat<F8>(pp(1, 1)), splat<F8>(pp(1, 2)), splat<F8>(pp(2, 2))};
  }

  // MahonyEkf::update (the EKF only if run_ekf) on an initialised filter.
  void update(const StreamTick& tk, bool run_ekf) {
    const V omega(tk.omega_S[0], tk.omega_S[1], tk.omega_S[2]);
    const V f(tk.f_S[0], tk.f_S[1], tk.f_S[2]);
    const V m(tk.m_S[0], tk.m_S[1], tk.m_S[2]);
    mahony(omega, f, m, (tk.flags & StreamTick::kMagFresh) != 0);
    const fusion::EulerAngles<F8> z = fusion::toEuler(q_);
    z_ = F3{z.roll_rad, z.pitch_rad, z.yaw_rad};
    if (!run_ekf) return;
    F3 omega_ekf = splat3(omega);
    if (bias_corrected_) {
      omega_ekf = F3{omega.x() + ki_ * integral_.x, omega.y() + ki_ * integral_.y,
                     omega.z() + ki_ * integral_.z};
    }
    // EulerEkf::update on an initialised EKF; the deviation of |f| from g is the same in every
    // lane.
    const auto& kp = shared_ekf_.params();
    const float dev = fusion::pm::fabs(fusion::pm::sqrt(f.squaredNorm()) - kp.gravity_mps2) *
                      shared_ekf_.coefficients().inv_g;
    const F8 r_scale = fusion::rScaleOf(dev, r_deadzone_, r_gain_);
    const F3 r{r0_.x * r_scale, r0_.y * r_scale, r0_.z * r_scale};
    fusion::stepValues(ekf_, omega_ekf, z_, r, dt_, q_step_, kp.gimbal_pitch_rad);
  }

  const Q8& quat() const { return q_; }
  const F3& before() const { return z_; }
  F3 after() const { return F3{ekf_.x0, ekf_.x1, ekf_.x2}; }

 private:
  // Mahony::update, past initialisation.
  void mahony(const V& omega_S, const V& f_S, const V& m_S, bool m_fresh) {
    const auto& mp = shared_.params();
    const auto& mc = shared_.coefficients();
    fusion::ageMagnetometer(mag_age_s_, m_fresh, dt_);
    const bool accel_ok = mc.accel.contains(f_S);
    const bool mag_ok =
        mp.use_magnetometer && mag_age_s_ <= mp.mag_max_age_s && mc.mag.contains(m_S);
    const fusion::Rotation3<F8> r_WS = fusion::rotationOf(q_);
    F3 e{F8{}, F8{}, F8{}};
    if (accel_ok) {
      const V v_meas = f_S * (1.0f / fusion::pm::sqrt(f_S.squaredNorm()));
      const F3 c = fusion::crossOf(values3(v_meas), F3{r_WS.r20, r_WS.r21, r_WS.r22});
      e = F3{e.x + c.x, e.y + c.y, e.z + c.z};
    }
    if (mag_ok) {
      const fusion::Values3<float> m_meas =
          values3(m_S * (1.0f / fusion::pm::sqrt(m_S.squaredNorm())));
      const F3 c = fusion::magErrorOf(r_WS, m_meas, fusion::mulRowOf(r_WS, m_meas), mc.sin_decl,
                                      mc.cos_decl);
      e = F3{e.x + c.x, e.y + c.y, e.z + c.z};
    }
    if (accel_ok || mag_ok) {
      // Mahony integrates only with ki > 0.
      const I8 integrate = ki_ > 0.0f;
      auto step = [&](F8 v, F8 ei) {
        return sel(integrate, fusion::integralStepOf(v, ei, dt_, integral_bound_), v);
      };
      integral_ = F3{step(integral_.x, e.x), step(integral_.y, e.y), step(integral_.z, e.z)};
    }
    q_ = fusion::attitudeStepOf(q_, values3(omega_S), e, integral_, kp_, ki_, dt_);
  }

  float dt_;
  const fusion::Mahony<float> shared_;        // the lane-independent gates and coefficients
  const fusion::EulerEkf<float> shared_ekf_;  // the lane-independent EKF parameters
  bool bias_corrected_ = false;
  F8 kp_{}, ki_{}, integral_bound_{}, r_gain_{}, r_deadzone_{};
  F3 q_step_{}, r0_{};
  Q8 q_{F8{}, F8{}, F8{}, F8{}};
  F3 integral_{};
  float mag_age_s_ = 1e9f;
  Ekf8 ekf_{};
  F3 z_{};
};

// ScoreMath (experiments/scoring/metrics.hpp) on four double lanes.
struct ScoreMath4 {
  static D4 sqrt(D4 v) { return Lanes<double>::sqrt(v); }
  static D4 atan2(D4 y, D4 x) { return lanes::atan2<double>(y, x); }
  static D4 fabs(D4 v) { return fusion::ValueOps<D4>::fabs(v); }
  static D4 max(D4 a, D4 b) { return sel(a < b, b, a); }
};
using Sums4 = AttitudeSums<ScoreMath4, D4>;

RunningStats lane_stats(int64_t n, const RunningSums<ScoreMath4, D4>& s, int i) {
  return RunningStats::from_sums(n, s.mean[i], s.m2[i], s.sum_sq[i], s.max_abs[i]);
}

}  // namespace

void evaluate_node(const SensorStream& s, int node,
                   const fusion::MahonyEkfParams<float>* const* params, int count,
                   const StreamScoreOptions& opt, std::array<NodeScore, 2>* out) {
  const StreamNode& nd = s.node[static_cast<size_t>(node)];
  if (nd.start_tick < 0) return;
  Fusion8 fusion(nd, params, count);
  const bool on[2] = {opt.method[kBefore], opt.method[kAfter]};
  Sums4 score[2][2];  // [method][half]: one method's scores of the eight lanes in two halves
  const size_t n = s.ticks();
  for (size_t k = static_cast<size_t>(nd.start_tick); k < n; ++k) {
    const StreamTick& tk = nd.ticks[k];
    if (!(tk.flags & StreamTick::kRunning) || !(tk.flags & StreamTick::kUpdated)) continue;
    fusion.update(tk, on[kAfter]);
    if (!opt.quaternion) continue;  // nothing else to score (lanes_apply: no Euler errors)
    if (opt.score_every > 1 && k % static_cast<size_t>(opt.score_every) != 0) continue;
    const double t = s.t_s[k];
    if (!s.window.contains(t)) continue;
    const StreamTruth& tr = nd.truth[k];
    const fusion::Quat<double> q_true{tr.q_WS[0], tr.q_WS[1], tr.q_WS[2], tr.q_WS[3]};
    // Only the halves that hold a requested set.
    for (int h = 0; h < (count > 4 ? 2 : 1); ++h) {
      if (on[kBefore]) {
        const Q8& q = fusion.quat();
        score[kBefore][h].add(fusion::Quat<D4>{to_double(q.w, h), to_double(q.x, h),
                                               to_double(q.y, h), to_double(q.z, h)},
                              q_true);
      }
      if (on[kAfter]) {
        const F3 a = fusion.after();
        score[kAfter][h].add(from_rpy_of(to_double(a.x, h), to_double(a.y, h), to_double(a.z, h)),
                             q_true);
      }
    }
  }
  for (int i = 0; i < count; ++i) {
    for (int m = 0; m < 2; ++m) {
      if (!on[m]) continue;
      NodeScore& ns = out[i][m];
      const Sums4& sc = score[m][i / 4];
      ns.total = lane_stats(sc.n, sc.total, i % 4);
      ns.heading = lane_stats(sc.n, sc.heading, i % 4);
      ns.inclination = lane_stats(sc.n, sc.inclination, i % 4);
    }
  }
}

}  // namespace armtwin::experiments::tuning::lanes

#pragma GCC pop_options
