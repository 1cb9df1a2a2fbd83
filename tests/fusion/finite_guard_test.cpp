// The filters' non-finite guard (fusion/finite_guard.hpp): a NaN or an infinity in any input, or
// in the state, restarts the filter and is counted, so no output is ever non-finite; on finite
// inputs the guarded step is the unguarded one bit for bit.
#include "fusion/finite_guard.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include "fusion/madgwick.hpp"
#include "fusion/mahony_ekf.hpp"
#include "fusion/vqf.hpp"
#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class FiniteGuardTest : public ::testing::Test {};
TYPED_TEST_SUITE(FiniteGuardTest, Scalars);

template <typename T>
bool finite(const Quat<T>& q) {
  return std::isfinite(q.w) && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
}
template <typename T>
bool finite(const EulerAngles<T>& e) {
  return std::isfinite(e.roll_rad) && std::isfinite(e.pitch_rad) && std::isfinite(e.yaw_rad);
}

// A resting sample of a node tilted 20 deg about x.
template <typename T>
struct Rest {
  Eigen::Quaterniond q = truthFromEuler(20 * kDeg, 0, 0);
  Vec3<T> f = cast<T>(restingF(q));
  Vec3<T> m = cast<T>(Eigen::Vector3d(q.conjugate() * fieldW()));
  Vec3<T> w = Vec3<T>::Zero();
};

TYPED_TEST(FiniteGuardTest, GivenANonFiniteInputWhenTheMahonyEkfStepsThenItRestartsAndCountsIt) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  const Rest<T> s;
  struct Case {
    const char* what;
    Vec3<T> w, f;
    T dt;
  };
  const Case cases[] = {
      {"NaN gyro", Vec3<T>(nan, 0, 0), s.f, T(0.001)},
      {"infinite gyro", Vec3<T>(0, inf, 0), s.f, T(0.001)},
      {"infinite accelerometer", s.w, Vec3<T>(inf, 0, T(9.8)), T(0.001)},
      {"NaN dt", s.w, s.f, nan},
  };
  for (const Case& c : cases) {
    for (bool paper : {false, true}) {
      // GIVEN a Mahony-EKF (robust defaults, or the paper's form) settled on the resting node
      MahonyEkf<T> f(paper ? paperMahonyEkfParams<T>() : MahonyEkfParams<T>{}, T(0.001));
      for (int k = 0; k < 100; ++k) f.update(s.w, s.f, s.m, T(0.001), k % 10 == 0);
      ASSERT_TRUE(f.initialised());
      // WHEN one step has the bad input
      f.update(c.w, c.f, s.m, c.dt, false);
      // THEN the filter restarted (counted), every output finite
      EXPECT_EQ(f.guardCounters().state_resets, 1u) << c.what << (paper ? " paper" : "");
      EXPECT_FALSE(f.initialised()) << c.what;
      EXPECT_TRUE(finite(f.quatBefore_WS()) && finite(f.eulerBefore()) && finite(f.eulerAfter()))
          << c.what;
      // AND the next valid sample starts it again at the resting attitude (roll 20 deg)
      f.update(s.w, s.f, s.m, T(0.001), true);
      EXPECT_TRUE(f.initialised()) << c.what;
      EXPECT_NEAR(double(f.eulerAfter().roll_rad), 20 * kDeg, 1e-4) << c.what;
    }
  }
}

TYPED_TEST(FiniteGuardTest,
           GivenANaNMagnetometerOrAccelerometerWhenTheMahonyEkfStepsThenItsCorrectionIsDropped) {
  using T = TypeParam;
  const Rest<T> s;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  for (bool accel : {false, true}) {
    MahonyEkf<T> f(MahonyEkfParams<T>{}, T(0.001));
    for (int k = 0; k < 100; ++k) f.update(s.w, s.f, s.m, T(0.001), k % 10 == 0);
    const Vec3<T> bad(nan, nan, nan);
    f.update(s.w, accel ? bad : s.f, accel ? s.m : bad, T(0.001), true);
    // THEN the norm band rejects the NaN sample (its comparisons are false): no correction from
    // it, no restart, the outputs finite
    if (accel) {
      EXPECT_FALSE(f.mahony().lastAccelUsed());
    } else {
      EXPECT_FALSE(f.mahony().lastMagUsed());
    }
    EXPECT_EQ(f.guardCounters().state_resets, 0u);
    EXPECT_TRUE(f.initialised());
    EXPECT_TRUE(finite(f.eulerAfter()) && finite(f.quatBefore_WS()));
  }
}

TYPED_TEST(FiniteGuardTest, GivenANaNInTheStateWhenTheNextStepRunsThenTheFilterRestarts) {
  using T = TypeParam;
  const Rest<T> s;
  MahonyEkf<T> f(MahonyEkfParams<T>{}, T(0.001));
  for (int k = 0; k < 10; ++k) f.update(s.w, s.f, s.m);
  auto st = f.getState();
  st.mahony.integral_e.x() = std::numeric_limits<T>::quiet_NaN();  // a corrupted state
  f.setState(st);
  f.update(s.w, s.f, s.m);
  EXPECT_EQ(f.guardCounters().state_resets, 1u);
  EXPECT_TRUE(finite(f.eulerAfter()));
}

TYPED_TEST(FiniteGuardTest,
           GivenFiniteRandomInputsWhenGuardedThenEveryStepEqualsTheUnguardedBitForBit) {
  using T = TypeParam;
  // GIVEN the guarded filters and the unguarded composition (Mahony's step, then the EKF on
  // Mahony's Euler angles, as MahonyEkf composes them) on the same random finite stream
  const MahonyEkfParams<T> p{};
  MahonyEkf<T> guarded(p, T(0.001));
  Mahony<T> mahony(p.mahony, T(0.001));
  EulerEkf<T> ekf(p.ekf, T(0.001));
  Mahony<T> mahony_alone(p.mahony, T(0.001));
  Mahony<T> mahony_ref(p.mahony, T(0.001));
  uint64_t x = 12345;
  auto u = [&x] {  // uniform in [-1, 1)
    x = x * 6364136223846793005ULL + 1442695040888963407ULL;
    return T(static_cast<double>(x >> 11) * 0x1.0p-53 * 2.0 - 1.0);
  };
  int compared = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec3<T> w(u() * T(3), u() * T(3), u() * T(3));
    const Vec3<T> f(u() * T(3), u() * T(3), T(9.8) + u() * T(4));
    const Vec3<T> m(T(30) + u() * T(10), u() * T(10), T(-37) + u() * T(10));
    const bool fresh = k % 10 == 0;
    guarded.update(w, f, m, T(0.001), fresh);
    mahony.updateUnguarded(w, f, m, T(0.001), fresh);
    if (mahony.getState().initialised) {
      const Vec3<T> z = toVector(toEuler(mahony.quat_WS()));
      ekf.update(mahony.biasCorrectedRate(w), z, f, T(0.001), mahony.lastAccelRejected(),
                 mahony.lastMagRejected());
    }
    mahony_alone.update(w, f, m, T(0.001), fresh);
    mahony_ref.updateUnguarded(w, f, m, T(0.001), fresh);
    // THEN the same bits
    const auto a = guarded.eulerAfter(), b = ekf.euler();
    ASSERT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "step " << k;
    const auto qa = guarded.quatBefore_WS(), qb = mahony.quat_WS();
    ASSERT_EQ(std::memcmp(&qa, &qb, sizeof qa), 0) << "step " << k;
    const auto qc = mahony_alone.quat_WS(), qd = mahony_ref.quat_WS();
    ASSERT_EQ(std::memcmp(&qc, &qd, sizeof qc), 0) << "step " << k;
    ++compared;
  }
  EXPECT_EQ(guarded.guardCounters().state_resets, 0u);
  EXPECT_EQ(compared, 20000);
}

TYPED_TEST(FiniteGuardTest,
           GivenANonFiniteGyroWhenMahonyMadgwickOrVqfStepsThenEachRestartsAndStaysFinite) {
  using T = TypeParam;
  const Rest<T> s;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  const T inf = std::numeric_limits<T>::infinity();
  for (const T bad : {nan, inf}) {
    const Vec3<T> w(T(0), bad, T(0));
    Mahony<T> mahony(paperMahonyParams<T>(), T(0.001));  // no rest bias: q alone would hide it
    Madgwick<T> madgwick(MadgwickParams<T>{}, T(0.001));
    Vqf<T> vqf(VqfParams<T>{}, T(0.001), T(0.01));
    for (int k = 0; k < 50; ++k) {
      mahony.update(s.w, s.f, s.m, T(0.001), true);
      madgwick.update(s.w, s.f, s.m, T(0.001), true);
      vqf.update(s.w, s.f, s.m, T(0.001), k % 10 == 0);
    }
    mahony.update(w, s.f, s.m, T(0.001), false);
    madgwick.update(w, s.f, s.m, T(0.001), false);
    vqf.update(w, s.f, s.m, T(0.001), false);
    EXPECT_EQ(mahony.guardCounters().state_resets, 1u);
    EXPECT_EQ(madgwick.guardCounters().state_resets, 1u);
    EXPECT_EQ(vqf.guardCounters().state_resets, 1u);
    EXPECT_TRUE(finite(mahony.quat_WS()) && finite(madgwick.quat_WS()) && finite(vqf.quat_WS()));
    // AND they run on afterwards, finite
    for (int k = 0; k < 50; ++k) {
      mahony.update(s.w, s.f, s.m, T(0.001), true);
      madgwick.update(s.w, s.f, s.m, T(0.001), true);
      vqf.update(s.w, s.f, s.m, T(0.001), k % 10 == 0);
    }
    EXPECT_TRUE(finite(mahony.euler()) && finite(madgwick.euler()) && finite(vqf.euler()));
    EXPECT_NEAR(double(mahony.euler().roll_rad), 20 * kDeg, 1e-3);
  }
}

}  // namespace
}  // namespace armtwin::fusion::test
