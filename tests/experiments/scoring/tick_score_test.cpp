#include "experiments/scoring/tick_score.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace armtwin::experiments {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Quaterniond rz(double a) {
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, Eigen::Vector3d::UnitZ()));
}

TEST(TickScore, GivenAHeadingErrorWhenOneTickIsScoredThenEveryPartHoldsItsClosedForm) {
  // GIVEN an estimate 10 deg about z from a level truth, its yaw 10 deg and roll -190 deg off
  // (wrapped: +170 deg)
  const float rpy_est[3] = {static_cast<float>(-190 * kDeg), 0.0f, static_cast<float>(10 * kDeg)};
  const double rpy_true[3] = {0.0, 0.0, 0.0};
  NodeScore ns;
  // WHEN one tick is scored
  score_tick(ns, 2.0, rpy_est, rz(10 * kDeg), rpy_true, Eigen::Quaterniond::Identity());
  // THEN the quaternion errors are all heading and the Euler errors are the wrapped differences
  EXPECT_NEAR(ns.total.mean(), 10 * kDeg, 1e-12);
  EXPECT_NEAR(ns.heading.mean(), 10 * kDeg, 1e-12);
  EXPECT_NEAR(ns.inclination.mean(), 0.0, 1e-12);
  EXPECT_NEAR(ns.rpy[0].mean(), 170 * kDeg, 1e-6);
  EXPECT_EQ(ns.rpy[1].mean(), 0.0);
  EXPECT_NEAR(ns.rpy[2].mean(), 10 * kDeg, 1e-6);
  EXPECT_EQ(ns.drift[2].count(), 1);
}

TEST(TickScore, GivenOnlyTheQuaternionPartWhenScoredThenNoEulerErrorIsAdded) {
  // GIVEN no Euler angles at all
  NodeScore ns;
  // WHEN scored with the quaternion part only
  score_tick(ns, 0.0, nullptr, rz(0.5), nullptr, rz(0.2), TickParts{false, true});
  // THEN the quaternion errors hold one sample of 0.3 rad and the Euler ones none
  EXPECT_EQ(ns.total.count(), 1);
  EXPECT_NEAR(ns.total.mean(), 0.3, 1e-12);
  EXPECT_EQ(ns.rpy[0].count(), 0);
  EXPECT_EQ(ns.drift[0].count(), 0);
}

TEST(TickScore, GivenEulerAnglesWhenTurnedIntoAQuaternionThenItIsRzRyRx) {
  // GIVEN z-y-x angles
  const float rpy[3] = {0.3f, -0.7f, 2.5f};
  // WHEN converted
  const Eigen::Quaterniond q = from_rpy(rpy);
  // THEN it is the composition of the three axis rotations (Eigen's own)
  const Eigen::Quaterniond ref =
      Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) *
      Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
      Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX());
  EXPECT_NEAR(q.w(), ref.w(), 1e-15);
  EXPECT_NEAR(q.x(), ref.x(), 1e-15);
  EXPECT_NEAR(q.y(), ref.y(), 1e-15);
  EXPECT_NEAR(q.z(), ref.z(), 1e-15);
}

TEST(TickScore, GivenAttitudeSumsWhenFedTheRunnersTicksThenTheyEqualTheRunningStatsBitForBit) {
  // GIVEN the templated sums the lanes use, instantiated for double, and RunningStats
  AttitudeSums<ScoreMath, double> sums;
  NodeScore ns;
  // WHEN both take the same ticks
  for (int i = 0; i < 50; ++i) {
    const double a = 0.01 * i - 0.2;
    const Eigen::Quaterniond est(Eigen::AngleAxisd(a, Eigen::Vector3d(1, 2, 3).normalized()));
    sums.add(fusion::Quat<double>{est.w(), est.x(), est.y(), est.z()},
             fusion::Quat<double>{1.0, 0.0, 0.0, 0.0});
    score_tick(ns, 0.001 * i, nullptr, est, nullptr, Eigen::Quaterniond::Identity(),
               TickParts{false, true});
  }
  // THEN every sum agrees exactly
  const RunningStats t =
      RunningStats::from_sums(sums.n, sums.total.mean, sums.total.m2, sums.total.sum_sq,
                              sums.total.max_abs);
  EXPECT_EQ(t.count(), ns.total.count());
  EXPECT_EQ(t.mean(), ns.total.mean());
  EXPECT_EQ(t.rms(), ns.total.rms());
  EXPECT_EQ(t.stddev(), ns.total.stddev());
  EXPECT_EQ(t.max_abs(), ns.total.max_abs());
  EXPECT_NEAR(ns.total.max_abs(), 0.29, 1e-12);
}

}  // namespace
}  // namespace armtwin::experiments
