#include "sim/sensors/ak8975.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace armtwin::sim::sensors {
namespace {

Ak8975Params quiet() {
  Ak8975Params p;
  p.enable.noise = false;
  return p;
}

// GIVEN ASAX = 0xAD (adj = 1 + 45 * 0.5 / 128 = 1.17578125) and 50 uT on the chip's x axis WHEN
// measured THEN the raw count is round(50 / (0.3 * 1.17578125)) = round(141.75) = 142, and the
// driver's formula raw * 0.3 * adj gives 50.0859 uT.
TEST(Ak8975, GivenAsaWhenMeasuringThenRawCountsAreBeforeAdjustment) {
  Ak8975Params p = quiet();
  p.enable.mounting = false;
  Ak8975Model m(p, 1);
  EXPECT_DOUBLE_EQ(m.adjustment()[0], 1.17578125);
  NodeTruth t;
  t.m_S = {50.0, 0.0, 0.0};
  const Ak8975Sample s = m.measure(t, 0);
  EXPECT_EQ(s.counts[0], 142);
  EXPECT_NEAR(s.m_M_uT[0], 142 * 0.3 * 1.17578125, 1e-12);
  EXPECT_FALSE(s.overflow);
}

// GIVEN the default MPU-9150-style mounting WHEN the field in S is (10, 20, 30) uT THEN the chip
// sees (20, 10, -30) uT and m_S maps back to (10, 20, 30) within a quantization step.
TEST(Ak8975, GivenDefaultMountingWhenMeasuringThenAxesSwappedAndZNegated) {
  Ak8975Params p = quiet();
  p.asa = {128, 128, 128};
  Ak8975Model m(p, 1);
  NodeTruth t;
  t.m_S = {10.0, 20.0, 30.0};
  const Ak8975Sample s = m.measure(t, 0);
  EXPECT_EQ(s.counts[0], 67);    // round(20 / 0.3) = 66.67 -> 67
  EXPECT_EQ(s.counts[1], 33);    // round(10 / 0.3) = 33.33 -> 33
  EXPECT_EQ(s.counts[2], -100);  // -30 / 0.3
  EXPECT_NEAR((s.m_S_uT - t.m_S).norm(), 0.0, 0.3);
}

// GIVEN ASA 128 and 1300 uT on z WHEN measured THEN z saturates at 4095 and HOFL is set.
TEST(Ak8975, GivenFieldBeyondRangeWhenMeasuringThenSaturatesWithOverflowFlag) {
  Ak8975Params p = quiet();
  p.asa = {128, 128, 128};
  p.enable.mounting = false;
  Ak8975Model m(p, 1);
  NodeTruth t;
  t.m_S = {0.0, -1300.0, 1300.0};
  const Ak8975Sample s = m.measure(t, 0);
  EXPECT_EQ(s.counts[2], 4095);
  EXPECT_EQ(s.counts[1], -4096);
  EXPECT_TRUE(s.overflow);
}

// GIVEN a dipole of moment 0.01 A m^2 along z at the origin WHEN the sensor is 0.1 m away on the
// axis THEN B = 2 * 1e-7 * 0.01 / 0.1^3 T = 2 uT along z; on the equator (0.1 m along x) it is
// -1 uT along z (hand-evaluated dipole law).
TEST(MagneticDipole, GivenAxialAndEquatorialPositionsWhenEvaluatedThenHandValues) {
  MagneticDipole d;
  d.keys.push_back({0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0, 0, 0.01)});
  EXPECT_NEAR((d.field_W_uT({0, 0, 0.1}, 0.0) - Eigen::Vector3d(0, 0, 2.0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d.field_W_uT({0.1, 0, 0}, 0.0) - Eigen::Vector3d(0, 0, -1.0)).norm(), 0.0, 1e-12);
}

// GIVEN a dipole that moves from 1 m away (t = 0) to 0.1 m away (t = 2 s) WHEN evaluated at t = 1 s
// THEN it sits at 0.55 m (piecewise-linear) and the on-axis field is 0.1 uT m/A * 2 * 0.01 /
// 0.55^3; after the last keyframe it stays at 0.1 m.
TEST(MagneticDipole, GivenKeyframesWhenEvaluatedBetweenThenPositionInterpolates) {
  MagneticDipole d;
  d.keys.push_back({0.0, Eigen::Vector3d(0, 0, 1.0), Eigen::Vector3d(0, 0, 0.01)});
  d.keys.push_back({2.0, Eigen::Vector3d(0, 0, 0.1), Eigen::Vector3d(0, 0, 0.01)});
  const double r = 0.55;  // sensor at origin, dipole at z = 0.55
  EXPECT_NEAR(d.field_W_uT(Eigen::Vector3d::Zero(), 1.0)[2], 0.1 * 2 * 0.01 / (r * r * r), 1e-12);
  EXPECT_NEAR(d.field_W_uT(Eigen::Vector3d::Zero(), 5.0)[2], 0.1 * 2 * 0.01 / 1e-3, 1e-9);
}

// GIVEN a node rotated 90 deg about z (q_WS) and a dipole field along +x of W at the sensor WHEN
// the chip field is computed THEN it appears along -y of S (R_SW = R_WS^T).
TEST(Ak8975, GivenRotatedNodeWhenDipoleFieldAddedThenRotatedIntoS) {
  Ak8975Params p = quiet();
  MagneticDipole d;
  d.keys.push_back({0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.01, 0, 0)});
  p.dipoles.push_back(d);
  Ak8975Model m(p, 1);
  NodeTruth t;
  t.p_WS_W = {0.1, 0, 0};  // on the dipole axis: B_W = (2, 0, 0) uT
  t.q_WS = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d m_S = m.field_S_uT(t, 0.0);
  EXPECT_NEAR((m_S - Eigen::Vector3d(0, -2.0, 0)).norm(), 0.0, 1e-12);
}

// GIVEN hard iron (5, -3, 2) uT and a soft-iron matrix WHEN the field is computed THEN it is
// A m + b (hand product).
TEST(Ak8975, GivenHardAndSoftIronWhenComputingFieldThenAffineMap) {
  Ak8975Params p = quiet();
  p.hard_iron_S_uT = {5, -3, 2};
  p.soft_iron_S << 1.1, 0.05, 0, 0, 0.9, 0, 0, 0, 1.0;
  Ak8975Model m(p, 1);
  NodeTruth t;
  t.m_S = {10, 20, -30};
  const Eigen::Vector3d expect(1.1 * 10 + 0.05 * 20 + 5, 0.9 * 20 - 3, -30 + 2);
  EXPECT_NEAR((m.field_S_uT(t, 0.0) - expect).norm(), 0.0, 1e-12);
}

// GIVEN noise 0.3 uT, quantization off WHEN 20000 measurements of a constant field are taken
// THEN the per-axis std is 0.3 uT within 3 % (about 4 standard errors).
TEST(Ak8975, GivenNoiseWhenRepeatedlyMeasuredThenStdMatches) {
  Ak8975Params p;
  p.enable.quantization = false;
  Ak8975Model m(p, 3);
  NodeTruth t;
  t.m_S = {20, 30, -40};
  const Eigen::Vector3d ref = m.params().R_SM.transpose() * t.m_S;
  double s2 = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) s2 += (m.measure(t, 0).m_M_uT - ref).squaredNorm();
  EXPECT_NEAR(std::sqrt(s2 / (3.0 * n)) / 0.3, 1.0, 0.03);
}

// GIVEN the sensitivity term off WHEN the chip is built THEN the fuse ROM reads 128 (adj = 1).
TEST(Ak8975, GivenSensitivityOffWhenBuiltThenFuseReads128) {
  Ak8975Params p;
  p.enable.sensitivity = false;
  Ak8975Model m(p, 1);
  EXPECT_EQ(m.fuse_asa()[0], 128);
  EXPECT_DOUBLE_EQ(m.adjustment()[2], 1.0);
}

// GIVEN random ASA WHEN two nodes' chips are built THEN the values are seeded (same seed, same
// values) and differ between nodes.
TEST(Ak8975, GivenRandomAsaWhenBuiltThenSeededPerChip) {
  Ak8975Params p;
  p.asa_random = true;
  Ak8975Model a(p, node_seed(3, 0)), b(p, node_seed(3, 0)), c(p, node_seed(3, 1));
  EXPECT_EQ(a.fuse_asa(), b.fuse_asa());
  EXPECT_NE(a.fuse_asa(), c.fuse_asa());
}

}  // namespace
}  // namespace armtwin::sim::sensors
