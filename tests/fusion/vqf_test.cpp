// VQF: its building blocks against independent formulas (the Butterworth low-pass in the direct
// form, the gains against std::exp), then the filter in scenes whose truth is built with Eigen's
// double geometry: convergence from one resting sample, 6-axis heading, rest bias estimation,
// rejection of a magnetic disturbance, float against double, save and restore.
#include "fusion/vqf.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class VqfTest : public ::testing::Test {};
TYPED_TEST_SUITE(VqfTest, Scalars);

constexpr double kDt = 0.005;  // 200 Hz, within the paper's rates

// Heading error [rad] between an estimate and the truth: the z-angle of q_est * conj(q_true),
// as the BROAD benchmark defines it.
template <typename T>
double headingError(const Quat<T>& q, const Eigen::Quaterniond& truth) {
  const Eigen::Quaterniond e = toEigen(q).normalized() * truth.conjugate();
  return 2.0 * std::atan(std::fabs(e.z() / e.w()));
}

// One sample of a scene: truth attitude, and sensor readings consistent with it.
struct Sample {
  Eigen::Quaterniond q_WS;
  Eigen::Vector3d omega_S;
  Eigen::Vector3d f_S;
  Eigen::Vector3d m_S;
};

// Turning about world up at rate_rad_s from q0; the magnetometer sees field_W.
Sample turningSample(const Eigen::Quaterniond& q0, double rate_rad_s, double t,
                     const Eigen::Vector3d& field_W) {
  Sample s;
  s.q_WS = Eigen::Quaterniond(Eigen::AngleAxisd(rate_rad_s * t, Eigen::Vector3d::UnitZ())) * q0;
  s.omega_S = s.q_WS.conjugate() * Eigen::Vector3d(0, 0, rate_rad_s);
  s.f_S = restingF(s.q_WS);
  s.m_S = s.q_WS.conjugate() * field_W;
  return s;
}

template <typename T>
void step(Vqf<T>& f, const Sample& s, const Eigen::Vector3d& gyro_bias = Eigen::Vector3d::Zero()) {
  f.update(cast<T>(s.omega_S + gyro_bias), cast<T>(s.f_S), cast<T>(s.m_S), T(kDt));
}

template <typename T>
VqfParams<T> paramsWithDeclination() {
  VqfParams<T> p;
  p.declination_rad = T(declinationRad());
  return p;
}

// Butterworth low-pass of VQF in the textbook direct form (b0, 2 b0, b0; a1, a2) with std::tan.
struct DirectButterworth {
  double b0, a1, a2, x1 = 0, x2 = 0, y1 = 0, y2 = 0;
  DirectButterworth(double tau, double ts, double x0) {
    const double fc = std::sqrt(2.0) / (2.0 * kPi * tau);
    const double c = std::tan(kPi * fc * ts);
    const double d = c * c + std::sqrt(2.0) * c + 1.0;
    b0 = c * c / d;
    a1 = 2.0 * (c * c - 1.0) / d;
    a2 = (1.0 - std::sqrt(2.0) * c + c * c) / d;
    x1 = x2 = y1 = y2 = x0;  // steady state at x0
  }
  double step(double x) {
    const double y = b0 * (x + 2.0 * x1 + x2) - a1 * y1 - a2 * y2;
    x2 = x1;
    x1 = x;
    y2 = y1;
    y1 = y;
    return y;
  }
};

TYPED_TEST(VqfTest, GivenRandomInputWhenLowPassedThenStartIsTheMeanAndThenTheButterworthFilter) {
  using T = TypeParam;
  // GIVEN tau = 0.0475 s at 5 ms (averaging start of 10 samples) and a random signal around 9.8
  const double tau = 0.0475;
  const vqf_detail::LowPassCoefficients<T> k = vqf_detail::lowPassCoefficients(T(tau), T(kDt));
  vqf_detail::LowPassState<T, 1> s;
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  std::vector<double> x(400);
  for (double& v : x) {
    v = 9.8 + noise(rng);
  }
  // WHEN the first 10 samples pass, THEN the output is their running mean
  double sum = 0;
  for (int i = 0; i < 10; ++i) {
    const T xi = T(x[i]);
    T y;
    vqf_detail::lowPassStep(k, s, &xi, &y);
    sum += double(xi);
    EXPECT_NEAR(double(y), sum / (i + 1), 1e-5 * 10);
  }
  ASSERT_TRUE(s.running);
  // ... and afterwards the direct form started in the steady state of that mean
  DirectButterworth ref(tau, kDt, double(s.w[0]));
  double max_err = 0;
  for (std::size_t i = 10; i < x.size(); ++i) {
    const T xi = T(x[i]);
    T y;
    vqf_detail::lowPassStep(k, s, &xi, &y);
    max_err = std::max(max_err, std::fabs(double(y) - ref.step(double(xi))));
  }
  EXPECT_LT(max_err, (std::is_same_v<T, float> ? 1e-5 : 1e-12));
}

TYPED_TEST(VqfTest, GivenTimeConstantsWhenGainFromTauThenMatchesStdExp) {
  using T = TypeParam;
  const double tol = std::is_same_v<T, float> ? 3e-7 : 1e-15;
  for (double x : {1e-6, 3.9e-4, 0.01, 0.3, 0.5, 0.51, 1.0, 3.0, 17.0, 60.0}) {
    // GIVEN tau = 1 s and ts = x s; THEN the gain is 1 - exp(-x) (relative)
    const double want = -std::expm1(-x);
    EXPECT_NEAR(double(vqf_detail::gainFromTau(T(1), T(x))) / want, 1.0, tol) << x;
  }
  EXPECT_EQ(vqf_detail::gainFromTau(T(0), T(0.01)), T(1));
  EXPECT_EQ(vqf_detail::gainFromTau(T(-1), T(0.01)), T(0));
}

TYPED_TEST(VqfTest, GivenRestingNodeWhenStartedFromResetThenAttitudeIsTheTruthAtOnce) {
  using T = TypeParam;
  // GIVEN a node resting at roll 20, pitch -15, yaw 60 deg, the README field and its declination
  const Eigen::Quaterniond truth = truthFromEuler(20 * kDeg, -15 * kDeg, 60 * kDeg);
  Vqf<T> f(paramsWithDeclination<T>(), T(kDt));
  const Sample s = turningSample(truth, 0.0, 0.0, fieldW());
  // WHEN the first sample is processed, THEN tilt and heading are the truth (the accelerometer
  // filter starts on the mean and the heading filter at gain 1)
  step(f, s);
  const double tol = std::is_same_v<T, float> ? 1e-5 : 1e-9;
  EXPECT_LT(angleBetween(f.quat_WS(), truth), tol);
  // ... and they stay there over 60 s at rest (rest detection and bias estimation running)
  for (int k = 0; k < 12000; ++k) {
    step(f, s);
  }
  EXPECT_LT(angleBetween(f.quat_WS(), truth), (std::is_same_v<T, float> ? 1e-4 : 1e-6));
  EXPECT_TRUE(f.restDetected());
}

TYPED_TEST(VqfTest, GivenSixAxisWhenTurningAndRestingThenHeadingFollowsTheGyroAlone) {
  using T = TypeParam;
  // GIVEN a 6-axis filter and a tilted node whose magnetometer reads a field far from the truth
  VqfParams<T> p;
  p.use_magnetometer = false;
  Vqf<T> f(p, T(kDt));
  const Eigen::Quaterniond q0 = truthFromEuler(10 * kDeg, -20 * kDeg, 0.0);
  const Eigen::Vector3d wrong_field(30.0, 0.0, 0.0);
  step(f, turningSample(q0, 0.0, 0.0, wrong_field));
  const double yaw0 = double(f.euler().yaw_rad);
  // WHEN it turns 90 deg about world up in 3 s, then rests 30 s
  const double rate = (kPi / 2) / 3.0;
  for (int k = 1; k <= 600; ++k) {
    step(f, turningSample(q0, rate, k * kDt, wrong_field));
  }
  const Eigen::Quaterniond q_end = turningSample(q0, rate, 3.0, wrong_field).q_WS;
  double yaw_20s = 0;
  for (int k = 0; k < 6000; ++k) {
    step(f, turningSample(q_end, 0.0, 0.0, wrong_field));
    if (k == 4000) {
      yaw_20s = double(f.euler().yaw_rad);
    }
  }
  // THEN the heading changed by the 90 deg turned, and holds still at rest. Not exactly: the first
  // sample's full tilt correction reads to the motion bias update as a rate (clipped at 2 deg/s),
  // which leaves a bias of about 4e-5 rad/s until the rest update removes it (the paper's clip
  // exists to bound this).
  EXPECT_NEAR(wrap(double(f.euler().yaw_rad) - yaw0), kPi / 2, 0.1 * kDeg);
  EXPECT_NEAR(double(f.euler().yaw_rad), yaw_20s, 0.01 * kDeg);
  // ... the tilt is the truth, and the magnetometer had no say
  const Eigen::Vector3d up_est = toEigen(f.quat_WS()).conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d up_true = q_end.conjugate() * Eigen::Vector3d::UnitZ();
  EXPECT_LT((up_est - up_true).norm(), (std::is_same_v<T, float> ? 1e-5 : 1e-6));
  EXPECT_EQ(f.getState().mag_ref_norm, T(0));
}

TYPED_TEST(VqfTest, GivenConstantGyroBiasWhenAtRestThenBiasEstimateConvergesToIt) {
  using T = TypeParam;
  // GIVEN a resting node whose gyro reads a constant bias of about 1 deg/s per axis
  const Eigen::Quaterniond truth = truthFromEuler(-25 * kDeg, 10 * kDeg, 120 * kDeg);
  const Eigen::Vector3d bias(0.01, -0.015, 0.02);  // [rad/s]
  Vqf<T> f(paramsWithDeclination<T>(), T(kDt));
  const Sample s = turningSample(truth, 0.0, 0.0, fieldW());
  // WHEN it runs 30 s
  for (int k = 0; k < 6000; ++k) {
    step(f, s, bias);
  }
  // THEN rest is detected, the estimate equals the bias within 0.001 deg/s (in rest the estimate
  // is the Kalman-weighted mean of the low-passed gyro: its error falls as 1/n until the variance
  // reaches sigma_rest^2, then with a time constant near 9 s at 200 Hz), and the attitude holds
  EXPECT_TRUE(f.restDetected());
  const double tol = 0.001 * kDeg;
  EXPECT_NEAR(double(f.bias_rad_s().x()), bias.x(), tol);
  EXPECT_NEAR(double(f.bias_rad_s().y()), bias.y(), tol);
  EXPECT_NEAR(double(f.bias_rad_s().z()), bias.z(), tol);
  EXPECT_LT(angleBetween(f.quat_WS(), truth), 0.05 * kDeg);
  // ... and the reported uncertainty has dropped well below its start (0.5 deg/s)
  EXPECT_LT(double(f.biasSigma_rad_s()), 0.05 * kDeg);
}

// A node that never rests (heading, roll and pitch swing at 0.2, 0.7, 0.45 rad/s), gyro bias b,
// 180 s. Returns the largest attitude error over the last 80 s; *est the final bias estimate.
template <typename T>
double movingBiasedRun(bool motion_bias_est, const Eigen::Vector3d& b, Vec3<T>* est, int* rest) {
  VqfParams<T> p = paramsWithDeclination<T>();
  p.motion_bias_est = motion_bias_est;
  Vqf<T> f(p, T(kDt));
  const Eigen::Quaterniond q0 = truthFromEuler(15 * kDeg, 5 * kDeg, -40 * kDeg);
  auto q_at = [&](double t) {
    return Eigen::Quaterniond(
               Eigen::AngleAxisd(3.0 * std::sin(0.2 * t), Eigen::Vector3d::UnitZ())) *
           Eigen::AngleAxisd(0.5 * std::sin(0.7 * t), Eigen::Vector3d::UnitX()) *
           Eigen::AngleAxisd(0.4 * std::sin(0.45 * t), Eigen::Vector3d::UnitY()) * q0;
  };
  double worst = 0;
  *rest = 0;
  for (int k = 0; k < 36000; ++k) {
    const double t = k * kDt;
    const Eigen::Quaterniond q = q_at(t);
    const Eigen::AngleAxisd d(q_at(t - kDt).conjugate() * q);
    Sample s{q, d.axis() * (d.angle() / kDt), restingF(q), restingM(q)};
    step(f, s, b);
    *rest += f.restDetected() ? 1 : 0;
    if (t > 100) {
      worst = std::max(worst, angleBetween(f.quat_WS(), q));
    }
  }
  *est = f.bias_rad_s();
  return worst;
}

TYPED_TEST(VqfTest, GivenBiasedGyroAndNoRestWhenMovingThenMotionUpdateEstimatesTheBias) {
  using T = TypeParam;
  // GIVEN a node that keeps moving, and a gyro bias of 0.3 to 0.6 deg/s per axis
  const Eigen::Vector3d b(0.01, -0.008, 0.005);
  Vec3<T> est;
  int rest = 0;
  // WHEN it runs 180 s with the motion bias update
  const double err_on = movingBiasedRun<T>(true, b, &est, &rest);
  // THEN rest was never detected, the estimate approaches b (within 10 % of |b|: the update
  // only sees the horizontal part of the bias in E, and the sensor's axes take turns there) ...
  EXPECT_EQ(rest, 0);
  EXPECT_LT((Eigen::Vector3d(double(est.x()), double(est.y()), double(est.z())) - b).norm(),
            0.1 * b.norm());
  // ... and the attitude error is well below that of the same run without the motion update
  Vec3<T> est_off;
  const double err_off = movingBiasedRun<T>(false, b, &est_off, &rest);
  EXPECT_EQ(est_off, Vec3<T>::Zero());
  EXPECT_LT(err_on, 0.5 * err_off);
}

// The scene of the disturbance test: turn 10 s at 0.6 rad/s (the first field is accepted after
// 5 s of turning), rest 15 s (the bias transient of the rest onset settles), 10 s with the field
// turned by 30 deg about the horizontal north-east axis, 10 s undisturbed again. Returns the
// largest heading error from the disturbance's start to the end.
template <typename T>
double disturbanceRun(bool rejection, bool* detected_before, bool* detected_during,
                      Vqf<T>* out = nullptr) {
  VqfParams<T> p = paramsWithDeclination<T>();
  p.mag_dist_rejection = rejection;
  Vqf<T> f(p, T(kDt));
  const Eigen::Quaterniond q0 = truthFromEuler(15 * kDeg, 5 * kDeg, -40 * kDeg);
  const double rate = 0.6;
  int k = 0;
  for (; k <= 2000; ++k) {  // the gyro of sample k is the rate over (t_k-1, t_k]
    step(f, turningSample(q0, rate, k * kDt, fieldW()));
  }
  const Eigen::Quaterniond q_rest = turningSample(q0, rate, 2000 * kDt, fieldW()).q_WS;
  for (int i = 0; i < 3000; ++i) {
    step(f, turningSample(q_rest, 0.0, 0.0, fieldW()));
  }
  *detected_before = f.magDistDetected();
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  const Eigen::Vector3d disturbed = Eigen::AngleAxisd(30 * kDeg, axis) * fieldW();
  double worst = 0;
  *detected_during = true;
  for (int i = 0; i < 4000; ++i) {
    const bool on = i < 2000;
    step(f, turningSample(q_rest, 0.0, 0.0, on ? disturbed : fieldW()));
    if (on && i > 10) {
      *detected_during = *detected_during && f.magDistDetected();
    }
    worst = std::max(worst, headingError(f.quat_WS(), q_rest));
  }
  if (out != nullptr) {
    *out = f;
  }
  return worst;
}

TYPED_TEST(VqfTest, GivenFieldTurnedThirtyDegreesForTenSecondsWhenRejectionOnThenHeadingHolds) {
  using T = TypeParam;
  // GIVEN the disturbed field: its dip and its horizontal direction both moved by over 10 deg
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 1, 0).normalized();
  const Eigen::Vector3d d = Eigen::AngleAxisd(30 * kDeg, axis) * fieldW();
  const Eigen::Vector3d m = fieldW();
  auto dip = [](const Eigen::Vector3d& v) { return std::atan2(-v.z(), v.head<2>().norm()); };
  ASSERT_GT(std::fabs(dip(d) - dip(m)), 10 * kDeg);
  ASSERT_GT(std::fabs(wrap(std::atan2(d.x(), d.y()) - std::atan2(m.x(), m.y()))), 10 * kDeg);
  // WHEN the scene runs with rejection
  bool before = true, during = false;
  const double err = disturbanceRun<T>(true, &before, &during);
  // THEN the field was learned and trusted before, flagged throughout, and heading held within
  // 0.15 deg: the 50 ms low-pass on norm and dip lets the first few disturbed samples through at
  // the full gain (about 0.08 deg at 30 deg disagreement), the rest is gyro drift
  EXPECT_FALSE(before);
  EXPECT_TRUE(during);
  EXPECT_LT(err, 0.15 * kDeg);
  // ... whereas without rejection the same disturbance pulls the heading off by degrees
  const double err_off = disturbanceRun<T>(false, &before, &during);
  EXPECT_GT(err_off, 5 * kDeg);
}

TEST(VqfFloatDouble, GivenSameSceneWhenRunInFloatAndDoubleThenOutputsAgreeClosely) {
  // GIVEN a node swinging in heading (+-170 deg) and roll (+-30 deg), a gyro bias of 0.2 to
  // 0.5 deg/s per axis, and seeded noise on every sensor
  Vqf<float> ff(paramsWithDeclination<float>(), float(kDt));
  Vqf<double> fd(paramsWithDeclination<double>(), kDt);
  std::mt19937 rng(11);
  std::normal_distribution<double> n(0.0, 1.0);
  auto noise3 = [&]() {  // three draws in a fixed order
    const double x = n(rng);
    const double y = n(rng);
    return Eigen::Vector3d(x, y, n(rng));
  };
  const Eigen::Quaterniond q0 = truthFromEuler(15 * kDeg, 5 * kDeg, -40 * kDeg);
  const Eigen::Vector3d bias(0.005, -0.008, 0.003);
  double worst = 0;
  // WHEN both run 60 s on the same samples (the gyro reads the rotation vector of each step's
  // attitude change over dt)
  auto q_at = [&](double t) {
    return Eigen::Quaterniond(
               Eigen::AngleAxisd(3.0 * std::sin(0.2 * t), Eigen::Vector3d::UnitZ())) *
           Eigen::Quaterniond(
               Eigen::AngleAxisd(0.5 * std::sin(0.7 * t), Eigen::Vector3d::UnitX())) *
           q0;
  };
  for (int k = 0; k < 12000; ++k) {
    const double t = k * kDt;
    Sample s;
    s.q_WS = q_at(t);
    const Eigen::AngleAxisd d(q_at(t - kDt).conjugate() * s.q_WS);
    s.omega_S = d.axis() * (d.angle() / kDt);
    s.f_S = restingF(s.q_WS);
    s.m_S = restingM(s.q_WS);
    const Eigen::Vector3d w = s.omega_S + bias + 0.01 * noise3();
    const Eigen::Vector3d a = s.f_S + 0.05 * noise3();
    const Eigen::Vector3d m = s.m_S + 0.3 * noise3();
    ff.update(cast<float>(w), cast<float>(a), cast<float>(m), float(kDt));
    fd.update(w, a, m, kDt);
    worst = std::max(worst, angleBetween(ff.quat_WS(), toEigen(fd.quat_WS())));
  }
  // THEN they agree within 0.01 deg throughout (float's rounding, not a different algorithm)
  EXPECT_LT(worst, 0.01 * kDeg);
  EXPECT_NEAR(double(ff.bias_rad_s().x()), fd.bias_rad_s().x(), 1e-5);
}

TYPED_TEST(VqfTest, GivenSavedStateWhenRestoredThenRunContinuesBitIdentically) {
  using T = TypeParam;
  Vqf<T> a(paramsWithDeclination<T>(), T(kDt));
  Vqf<T> b(paramsWithDeclination<T>(), T(kDt));
  const WanderingInput input{.dt_s = kDt, .omega_z_rad_s = 0.4, .mag_every = 4};
  input.run(0, 3000, a);
  // GIVEN b restored from a's state; WHEN both continue on the same inputs; THEN equal bits
  b.setState(a.getState());
  input.run(3000, 6000, a, b);
  expectSameBits(a.quat_WS(), b.quat_WS());
  EXPECT_EQ(a.bias_rad_s(), b.bias_rad_s());
  EXPECT_EQ(a.getState().bias_P, b.getState().bias_P);
  EXPECT_TRUE(sameBits(a.delta_rad(), b.delta_rad()));
  // ... while a filter reset at the split point differs
  Vqf<T> c(paramsWithDeclination<T>(), T(kDt));
  input.run(3000, 6000, c);
  EXPECT_FALSE(sameBits(a.quat_WS().w, c.quat_WS().w) && sameBits(a.quat_WS().z, c.quat_WS().z));
}

}  // namespace
}  // namespace armtwin::fusion::test
