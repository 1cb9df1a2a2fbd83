// The SIMD-lane replay against the one-by-one replay: every score bit for bit, for parameter sets
// that differ in every tuned value, on a recorded firmware stream and on a synthetic stream made to
// take every branch of the fusion (gimbal lock, invalid accelerometer, stale and invalid
// magnetometer, large rotations, anti-windup, zero and huge gains).
#include "experiments/tuning/batch_eval.hpp"

#include "experiments/scenario/scenario.hpp"
#include "fusion/quaternion.hpp"
#include "tuning_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

namespace armtwin::experiments::tuning {
namespace {

using fusion::Vec3;

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

void expect_same(const RunningStats& a, const RunningStats& b, const std::string& what) {
  EXPECT_EQ(a.count(), b.count()) << what;
  EXPECT_TRUE(same_bits(a.mean(), b.mean())) << what << ": " << a.mean() << " vs " << b.mean();
  EXPECT_TRUE(same_bits(a.rms(), b.rms())) << what << ": " << a.rms() << " vs " << b.rms();
  EXPECT_TRUE(same_bits(a.max_abs(), b.max_abs())) << what;
  EXPECT_TRUE(same_bits(a.stddev(), b.stddev())) << what;
}

// 13 parameter sets (one full pack of 8 and one of 5) around `base`, each different in every
// value the lanes vary: kp (including 0 and 40), ki (including 0, and 3 with a small anti-windup
// limit, which clamps), the EKF's q and r0 per angle, r_accel_gain and r_accel_deadzone.
std::vector<FusionPair> variants(const FusionPair& base) {
  std::vector<FusionPair> out;
  for (int v = 0; v < 13; ++v) {
    FusionPair p = base;
    for (auto& n : p) {
      n.mahony.kp = v == 3 ? 0.0f : v == 7 ? 40.0f : 0.3f + 0.45f * static_cast<float>(v);
      n.mahony.ki = v % 4 == 0 ? 0.0f : 0.004f * static_cast<float>(v * v);
      n.mahony.integral_limit_rad_s = v == 5 ? 0.002f : n.mahony.integral_limit_rad_s;
      if (v == 5) n.mahony.ki = 3.0f;
      n.ekf.q_rad2_s = Vec3<float>(1e-6f * static_cast<float>(v + 1), 2e-4f, 3e-5f / (v + 1));
      n.ekf.r0_rad2 = Vec3<float>(1e-4f, 2e-5f * static_cast<float>(v + 1), 5e-3f / (v + 1));
      n.ekf.r_accel_gain = 10.0f * static_cast<float>(v * v);
      n.ekf.r_accel_deadzone = 0.004f * static_cast<float>(v % 5);
    }
    out.push_back(p);
  }
  return out;
}

// The paper's form of the fusion (what the lanes mirror) with a recorded set's site and
// magnetometer settings.
fusion::MahonyEkfParams<float> paper_form(const fusion::MahonyEkfParams<float>& recorded) {
  fusion::MahonyEkfParams<float> p = fusion::paperMahonyEkfParams<float>();
  p.mahony.declination_rad = recorded.mahony.declination_rad;
  p.mahony.use_magnetometer = recorded.mahony.use_magnetometer;
  return p;
}

// One recorded tick into the filter, as the stream's replay feeds it.
void feed(fusion::MahonyEkf<float>& f, const StreamTick& tk) {
  f.update(Vec3<float>(tk.omega_S[0], tk.omega_S[1], tk.omega_S[2]),
           Vec3<float>(tk.f_S[0], tk.f_S[1], tk.f_S[2]),
           Vec3<float>(tk.m_S[0], tk.m_S[1], tk.m_S[2]), 0.001f,
           (tk.flags & StreamTick::kMagFresh) != 0);
}

// WHEN each parameter set is scored in lanes and one by one THEN the scores are the same bits.
void expect_batch_equals_scalar(const SensorStream& s, const std::vector<FusionPair>& params) {
  ASSERT_TRUE(lanes_available()) << "this CPU has no AVX2 (or ARMTWIN_LANES=0): the lanes are "
                                    "not tested";
  for (int every : {1, 7}) {
    for (int methods = 1; methods <= 3; ++methods) {
      StreamScoreOptions so;
      so.method[kBefore] = (methods & 1) != 0;
      so.method[kAfter] = (methods & 2) != 0;
      so.euler = false;
      so.score_every = every;
      for (int n = 0; n < 2; ++n) {
        const fusion::MahonyEkfParams<float>* p[8];
        for (int i = 0; i < 8; ++i) p[i] = &params[static_cast<size_t>(i)][n];
        ASSERT_TRUE(lanes_apply(s.node[n], p, 8, so));
      }
      const std::vector<StreamScore> batch = evaluate_batch(s, params, so);
      ASSERT_EQ(batch.size(), params.size());
      for (size_t i = 0; i < params.size(); ++i) {
        const StreamScore one = evaluate_stream(s, params[i], so);
        for (int n = 0; n < 2; ++n) {
          for (int m = 0; m < 2; ++m) {
            if (!so.method[m]) continue;
            const std::string what = "set " + std::to_string(i) + " node " + std::to_string(n) +
                                     " " + kMethodKeys[m] + " every " + std::to_string(every);
            ASSERT_GT(one[n][m].total.count(), 50) << what;
            expect_same(batch[i][n][m].total, one[n][m].total, what + " total");
            expect_same(batch[i][n][m].heading, one[n][m].heading, what + " heading");
            expect_same(batch[i][n][m].inclination, one[n][m].inclination, what + " incl.");
          }
        }
      }
    }
  }
}

TEST(BatchEval, GivenAFirmwareStreamWhenThirteenSetsAreScoredInLanesThenEachEqualsItsOwnReplay) {
  // GIVEN the stream the firmware recorded on a short elbow move
  const Scenario sc = parse_scenario(testing::short_elbow_scenario(23),
                                     "tests/experiments/tuning/short_elbow.toml");
  const SensorStream s = record_stream(sc, load_run_config(sc));
  const auto params = variants({paper_form(s.node[0].params), paper_form(s.node[1].params)});
  // THEN (in the helper) the lanes give every set's scores bit for bit
  expect_batch_equals_scalar(s, params);
  // And the sets really differ in what they score.
  const auto b = evaluate_batch(s, params, StreamScoreOptions{false, true, false, true, 1});
  EXPECT_NE(b[1][1][kAfter].total.rms(), b[2][1][kAfter].total.rms());
}

// A stream made to exercise every branch: a tumble that passes pitch +-90 deg (the EKF's gimbal
// band and the pitch fold), one-tick 600 rad/s spikes (the rotation-vector exponential's sin/cos
// path), a free-fall and a 3 g stretch (accelerometer gated out), a magnetometer that stops for
// 0.2 s (stale) and reads zero for a while (invalid), roll and yaw crossing +-180 deg.
SensorStream synthetic_stream() {
  SensorStream s;
  s.scenario = "synthetic";
  constexpr int kTicks = 6000;
  constexpr double dt = 0.001;
  const Eigen::Vector3d g_W(0, 0, 9.80665), b_W(0, 22.0, -40.0);
  Eigen::Quaterniond q_WS = Eigen::Quaterniond::Identity();
  for (int n = 0; n < 2; ++n) {
    StreamNode& nd = s.node[static_cast<size_t>(n)];
    nd.dt_s = 0.001f;
    nd.start_tick = 0;
    nd.params = fusion::paperMahonyEkfParams<float>();
    fusion::MahonyEkf<float> f(nd.params, nd.dt_s);
    f.update(Vec3<float>::Zero(), Vec3<float>(0, 0, 9.80665f), Vec3<float>(0, 22, -40));
    f.update(Vec3<float>::Zero(), Vec3<float>(0, 0, 9.80665f), Vec3<float>(0, 22, -40));
    nd.start_state = f.getState();
  }
  for (int k = 0; k < kTicks; ++k) {
    const double t = k * dt;
    s.t_s.push_back(t);
    // Body rates: a pitch tumble, then roll, then yaw, each fast enough to wrap angles.
    Eigen::Vector3d w_S(0.0, 1.1, 0.0);
    if (t > 2.0) w_S = Eigen::Vector3d(3.5, 0.2 * std::cos(5 * t), -0.4);
    if (t > 4.0) w_S = Eigen::Vector3d(0.1, -0.5, 4.0);
    if (t > 2.2 && k % 401 == 100) w_S = Eigen::Vector3d(600.0, -300.0, 200.0);
    q_WS = (q_WS * Eigen::Quaterniond(Eigen::AngleAxisd(w_S.norm() * dt, w_S.normalized())))
               .normalized();
    Eigen::Vector3d f_S = q_WS.conjugate() * g_W + 0.3 * Eigen::Vector3d(std::sin(7 * t), 0, 0);
    if (t > 1.0 && t < 1.05) f_S.setZero();  // free fall
    if (t > 3.0 && t < 3.1) f_S *= 3.0;      // beyond the accelerometer gate
    Eigen::Vector3d m_S = q_WS.conjugate() * b_W;
    if (t > 4.5 && t < 4.6) m_S.setZero();                    // invalid norm
    const bool fresh = k % 10 == 0 && !(t > 2.5 && t < 2.7);  // a stale stretch
    for (int n = 0; n < 2; ++n) {
      StreamNode& nd = s.node[static_cast<size_t>(n)];
      StreamTick tk;
      tk.flags = StreamTick::kRunning | StreamTick::kUpdated | (fresh ? StreamTick::kMagFresh : 0);
      if (n == 1 && k % 97 == 5) tk.flags = StreamTick::kRunning;  // a missed update
      const double sign = n == 0 ? 1.0 : -1.0;                     // the nodes move differently
      for (int a = 0; a < 3; ++a) {
        tk.omega_S[a] = static_cast<float>(sign * w_S[a] + 0.002 * a);
        tk.f_S[a] = static_cast<float>(f_S[a]);
        tk.m_S[a] = static_cast<float>(m_S[a]);
      }
      nd.ticks.push_back(tk);
      StreamTruth tr;
      const Eigen::Quaterniond q = n == 0 ? q_WS : q_WS.conjugate();
      tr.q_WS[0] = q.w();
      tr.q_WS[1] = q.x();
      tr.q_WS[2] = q.y();
      tr.q_WS[3] = q.z();
      nd.truth.push_back(tr);
    }
  }
  return s;
}

TEST(BatchEval, GivenAStreamThatTakesEveryBranchWhenScoredInLanesThenEachEqualsItsOwnReplay) {
  const SensorStream s = synthetic_stream();
  auto params = variants({s.node[0].params, s.node[1].params});
  // The second node keeps the paper's raw-gyro EKF input; the first predicts with Mahony's
  // bias-corrected gyro (the lanes' other EKF input).
  for (auto& p : params) p[0].ekf_uses_bias_corrected_gyro = true;
  // GIVEN the fusion really passes the gimbal band on this stream
  fusion::MahonyEkf<float> f(s.node[0].params, 0.001f);
  f.setState(s.node[0].start_state);
  int gimbal = 0, sincos_path = 0;
  for (const auto& tk : s.node[0].ticks) {
    feed(f, tk);
    gimbal += f.ekf().lastNearGimbal() ? 1 : 0;
    sincos_path += std::abs(tk.omega_S[0]) > 100 ? 1 : 0;
  }
  ASSERT_GT(gimbal, 10);
  ASSERT_GT(sincos_path, 5);
  expect_batch_equals_scalar(s, params);
}

TEST(BatchEval, GivenSetsThatDifferInASharedParameterWhenBatchedThenTheyAreScoredOneByOne) {
  // GIVEN two sets with different accelerometer gates (the lanes share the gates)
  const SensorStream s = synthetic_stream();
  auto params = variants({s.node[0].params, s.node[1].params});
  params.resize(3);
  params[2][1].mahony.accel_max_mps2 = 12.0f;
  StreamScoreOptions so;
  so.euler = false;
  const fusion::MahonyEkfParams<float>* p[3] = {&params[0][1], &params[1][1], &params[2][1]};
  // WHEN asked THEN the lanes decline that node, and the batch still scores each set exactly
  EXPECT_FALSE(lanes_apply(s.node[1], p, 3, so));
  EXPECT_FALSE(lanes_apply(s.node[1], p, 2, StreamScoreOptions{}));  // Euler errors asked for
  const auto batch = evaluate_batch(s, params, so);
  for (size_t i = 0; i < params.size(); ++i) {
    const StreamScore one = evaluate_stream(s, params[i], so);
    for (int n = 0; n < 2; ++n)
      expect_same(batch[i][n][kAfter].total, one[n][kAfter].total, "set " + std::to_string(i));
  }
}

TEST(BatchEval, GivenRobustSetsWhenBatchedThenTheLanesDeclineAndEachSetIsScoredExactly) {
  // GIVEN sets of the robust fusion (the defaults: rest bias, rejections, magnetometer weight),
  // which the lanes do not mirror, on the stream that takes every branch
  const SensorStream s = synthetic_stream();
  FusionPair robust{fusion::MahonyEkfParams<float>{}, fusion::MahonyEkfParams<float>{}};
  auto params = variants(robust);
  StreamScoreOptions so;
  so.euler = false;
  const fusion::MahonyEkfParams<float>* p[2] = {&params[0][0], &params[1][0]};
  // WHEN batched THEN the lanes decline, and every set's scores equal its own replay's
  EXPECT_FALSE(lanes_apply(s.node[0], p, 2, so));
  const auto batch = evaluate_batch(s, params, so);
  for (size_t i = 0; i < params.size(); ++i) {
    const StreamScore one = evaluate_stream(s, params[i], so);
    for (int n = 0; n < 2; ++n)
      expect_same(batch[i][n][kAfter].total, one[n][kAfter].total, "set " + std::to_string(i));
  }
  // And the robust parts really act on this stream: its free fall and 3 g stretch are rejected.
  fusion::MahonyEkf<float> f(robust[0], 0.001f);
  f.setState(s.node[0].start_state);
  int rejected = 0;
  for (const auto& tk : s.node[0].ticks) {
    feed(f, tk);
    rejected += f.mahony().lastAccelRejected() ? 1 : 0;
  }
  EXPECT_GT(rejected, 100);
}

}  // namespace
}  // namespace armtwin::experiments::tuning
