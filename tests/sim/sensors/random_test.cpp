#include "sim/sensors/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace armtwin::sim::sensors {
namespace {

TEST(Rng, GivenSameSeedWhenDrawingThenSequencesAreIdentical) {
  Rng a(42), b(42), c(43);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.normal();
    EXPECT_EQ(x, b.normal());
    differs = differs || x != c.normal();
  }
  EXPECT_TRUE(differs);
}

// A normal draw, not a uniform one: moments and the 1-sigma mass of N(0,1) from 400k draws.
// Tolerances are ~5 standard errors: mean 5/sqrt(n) = 0.008, variance 5 sqrt(2/n) = 0.011,
// kurtosis 5 sqrt(24/n) = 0.039, P(|x|<1) 5 sqrt(p(1-p)/n) = 0.0037.
TEST(Rng, GivenManyDrawsWhenComputingMomentsThenTheyAreStandardNormal) {
  Rng r(7);
  const int n = 400000;
  double s1 = 0, s2 = 0, s4 = 0;
  int within = 0;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    within += std::abs(x) < 1.0;
  }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 0.0, 0.008);
  EXPECT_NEAR(var, 1.0, 0.011);
  EXPECT_NEAR(s4 / n / (var * var), 3.0, 0.039);  // a uniform draw would give 1.8
  EXPECT_NEAR(static_cast<double>(within) / n, std::erf(1.0 / std::sqrt(2.0)), 0.0037);
}

// GIVEN the ziggurat and, as an independent reference, Marsaglia's polar method WHEN 400k draws of
// each are binned THEN the tail masses P(|x| > 1, 2, 3, 3.5) agree with erfc(t / sqrt 2) within
// 5 standard errors for both (the ziggurat's layers, wedges and tail are all exercised).
TEST(Rng, GivenZigguratAndPolarWhenBinnedThenTailMassesMatchNormal) {
  for (bool zig : {true, false}) {
    Rng r(11);
    const int n = 400000;
    const double t[4] = {1.0, 2.0, 3.0, 3.5};
    int count[4] = {0, 0, 0, 0};
    for (int i = 0; i < n; ++i) {
      const double x = std::abs(zig ? r.normal() : r.normal_polar());
      for (int j = 0; j < 4; ++j) count[j] += x > t[j];
    }
    for (int j = 0; j < 4; ++j) {
      const double p = std::erfc(t[j] / std::sqrt(2.0));
      EXPECT_NEAR(static_cast<double>(count[j]) / n, p, 5.0 * std::sqrt(p * (1 - p) / n))
          << (zig ? "ziggurat" : "polar") << " t = " << t[j];
    }
  }
}

TEST(Rng, GivenKnownSeedWhenDrawingUniformThenInUnitInterval) {
  Rng r(1);
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
}

TEST(DeriveSeed, GivenDifferentNodesAndTermsWhenDerivingThenSeedsAreDistinct) {
  std::set<uint64_t> seen;
  for (int node = 0; node < 2; ++node)
    for (uint64_t term = 0; term < 64; ++term)
      seen.insert(derive_seed(node_seed(12345, node), 0x20602, term));
  EXPECT_EQ(seen.size(), 128u);
  EXPECT_NE(node_seed(1, 0), node_seed(2, 0));
}

}  // namespace
}  // namespace armtwin::sim::sensors
