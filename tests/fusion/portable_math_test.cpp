// The portable elementary functions against std:: evaluated in long double (glibc's x87 versions,
// an independent implementation), in ulp of the tested type.
#include "fusion/portable_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class PortableMath : public ::testing::Test {};
TYPED_TEST_SUITE(PortableMath, Scalars);

// Error of `got` against the exact `ref` in ulp of T at ref; below `abs_floor` it counts as 0.
template <typename T>
double ulpError(T got, long double ref, double abs_floor) {
  const long double err = std::fabs(static_cast<long double>(got) - ref);
  if (err <= abs_floor) {
    return 0.0;
  }
  const T r = static_cast<T>(std::fabs(ref));
  const T ulp = std::nextafter(r, std::numeric_limits<T>::infinity()) - r;
  return static_cast<double>(err / static_cast<long double>(ulp));
}

template <typename T>
constexpr double absFloor() {
  return std::is_same_v<T, float> ? 1e-7 : 1e-15;
}

// Stated accuracy (fusion/portable_math.hpp): sin/cos <= 2 ulp, atan2/asin <= 3 ulp.
constexpr double kMaxUlp = 2.0;
constexpr double kMaxUlpInverse = 3.0;

TYPED_TEST(PortableMath, GivenAnglesUpTo20RadWhenSinCosThenWithin2UlpOfStd) {
  using T = TypeParam;
  double worst = 0.0;
  for (int i = -200000; i <= 200000; ++i) {
    const T x = T(i) * T(1e-4);
    T s;
    T c;
    pm::sinCos(x, s, c);
    const long double xl = static_cast<long double>(x);
    worst = std::max(worst, ulpError(s, std::sin(xl), absFloor<T>()));
    worst = std::max(worst, ulpError(c, std::cos(xl), absFloor<T>()));
    ASSERT_LE(worst, kMaxUlp) << "x = " << x;
  }
  // Far from the origin, still inside the stated range |x| <= 1e4.
  for (T x : {T(123.456), T(-987.654), T(9999.0), T(-4321.5)}) {
    EXPECT_LE(ulpError(pm::sin(x), std::sin(static_cast<long double>(x)), absFloor<T>()), kMaxUlp);
    EXPECT_LE(ulpError(pm::cos(x), std::cos(static_cast<long double>(x)), absFloor<T>()), kMaxUlp);
  }
  ::testing::Test::RecordProperty("worst_ulp_sincos", std::to_string(worst));
}

TYPED_TEST(PortableMath, GivenAllQuadrantsWhenAtan2ThenWithin3UlpOfStd) {
  using T = TypeParam;
  double worst = 0.0;
  for (int i = -3600; i <= 3600; ++i) {
    const double ang = i * 0.05 * kDeg;
    for (double rad : {1e-3, 0.7, 1.0, 42.0}) {
      const T y = T(rad * std::sin(ang));
      const T x = T(rad * std::cos(ang));
      const long double ref = std::atan2(static_cast<long double>(y), static_cast<long double>(x));
      worst = std::max(worst, ulpError(pm::atan2(y, x), ref, 0.0));
      ASSERT_LE(worst, kMaxUlpInverse) << "y = " << y << " x = " << x;
    }
  }
  // Axes, where the branches meet.
  EXPECT_EQ(pm::atan2(T(0), T(1)), T(0));
  EXPECT_EQ(pm::atan2(T(1), T(1)), T(std::atan2(1.0L, 1.0L)));
  EXPECT_NEAR(double(pm::atan2(T(1), T(0))), kPi / 2, 1e-7);
  EXPECT_NEAR(double(pm::atan2(T(0), T(-1))), kPi, 3e-7);
  EXPECT_NEAR(double(pm::atan2(T(-1), T(0))), -kPi / 2, 1e-7);
  EXPECT_EQ(pm::atan2(T(0), T(0)), T(0));
  ::testing::Test::RecordProperty("worst_ulp_atan2", std::to_string(worst));
}

TYPED_TEST(PortableMath, GivenArgumentsInUnitIntervalWhenAsinThenWithin3UlpOfStd) {
  using T = TypeParam;
  double worst = 0.0;
  for (int i = -100000; i <= 100000; ++i) {
    const T x = T(i) * T(1e-5);
    worst = std::max(worst, ulpError(pm::asin(x), std::asin(static_cast<long double>(x)), 0.0));
    ASSERT_LE(worst, kMaxUlpInverse) << "x = " << x;
  }
  // A rounding excess beyond +-1 is clamped, never NaN.
  EXPECT_NEAR(double(pm::asin(T(1) + std::numeric_limits<T>::epsilon())), kPi / 2, 1e-7);
  EXPECT_NEAR(double(pm::asin(T(-1.5))), -kPi / 2, 1e-7);
  ::testing::Test::RecordProperty("worst_ulp_asin", std::to_string(worst));
}

TYPED_TEST(PortableMath, GivenAnyAngleWhenWrapPiThenInHalfOpenRangeAndCongruent) {
  using T = TypeParam;
  for (int i = -20000; i <= 20000; ++i) {
    const T x = T(i) * T(0.00317);
    const T w = pm::wrapPi(x);
    EXPECT_LE(double(w), kPi + 1e-6);
    EXPECT_GT(double(w), -kPi - 1e-6);
    // Same angle: compare through the exact remainder in long double.
    const long double ref =
        std::remainder(static_cast<long double>(x), 2.0L * 3.14159265358979323846264338L);
    const long double diff = std::fabs(static_cast<long double>(w) - ref);
    const long double diff_wrapped = std::fabs(diff - 2.0L * 3.14159265358979323846264338L);
    EXPECT_LE(double(std::min(diff, diff_wrapped)),
              4.0 * double(std::numeric_limits<T>::epsilon()) * (1.0 + std::fabs(double(x))));
  }
}

TYPED_TEST(PortableMath, GivenOutOfRangeOrNaNWhenCalledThenNoUndefinedBehaviour) {
  using T = TypeParam;
  const T nan = std::numeric_limits<T>::quiet_NaN();
  EXPECT_TRUE(std::isnan(pm::sin(nan)));
  EXPECT_TRUE(std::isnan(pm::wrapPi(nan)));
  EXPECT_TRUE(std::isfinite(pm::cos(T(1e20))));
  EXPECT_TRUE(std::isnan(pm::cos(nan)));
  EXPECT_TRUE(std::isnan(pm::atan2(nan, T(1))));
}

}  // namespace
}  // namespace armtwin::fusion::test
