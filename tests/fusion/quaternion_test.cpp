// Quaternion helpers against Eigen's double geometry.
#include "fusion/quaternion.hpp"

#include <gtest/gtest.h>

#include "tests/fusion/fusion_test_util.hpp"

namespace armtwin::fusion::test {
namespace {

template <typename T>
class QuaternionTest : public ::testing::Test {};
TYPED_TEST_SUITE(QuaternionTest, Scalars);

constexpr double kTol(bool is_float) {
  return is_float ? 1e-6 : 1e-13;
}

TYPED_TEST(QuaternionTest, GivenEulerTriplesWhenConvertedThenMatchEigenAndRoundTrip) {
  using T = TypeParam;
  const double tol = kTol(std::is_same_v<T, float>);
  for (double roll : {-179.0, -90.0, -20.0, 0.0, 33.0, 150.0}) {
    for (double pitch : {-85.0, -30.0, 0.0, 10.0, 60.0, 89.0}) {
      for (double yaw : {-170.0, -45.0, 0.0, 5.0, 100.0, 180.0}) {
        // GIVEN a z-y-x triple; WHEN fromEuler; THEN the rotation of Rz*Ry*Rx
        const EulerAngles<T> e{T(roll * kDeg), T(pitch * kDeg), T(yaw * kDeg)};
        const Quat<T> q = fromEuler(e);
        const Eigen::Quaterniond ref = truthFromEuler(roll * kDeg, pitch * kDeg, yaw * kDeg);
        ASSERT_LT(angleBetween(q, ref), 10 * tol);
        // ... and eqs 6-8 give the triple back (away from the 89 deg pitch conditioning)
        if (std::fabs(pitch) < 86) {
          const EulerAngles<T> back = toEuler(q);
          EXPECT_NEAR(wrap(double(back.roll_rad) - roll * kDeg), 0.0, 10 * tol);
          EXPECT_NEAR(double(back.pitch_rad), pitch * kDeg, 10 * tol);
          EXPECT_NEAR(wrap(double(back.yaw_rad) - yaw * kDeg), 0.0, 10 * tol);
        }
        // ... and rotate() is Eigen's rotation
        const Eigen::Vector3d v(0.3, -1.2, 2.5);
        EXPECT_LT((toEigen(q) * v - rotate(q, cast<T>(v)).template cast<double>()).norm(),
                  10 * tol * 3);
      }
    }
  }
}

TYPED_TEST(QuaternionTest, GivenRotationVectorsWhenExpThenAxisAngleQuaternion) {
  using T = TypeParam;
  const double tol = kTol(std::is_same_v<T, float>);
  // Small (series branch) and large (sin/cos branch) angles, either side of the 0.2 rad switch
  for (double angle : {0.0, 1e-6, 1e-3, 0.1, 0.19, 0.21, 1.0, 3.0}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
    const Quat<T> q = expRotationVector<T>(cast<T>(axis * angle));
    const Eigen::Quaterniond ref(Eigen::AngleAxisd(angle, axis));
    EXPECT_NEAR(double(q.w), ref.w(), tol) << angle;
    EXPECT_NEAR(double(q.x), ref.x(), tol) << angle;
    EXPECT_NEAR(double(q.y), ref.y(), tol) << angle;
    EXPECT_NEAR(double(q.z), ref.z(), tol) << angle;
  }
}

}  // namespace
}  // namespace armtwin::fusion::test
