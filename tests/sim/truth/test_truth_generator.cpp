// sim/truth/truth_generator: truth against MuJoCo's sensors, finite differences, and rest physics.
#include "sim/truth/truth_generator.hpp"
#include "tests/support/thrown.hpp"

#include <gtest/gtest.h>

#include <numbers>

namespace armtwin::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kUrdf = std::string(ARMTWIN_SOURCE_DIR) + "/models/arm.urdf";
const Eigen::Vector3d kG_W(0, 0, -9.80665);

TruthConfig arm_config(MotionSpec motion, double duration_s) {
  TruthConfig c;
  c.arm_urdf_path = kUrdf;
  c.motion = std::move(motion);
  c.duration_s = duration_s;
  c.scene_options.upper_arm.misalignment_rpy_rad = {2 * kDeg, -3 * kDeg, 4 * kDeg};
  c.scene_options.upper_arm.offset_m = {0, 0.005, 0.04};
  c.scene_options.forearm.misalignment_rpy_rad = {-1 * kDeg, 5 * kDeg, -2 * kDeg};
  c.scene_options.forearm.offset_m = {0, 0, 0.03};
  return c;
}

SmoothRandom lively_motion() {
  SmoothRandom s;
  s.seed = 42;
  s.bandwidth_hz = 1.5;
  s.max_rate_rad_s = 90 * kDeg;
  return s;
}

std::vector<TruthSample> run(TruthGenerator& g) {
  std::vector<TruthSample> out;
  TruthSample s;
  while (g.next(s)) out.push_back(s);
  return out;
}

TEST(TruthGenerator, GivenHoldPoseWhenGeneratedThenAtRestForceIsGravityUpRateZeroFieldRotated) {
  Hold h;
  h.q_rad = {{"shoulder_flexion", 30 * kDeg},
             {"shoulder_abduction", 20 * kDeg},
             {"shoulder_rotation", 10 * kDeg},
             {"elbow_flexion", 45 * kDeg},
             {"forearm_pronation", 60 * kDeg}};
  TruthConfig c = arm_config(h, 0.5);
  c.m_W_uT = {1.0, 20.0, -30.0};
  TruthGenerator g(c);
  ASSERT_EQ(g.total_samples(), 500);
  const auto samples = run(g);
  ASSERT_EQ(samples.size(), 500u);
  for (const auto& s : samples) {
    EXPECT_EQ(s.t_ns, s.k * 1000000);
    for (const auto& n : s.node) {
      const Eigen::Matrix3d R_SW = n.q_WS.toRotationMatrix().transpose();
      // Computed torque cancels gravity exactly at the reference state: only round-off moves it.
      EXPECT_LT(n.omega_S.norm(), 1e-9);
      EXPECT_LT((n.f_S - R_SW * -kG_W).norm(), 1e-8);
      EXPECT_LT((n.m_S - R_SW * c.m_W_uT).norm(), 1e-12);
      EXPECT_NEAR(n.q_WS.norm(), 1.0, 1e-12);
    }
    EXPECT_NEAR(s.q_joint[3], 45 * kDeg, 1e-9);
  }
  // The field at the start is exactly the hand-rotated one (the node has not moved).
  EXPECT_LT((samples.back().node[0].p_WS_W - samples.front().node[0].p_WS_W).norm(), 1e-9);
}

TEST(TruthGenerator, GivenZeroPoseWhenAtRestThenUnmisalignedNodeReadsPlusGOnZ) {
  TruthConfig c;
  c.arm_urdf_path = kUrdf;
  c.motion = Rest{0.1, {}};
  TruthGenerator g(c);
  TruthSample s;
  ASSERT_TRUE(g.next(s));
  for (const auto& n : s.node) {
    EXPECT_LT((n.f_S - Eigen::Vector3d(0, 0, 9.80665)).norm(), 1e-9);
    EXPECT_LT((n.m_S - Eigen::Vector3d(-2.58, 33.95, -37.01)).norm(), 1e-12);
    EXPECT_LT(n.rpy.norm(), 1e-12);
  }
  EXPECT_NEAR(s.node[0].p_WS_W.x(), 0.3255 - 0.03, 1e-12);
  EXPECT_NEAR(s.node[1].p_WS_W.x(), 0.3255 + 0.2555 - 0.03, 1e-12);
}

TEST(TruthGenerator, GivenSmoothRandomMotionWhenGeneratedThenTruthMatchesMujocoSensors) {
  TruthConfig c = arm_config(lively_motion(), 1.0);
  c.mujoco_sensors = true;
  TruthGenerator g(c);
  const mjModel* m = g.model();
  TruthSample s;
  double max_rate = 0;
  while (g.next(s)) {
    const auto& sd = g.sample_sensordata();
    ASSERT_EQ(static_cast<int>(sd.size()), m->nsensordata);
    for (int n = 0; n < kNodeCount; ++n) {
      const std::string site = n == 0 ? models::kSiteUpperArm : models::kSiteForearm;
      auto sensor = [&](const char* suffix) {
        const int id = mj_name2id(m, mjOBJ_SENSOR, (site + suffix).c_str());
        EXPECT_GE(id, 0) << suffix;
        return sd.data() + m->sensor_adr[id];
      };
      const NodeTruth& t = s.node[n];
      const double* gyro = sensor("_gyro");
      const double* acc = sensor("_acc");
      const double* quat = sensor("_quat");
      const double* pos = sensor("_pos");
      const double* vel = sensor("_vel");
      const double* mag = sensor("_mag");
      EXPECT_LT((t.omega_S - Eigen::Vector3d(gyro)).norm(), 1e-10);
      EXPECT_LT((t.f_S - Eigen::Vector3d(acc)).norm(), 1e-9);
      const Eigen::Quaterniond qs(quat[0], quat[1], quat[2], quat[3]);
      EXPECT_NEAR(std::abs(qs.dot(t.q_WS)), 1.0, 1e-12);
      EXPECT_LT((t.p_WS_W - Eigen::Vector3d(pos)).norm(), 1e-12);
      EXPECT_LT((t.v_WS_W - t.q_WS * Eigen::Vector3d(vel)).norm(), 1e-10);
      EXPECT_LT((t.m_S - Eigen::Vector3d(mag)).norm(), 1e-10);
      max_rate = std::max(max_rate, t.omega_S.norm());
    }
  }
  EXPECT_GT(max_rate, 0.5);  // the motion really moved
}

// Independent check: finite differences of the truth's own attitude and position stream. Central
// differences over h = 1 ms have error ~ h^2/6 * (third derivative); the semi-implicit Euler
// integrator adds a lag of half a physics step (dt/2 * acceleration) between the integrated
// pose and the velocity. The tolerances below are these two terms bounded for this motion.
TEST(TruthGenerator, GivenSmoothRandomMotionWhenDifferencedThenRateAndForceMatchTruth) {
  TruthConfig c = arm_config(lively_motion(), 2.0);
  c.physics_dt_s = 1e-3 / 32;  // 32 substeps per sample: lag dt/2 = 16 us
  TruthGenerator g(c);
  const auto v = run(g);
  const double h = 1e-3, lag = 0.5 * c.physics_dt_s;
  double max_w_err = 0, max_f_err = 0, max_w = 0, max_f_dyn = 0;
  for (size_t k = 1; k + 1 < v.size(); ++k) {
    for (int n = 0; n < kNodeCount; ++n) {
      const NodeTruth &a = v[k - 1].node[n], &b = v[k].node[n], &d = v[k + 1].node[n];
      // omega_S from the relative rotation q(k-1)^-1 q(k+1) over 2h (body frame).
      const Eigen::AngleAxisd dq(a.q_WS.conjugate() * d.q_WS);
      const Eigen::Vector3d w_fd_mid = dq.axis() * dq.angle() / (2 * h);
      // w_fd_mid is expressed in S(k-1); rotate into S(k) (error O(h^2), included in tolerance).
      const Eigen::Vector3d w_fd = (b.q_WS.conjugate() * a.q_WS) * w_fd_mid;
      // Semi-implicit Euler moves the joints with the end-of-substep velocity: the differenced rate
      // is ahead by lag * J(q) qdd = lag * (alpha - Jdot qd), |Jdot qd| <= (sum |qd_i|)^2.
      const Eigen::Vector3d w_expected = b.omega_S + lag * b.alpha_S;
      double qd_sum = 0;
      for (int i = 0; i < v[k].joint_count; ++i) qd_sum += std::abs(v[k].qd_joint[i]);
      // Central-difference error h^2/6 * |omega''|, omega'' taken from the truth's own second
      // difference; allowed three times over, plus 1e-6 rad/s for round-off.
      const double w_tol =
          3.0 / 6.0 * (d.omega_S - 2 * b.omega_S + a.omega_S).norm() + lag * qd_sum * qd_sum + 1e-6;
      EXPECT_LT((w_fd - w_expected).norm(), w_tol) << "k " << k << " node " << n;
      max_w_err = std::max(max_w_err, (w_fd - w_expected).norm());
      max_w = std::max(max_w, b.omega_S.norm());
      // f_S from the second difference of the site position. The second difference of the
      // semi-implicit Euler joint angles is centred (no lag); its error is h^2/12 |p''''|, with
      // p'''' from the second difference of the truth's own acceleration, allowed three times,
      // plus the Euler lag through the kinematics' curvature, lag * 0.6 m * (sum |qd|)^3.
      const Eigen::Vector3d a_W = (d.p_WS_W - 2 * b.p_WS_W + a.p_WS_W) / (h * h);
      const Eigen::Vector3d f_fd = b.q_WS.conjugate() * (a_W - kG_W);
      auto acc_W = [&](const NodeTruth& t) { return Eigen::Vector3d(t.q_WS * t.f_S + kG_W); };
      const double f_tol = 3.0 / 12.0 * (acc_W(d) - 2 * acc_W(b) + acc_W(a)).norm() +
                           lag * 0.6 * qd_sum * qd_sum * qd_sum + 1e-5;
      EXPECT_LT((f_fd - b.f_S).norm(), f_tol) << "k " << k << " node " << n;
      max_f_err = std::max(max_f_err, (f_fd - b.f_S).norm());
      max_f_dyn = std::max(max_f_dyn, (b.f_S - b.q_WS.conjugate() * -kG_W).norm());
      // v_WS_W from the first difference of the position: h^2/6 |p'''| plus the Euler lag
      // lag * (|a| + 0.6 m * (sum |qd|)^2) (the Jdot qd term over a 0.6 m arm).
      const Eigen::Vector3d v_fd = (d.p_WS_W - a.p_WS_W) / (2 * h);
      const double v_tol = 3.0 / 6.0 * (d.v_WS_W - 2 * b.v_WS_W + a.v_WS_W).norm() +
                           lag * (acc_W(b).norm() + 0.6 * qd_sum * qd_sum) + 1e-6;
      EXPECT_LT((v_fd - b.v_WS_W).norm(), v_tol) << "k " << k << " node " << n;
    }
  }
  EXPECT_GT(max_w, 1.0);      // rad/s: the check saw real rotation...
  EXPECT_GT(max_f_dyn, 0.5);  // m/s^2: ...and real non-gravitational acceleration
  std::printf(
      "max |w_fd - w| = %.3g rad/s (max |w| %.3g), max |f_fd - f| = %.3g m/s^2 (dyn %.3g)\n",
      max_w_err, max_w, max_f_err, max_f_dyn);
}

TEST(TruthGenerator, GivenElbowRampAt10DegPerSecondWhenGeneratedThenCruiseRateAndEndAngleMatch) {
  ElbowRamp e;
  e.rate_rad_s = 10 * kDeg;
  e.from_rad = 0;
  e.to_rad = 90 * kDeg;
  e.hold_before_s = 0.5;
  e.hold_after_s = 0.5;
  e.base_pose = {{"shoulder_rotation", 90 * kDeg}};  // elbow plane horizontal: forearm yaw moves
  TruthConfig c = arm_config(e, 0.0);
  TruthGenerator g(c);
  // Natural duration: holds + 90/10 s + one blend.
  EXPECT_EQ(g.total_samples(), std::llround((0.5 + 9.0 + 0.2 + 0.5) * 1000));
  const auto v = run(g);
  const int elbow = 3;
  for (const auto& s : v) {
    const double t = s.t_ns * 1e-9;
    EXPECT_GE(s.q_joint[elbow], -1e-6);
    if (t > 0.5 + 0.25 && t < 0.5 + 8.9) {
      EXPECT_NEAR(s.qd_joint[elbow], 10 * kDeg, 1e-4) << t;
    }
    if (t < 0.5) {
      EXPECT_NEAR(s.q_joint[elbow], 0.0, 1e-6);
    }
    EXPECT_NEAR(s.q_joint[2], 90 * kDeg, 1e-4);
  }
  EXPECT_NEAR(v.back().q_joint[elbow], 90 * kDeg, 1e-4);
  EXPECT_NEAR(v.back().qd_joint[elbow], 0.0, 1e-4);
  // With the humerus rotated 90 deg about its axis, elbow flexion turns the forearm about W's z:
  // the forearm node's yaw follows the elbow angle (its misalignment is a few degrees).
  EXPECT_NEAR(std::abs(v.back().node[1].rpy.z() - v.front().node[1].rpy.z()), 90 * kDeg, 8 * kDeg);
}

TEST(TruthGenerator, GivenSmoothRandomMotionWhenGeneratedThenJointsStayInLimitsAndUnderMaxRate) {
  SmoothRandom sr;
  sr.seed = 9;
  sr.bandwidth_hz = 2.0;
  sr.max_rate_rad_s = 120 * kDeg;
  sr.margin_rad = 5 * kDeg;
  TruthConfig c = arm_config(sr, 5.0);
  TruthGenerator g(c);
  const auto arm = models::load_arm_urdf(kUrdf);
  const auto v = run(g);
  std::vector<double> lo(5, 1e9), hi(5, -1e9);
  for (const auto& s : v)
    for (int j = 0; j < 5; ++j) {
      // The reference stays `margin` inside the limits; the tracking error is far below 1e-4 rad.
      EXPECT_GE(s.q_joint[j], arm.joints[j].lower_rad + sr.margin_rad - 1e-4) << j;
      EXPECT_LE(s.q_joint[j], arm.joints[j].upper_rad - sr.margin_rad + 1e-4) << j;
      EXPECT_LE(std::abs(s.qd_joint[j]), sr.max_rate_rad_s * (1 + 1e-3)) << j;
      lo[j] = std::min(lo[j], s.q_joint[j]);
      hi[j] = std::max(hi[j], s.q_joint[j]);
    }
  for (int j = 0; j < 5; ++j)
    EXPECT_GT(hi[j] - lo[j], 10 * kDeg) << "joint " << j << " hardly moved";
}

TEST(TruthGenerator, GivenAngleOutsideLimitWhenConstructedThenErrorNamesJointAndLimit) {
  Hold h;
  h.q_rad = {{"elbow_flexion", 150 * kDeg}};
  const std::string msg = ::armtwin::test::message_of<std::invalid_argument>(
      [&] { TruthGenerator g(arm_config(h, 1.0)); });
  EXPECT_NE(msg.find("elbow_flexion"), std::string::npos) << msg;
  EXPECT_NE(msg.find("140"), std::string::npos) << msg;
  Hold u;
  u.q_rad = {{"wrist_flexion", 0.1}};
  EXPECT_THROW(TruthGenerator(arm_config(u, 1.0)), std::invalid_argument);
}

TEST(TruthGenerator, GivenPhysicsStepThatDoesNotDivideOutputPeriodWhenConstructedThenThrows) {
  TruthConfig c = arm_config(Rest{1.0, {}}, 1.0);
  c.physics_dt_s = 0.3e-3;
  EXPECT_THROW(TruthGenerator g(c), std::invalid_argument);
}

TEST(EulerZyx, GivenKnownRotationWhenConvertedThenPaperAnglesComeBack) {
  const double roll = 0.3, pitch = -0.4, yaw = 2.0;
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX());
  const Eigen::Vector3d rpy = euler_zyx_rpy(q);
  EXPECT_NEAR(rpy.x(), roll, 1e-12);
  EXPECT_NEAR(rpy.y(), pitch, 1e-12);
  EXPECT_NEAR(rpy.z(), yaw, 1e-12);
}

}  // namespace
}  // namespace armtwin::sim

namespace armtwin::sim {
namespace {

// The nodes calibrate while the arm is still: a lead-in holds every joint exactly at mid-range,
// then the motion fades in smoothly (the envelope's own rate adds at most
// 1.875 * amplitude / fade_in to the cap, which bounds the fade-in).
TEST(TruthGenerator, GivenSmoothRandomWithLeadInWhenGeneratedThenStillFirstThenMoving) {
  SmoothRandom sr;
  sr.seed = 4;
  sr.bandwidth_hz = 1.0;
  sr.max_rate_rad_s = 60 * kDeg;
  sr.lead_in_s = 1.5;
  sr.fade_in_s = 2.0;
  TruthGenerator g(arm_config(sr, 6.0));
  const auto arm = models::load_arm_urdf(kUrdf);
  const auto v = run(g);
  double moved = 0;
  for (const auto& s : v) {
    const double t = s.t_ns * 1e-9;
    for (int j = 0; j < 5; ++j) {
      const auto& jt = arm.joints[j];
      if (t < 1.5) {
        EXPECT_NEAR(s.q_joint[j], 0.5 * (jt.lower_rad + jt.upper_rad), 1e-6) << "t " << t;
        EXPECT_NEAR(s.qd_joint[j], 0.0, 1e-6);
      }
      const double amp = 0.5 * (jt.upper_rad - jt.lower_rad);
      EXPECT_LE(std::abs(s.qd_joint[j]), sr.max_rate_rad_s + 1.875 * amp / sr.fade_in_s + 1e-3);
      if (t > 3.5) moved = std::max(moved, std::abs(s.qd_joint[j]));
    }
    for (const auto& n : s.node) {
      if (t < 1.5) {
        EXPECT_LT(n.omega_S.norm(), 1e-6) << "t " << t;
      }
    }
  }
  EXPECT_GT(moved, 10 * kDeg);
}

}  // namespace
}  // namespace armtwin::sim
