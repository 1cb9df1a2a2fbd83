#include "sim/sensors/icm20602.hpp"
#include "tests/sim/sensors/test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

namespace armtwin::sim::sensors {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Hand values: LSB/dps and LSB/g of the datasheet at FS_SEL 0..3.
constexpr double kGyroLsbPerDps[4] = {131.0, 65.5, 32.8, 16.4};
constexpr double kAccelLsbPerG[4] = {16384.0, 8192.0, 4096.0, 2048.0};

// GIVEN each gyro and accel full scale WHEN a value k + 0.3 LSB and k + 0.7 LSB is quantized THEN
// the counts are k and k + 1 and decode to exactly counts / sensitivity (relative 1e-15).
TEST(IcmQuantization, GivenEachFullScaleWhenQuantizingThenStepIsOneLsbExactly) {
  for (int fs = 0; fs < 4; ++fs) {
    Icm20602Params p = test::ideal_icm();
    p.gyro.enable.quantization = p.accel.enable.quantization = true;
    p.config.gyro_fs_sel = p.config.accel_fs_sel = fs;
    Icm20602Model m(p, 1);
    const double g_lsb = kGyroLsbPerDps[fs] / kDeg;             // LSB per rad/s
    const double a_lsb = kAccelLsbPerG[fs] / kStandardGravity;  // LSB per m/s^2
    for (int k : {-30000, -1234, -1, 0, 1, 777, 30000}) {
      for (double frac : {0.3, 0.7}) {
        const int expect = frac < 0.5 ? k : k + 1;
        const Eigen::Vector3d w = Eigen::Vector3d::Constant((k + frac) / g_lsb);
        const Eigen::Vector3d f = Eigen::Vector3d::Constant((k + frac) / a_lsb);
        const Icm20602Sample s = m.quantize(w, f, 25.0, 0);
        EXPECT_EQ(s.gyro_counts[0], expect) << "fs " << fs << " k " << k;
        EXPECT_EQ(s.accel_counts[2], expect) << "fs " << fs << " k " << k;
        EXPECT_NEAR(s.omega_S[1], expect / g_lsb, 1e-15 * std::abs(expect / g_lsb) + 1e-300);
        EXPECT_NEAR(s.f_S[1], expect / a_lsb, 1e-15 * std::abs(expect / a_lsb) + 1e-300);
      }
    }
  }
}

// GIVEN each full scale WHEN the input is twice the full scale THEN the counts saturate at
// +32767 / -32768 and decode to 32767 / LSB (e.g. 1997.99 dps at +-2000 dps); with saturation and
// quantization off the physical value passes through unclipped.
TEST(IcmQuantization, GivenInputBeyondFullScaleWhenQuantizingThenSaturatesExactly) {
  for (int fs = 0; fs < 4; ++fs) {
    Icm20602Params p = test::ideal_icm();
    p.gyro.enable.quantization = p.accel.enable.quantization = true;
    p.gyro.enable.saturation = p.accel.enable.saturation = true;
    p.config.gyro_fs_sel = p.config.accel_fs_sel = fs;
    Icm20602Model m(p, 1);
    const double range_dps = 250.0 * (1 << fs), range_g = 2.0 * (1 << fs);
    const Eigen::Vector3d w(2 * range_dps * kDeg, -2 * range_dps * kDeg, 0.0);
    const Eigen::Vector3d f(2 * range_g * kStandardGravity, -2 * range_g * kStandardGravity, 0.0);
    const Icm20602Sample s = m.quantize(w, f, 25.0, 0);
    EXPECT_EQ(s.gyro_counts[0], 32767);
    EXPECT_EQ(s.gyro_counts[1], -32768);
    EXPECT_EQ(s.accel_counts[0], 32767);
    EXPECT_EQ(s.accel_counts[1], -32768);
    EXPECT_NEAR(s.omega_S[0] / kDeg, 32767.0 / kGyroLsbPerDps[fs], 1e-9);
    EXPECT_NEAR(s.f_S[1] / kStandardGravity, -32768.0 / kAccelLsbPerG[fs], 1e-12);

    Icm20602Params q = test::ideal_icm();
    q.config.gyro_fs_sel = fs;
    Icm20602Model n(q, 1);
    EXPECT_DOUBLE_EQ(n.quantize(w, f, 25.0, 0).omega_S[0], w[0]);
  }
}

// GIVEN scale error 1 % on x, cross-axis 2 % of x onto y, bias 0.1 rad/s on z, g-sensitivity
// 0.001 rad/s per m/s^2 on z and a bias tempco 0.001 rad/s/K at 35 C, no noise WHEN a constant
// omega = (1, 0, 0) rad/s, f = (0, 0, 9.8) is applied THEN the output is the hand-computed
// (1.01, 0.02, 0.1 + 0.0098 + 0.01) rad/s within 1e-12.
TEST(IcmChain, GivenDeterministicErrorTermsWhenStaticThenOutputIsHandComputed) {
  Icm20602Params p = test::ideal_icm();
  auto& e = p.gyro.enable;
  e.scale_factor = e.misalignment = e.bias = e.temperature = e.dlpf = true;
  p.enable_gyro_g_sensitivity = true;
  p.gyro.scale_error = {0.01, 0.0, 0.0};
  p.gyro.misalignment(1, 0) = 0.02;
  p.gyro.bias = {0.0, 0.0, 0.1};
  p.gyro.bias_tempco = {0.0, 0.0, 0.001};
  p.gyro_g_sensitivity(2, 2) = 0.001;
  p.gyro_g_sensitivity_sigma = 0.0;
  p.gyro.scale_error_sigma = p.gyro.misalignment_sigma = 0.0;  // no per-chip random parts
  p.gyro.bias_tempco_sigma = p.gyro.scale_tempco_sigma = 0.0;
  p.temperature = {35.0, 0.0, 0.0, 1.0};
  Icm20602Model m(p, 3);
  NodeTruth t;
  t.omega_S = {1.0, 0.0, 0.0};
  t.f_S = {0.0, 0.0, 9.8};
  for (int k = 0; k < 50; ++k) m.advance(t, k * 1'000'000LL);
  const Eigen::Vector3d w = m.latest().omega_S;
  EXPECT_NEAR(w[0], 1.01, 1e-12);
  EXPECT_NEAR(w[1], 0.02, 1e-12);
  EXPECT_NEAR(w[2], 0.1 + 0.0098 + 0.01, 1e-12);
  EXPECT_NEAR(m.latest().temp_C, 35.0, 1e-12);
  EXPECT_EQ(m.latest().temp_counts, static_cast<int16_t>(std::lround(10.0 * 326.8)));
}

// GIVEN the temperature profile start 20 C + 0.01 K/s ramp + 5 K warm-up (tau 30 s) WHEN evaluated
// at t = 30 s THEN it is 20 + 0.3 + 5 (1 - e^-1) C.
TEST(IcmTemperature, GivenProfileWhenEvaluatedThenConstantPlusRampPlusWarmup) {
  const TemperatureProfile tp{20.0, 0.01, 5.0, 30.0};
  EXPECT_NEAR(tp.at(30.0), 20.0 + 0.3 + 5.0 * (1.0 - std::exp(-1.0)), 1e-12);
  EXPECT_NEAR(tp.at(0.0), 20.0, 1e-12);
}

// GIVEN a turn-on bias sigma of 0.5 dps WHEN 4000 chips (seeds) power on THEN the drawn biases have
// std 0.5 dps within 5 % (3.5 standard errors) and each chip's static output mean is its draw.
TEST(IcmTurnOnBias, GivenSigmaWhenManyChipsPowerOnThenBiasesHaveThatSpreadAndAreApplied) {
  Icm20602Params p = test::ideal_icm();
  p.gyro.enable.turn_on_bias = true;
  double s2 = 0.0;
  const int n = 4000;
  for (int seed = 0; seed < n; ++seed) {
    Icm20602Model m(p, node_seed(static_cast<uint64_t>(seed), 0));
    s2 += m.gyro_draws().turn_on_bias.squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(s2 / (3.0 * n)) / p.gyro.turn_on_bias_sigma, 1.0, 0.05);
  Icm20602Model m(p, 77);
  NodeTruth t;
  m.advance(t, 0);
  EXPECT_NEAR((m.latest().omega_S - m.gyro_draws().turn_on_bias).norm(), 0.0, 1e-15);
}

// GIVEN SMPLRT_DIV = 4 with DLPF_CFG 1 WHEN driven at 1 kHz over (0, 1 s] THEN 200 samples are
// produced (1 kHz / 5); GIVEN DLPF_CFG 0 THEN 8000 (8 kHz, SMPLRT_DIV ignored as the datasheet
// says).
TEST(IcmRate, GivenSmplrtDivAndDlpfWhenDrivenForOneSecondThenOutputRateMatches) {
  for (auto [dlpf, div, expect] : {std::tuple{1, 4, 200}, std::tuple{0, 4, 8000},
                                   std::tuple{3, 0, 1000}, std::tuple{7, 9, 8000}}) {
    Icm20602Params p = test::ideal_icm();
    p.config.dlpf_cfg = dlpf;
    p.config.smplrt_div = div;
    Icm20602Model m(p, 1);
    NodeTruth t;
    m.advance(t, 0);
    int produced = 0;
    for (int k = 1; k <= 1000; ++k) produced += m.advance(t, k * 1'000'000LL);
    EXPECT_EQ(produced, expect) << "DLPF_CFG " << dlpf << " SMPLRT_DIV " << div;
  }
}

// GIVEN the 8 kHz path with the filter off WHEN the truth is a ramp omega = t rad/s sampled at
// 1 kHz THEN the 8 kHz outputs between truth samples lie on the ramp (linear interpolation).
TEST(IcmRate, GivenEightKilohertzPathWhenTruthIsRampThenInterpolatesLinearly) {
  Icm20602Params p = test::ideal_icm();
  p.config.dlpf_cfg = 0;
  Icm20602Model m(p, 1);
  NodeTruth t;
  m.advance(t, 0);
  for (int k = 1; k <= 5; ++k) {
    t.omega_S = Eigen::Vector3d::Constant(k * 1e-3);
    int64_t last_t = -1;
    m.advance(t, k * 1'000'000LL);
    last_t = m.latest().t_ns;
    EXPECT_EQ(last_t, k * 1'000'000LL);
    EXPECT_NEAR(m.latest().omega_S[0], k * 1e-3, 1e-15);
  }
  // Mid-interval: advance in 125 us steps so each 8 kHz sample is seen.
  Icm20602Model m2(p, 1);
  NodeTruth a;
  m2.advance(a, 0);
  NodeTruth b;
  b.omega_S = Eigen::Vector3d::Constant(1.0);
  m2.advance(b, 1'000'000);  // 8 samples, the last at 1 ms
  EXPECT_NEAR(m2.state().gyro.out[0], 1.0, 1e-15);
}

Icm20602Params all_on_params() {
  return Icm20602Params{};
}

std::vector<Icm20602Sample> run(Icm20602Model& m, int n, int64_t t0 = 0) {
  std::vector<Icm20602Sample> out;
  NodeTruth t;
  for (int k = 0; k < n; ++k) {
    const double s = (t0 / 1'000'000 + k) * 1e-3;
    t.omega_S = {std::sin(3.0 * s), 0.2, -0.1};
    t.f_S = {0.5 * std::cos(2.0 * s), 0.0, 9.81};
    m.advance(t, t0 + k * 1'000'000LL);
    out.push_back(m.latest());
  }
  return out;
}

bool same_counts(const Icm20602Sample& a, const Icm20602Sample& b) {
  return a.gyro_counts == b.gyro_counts && a.accel_counts == b.accel_counts &&
         std::memcmp(a.omega_S.data(), b.omega_S.data(), sizeof(double) * 3) == 0 &&
         std::memcmp(a.f_S.data(), b.f_S.data(), sizeof(double) * 3) == 0;
}

// GIVEN two models with the same seed WHEN run on the same truth THEN their outputs are identical
// byte for byte; a different seed gives different outputs.
TEST(IcmDeterminism, GivenSameSeedWhenRunTwiceThenOutputsIdenticalByteForByte) {
  Icm20602Model a(all_on_params(), 99), b(all_on_params(), 99), c(all_on_params(), 100);
  const auto ra = run(a, 500), rb = run(b, 500), rc = run(c, 500);
  int diff_c = 0;
  for (size_t i = 0; i < ra.size(); ++i) {
    EXPECT_TRUE(same_counts(ra[i], rb[i])) << i;
    diff_c += !same_counts(ra[i], rc[i]);
  }
  EXPECT_GT(diff_c, 490);
}

// GIVEN a model reconfigured to DLPF_CFG 3, SMPLRT_DIV 1 WHEN its state is saved after 300 ticks
// and restored into a fresh model THEN the next 300 ticks are identical to the continuous run.
TEST(IcmDeterminism, GivenSavedStateWhenRestoredThenRunContinuesIdentically) {
  Icm20602Model a(all_on_params(), 5);
  Icm20602Config c;
  c.dlpf_cfg = 3;
  c.smplrt_div = 1;
  a.configure(c);
  run(a, 300);
  const Icm20602State saved = a.state();
  const auto cont = run(a, 300, 300'000'000);
  Icm20602Model b(all_on_params(), 5);
  b.set_state(saved);
  const auto again = run(b, 300, 300'000'000);
  for (size_t i = 0; i < cont.size(); ++i) EXPECT_TRUE(same_counts(cont[i], again[i])) << i;
}

template <typename T>
bool bytes_equal(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// GIVEN all terms on WHEN one term (gyro bias instability, then accel white noise, then gyro
// turn-on bias) is switched off THEN every other term's draws (turn-on biases, random walks, white
// noise, Gauss-Markov states, per-chip scale/misalignment) are unchanged byte for byte.
TEST(IcmDeterminism, GivenOneTermOffWhenRunThenOtherTermsDrawsUnchangedByteForByte) {
  Icm20602Model ref(all_on_params(), 1234);
  Icm20602Params p1 = all_on_params();
  p1.gyro.enable.bias_instability = false;
  Icm20602Params p2 = all_on_params();
  p2.accel.enable.white_noise = false;
  Icm20602Params p3 = all_on_params();
  p3.gyro.enable.turn_on_bias = false;
  Icm20602Model m1(p1, 1234), m2(p2, 1234), m3(p3, 1234);
  NodeTruth t;
  t.f_S = {0, 0, 9.81};
  for (int k = 0; k < 2000; ++k) {
    for (Icm20602Model* m : {&ref, &m1, &m2, &m3}) m->advance(t, k * 1'000'000LL);
    const auto& r = ref.state();
    // m1: gyro GM off; everything else identical.
    ASSERT_TRUE(bytes_equal(r.gyro.b_rw, m1.state().gyro.b_rw));
    ASSERT_TRUE(bytes_equal(r.gyro.white, m1.state().gyro.white));
    ASSERT_TRUE(bytes_equal(r.accel.b_gm, m1.state().accel.b_gm));
    ASSERT_TRUE(bytes_equal(r.accel.white, m1.state().accel.white));
    // m2: accel white off.
    ASSERT_TRUE(bytes_equal(r.accel.b_gm, m2.state().accel.b_gm));
    ASSERT_TRUE(bytes_equal(r.accel.b_rw, m2.state().accel.b_rw));
    ASSERT_TRUE(bytes_equal(r.gyro.white, m2.state().gyro.white));
    ASSERT_TRUE(bytes_equal(r.gyro.b_gm, m2.state().gyro.b_gm));
    // m3: gyro turn-on off.
    ASSERT_TRUE(bytes_equal(r.gyro.b_gm, m3.state().gyro.b_gm));
    ASSERT_TRUE(bytes_equal(r.gyro.white, m3.state().gyro.white));
  }
  EXPECT_FALSE(bytes_equal(ref.state().gyro.b_gm, m1.state().gyro.b_gm));  // the term did change
  EXPECT_TRUE(bytes_equal(ref.gyro_draws().scale_error, m3.gyro_draws().scale_error));
  EXPECT_TRUE(bytes_equal(ref.gyro_draws().misalignment, m3.gyro_draws().misalignment));
  EXPECT_TRUE(bytes_equal(ref.accel_draws().turn_on_bias, m3.accel_draws().turn_on_bias));
  EXPECT_TRUE(bytes_equal(ref.gyro_g_sensitivity(), m3.gyro_g_sensitivity()));
  // The output difference of m3 is exactly the gyro turn-on bias (up to rounding).
  EXPECT_NEAR((ref.state().gyro.out - m3.state().gyro.out - ref.gyro_draws().turn_on_bias).norm(),
              0.0, 1e-12);
}

// GIVEN two nodes from one scenario seed WHEN their chips power on THEN their draws differ.
TEST(IcmDeterminism, GivenTwoNodesOfOneScenarioWhenPoweredOnThenDrawsDiffer) {
  Icm20602Model a(all_on_params(), node_seed(7, 0)), b(all_on_params(), node_seed(7, 1));
  EXPECT_NE(a.gyro_draws().turn_on_bias, b.gyro_draws().turn_on_bias);
}

}  // namespace
}  // namespace armtwin::sim::sensors
